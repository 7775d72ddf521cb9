/* Each line stored once (required feature bit 0, format-spec section 7.1).
 *
 * tau is the same along a line in both directions, so the six faces' tables
 * hold every line twice: once where it enters and once where its reverse
 * does.  With the feature on, a ray whose object-space direction has d.x < 0
 * is answered by its reverse, which enters where the ray leaves and has
 * d.x > 0.  So the +x face's table is never read, the -x face's is read
 * whole, and the other four are read for d.x >= 0 only: a file holds those
 * samples plus the margin that lookups near d.x = 0 blend, and writes the
 * rest as 0 (flat) or never refines there (quadtree). */
#include "internal.h"

#include <math.h>

/* A cubic lookup at coordinate x blends samples floor(x) - 1 .. floor(x) + 2,
 * so sample s is read by lookups within (s - 2, s + 2]; the extra half covers
 * the half-step probing below. */
#define REACH 2.5

int vxt__line_reversed(const vxt_texture *t, const double d[3]) {
    return t->lines_once && d[0] < 0;
}

void vxt__care_mask(const vxt_texture *t, int l, int f, uint8_t *mask) {
    const vxt__level *L = &t->lv[l];
    uint32_t na = L->na, nb = L->nb;
    size_t nn = L->per_cell[f];
    if (!t->lines_once || f == 0) { /* -x: every inward direction has d.x > 0 */
        memset(mask, 1, nn);
        return;
    }
    memset(mask, 0, nn);
    if (f == 1) return; /* +x: every ray entering there is answered by its reverse */
    const vxt_face_info *F = &t->faces[f];
    /* Probe d.x at half steps: in the hemi-octahedral map d.x = 0 is a
     * polyline through half-step points, so a kept region touching a cell
     * touches one of its probes. */
    for (uint32_t y = 0; y + 1 < 2 * nb; y++)
        for (uint32_t x = 0; x + 1 < 2 * na; x++) {
            double dl[3];
            vxt_param_to_dir(t->param, na, 0.5 * x, 0.5 * y, dl);
            if (dl[0] * F->S[0] + dl[1] * F->Up[0] + dl[2] * F->N[0] < 0) continue;
            double a0 = ceil(0.5 * x - REACH), a1 = floor(0.5 * x + REACH);
            double b0 = ceil(0.5 * y - REACH), b1 = floor(0.5 * y + REACH);
            uint32_t ia0 = a0 < 0 ? 0 : (uint32_t)a0, ib0 = b0 < 0 ? 0 : (uint32_t)b0;
            uint32_t ia1 = a1 > na - 1 ? na - 1 : (uint32_t)a1, ib1 = b1 > nb - 1 ? nb - 1 : (uint32_t)b1;
            for (uint32_t b = ib0; b <= ib1; b++)
                memset(mask + (size_t)b * na + ia0, 1, ia1 - ia0 + 1);
        }
}
