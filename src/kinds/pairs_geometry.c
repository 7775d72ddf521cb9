/* The face-pair node grids' geometry (format-spec 4.4), shared by the kind
 * (kind_pairs.c), its bake (pairs_bake.c) and the reader's checks: which box
 * axis each face's grid runs along, and the cells along each axis. */
#include "kind.h"

/* The box axis a face's S (e = 0) or Up (e = 1) runs along, and its sign:
 * the face frames are the fixed axis-aligned ones (format-spec 3.2), so the
 * one nonzero component names it. */
void vxt__pairs_face_axis(const vxt_face_info *F, int e, int *axis, int *sign) {
    const double *v = e ? F->Up : F->S;
    int a = v[0] != 0 ? 0 : v[1] != 0 ? 1 : 2;
    *axis = a;
    *sign = v[a] < 0 ? -1 : 1;
}

int vxt__pairs_axis_counts(const vxt_texture *t, uint32_t cells[3]) {
    uint32_t c[3] = {0, 0, 0};
    for (int f = 0; f < VXT_FACES; f++)
        for (int e = 0; e < 2; e++) {
            int a, s;
            vxt__pairs_face_axis(&t->faces[f], e, &a, &s);
            uint32_t n = t->faces[f].grid[e];
            if (n < 2) return 0;
            if (c[a] && c[a] != n - 1) return 0; /* faces meeting at an edge share its nodes */
            c[a] = n - 1;
        }
    for (int a = 0; a < 3; a++)
        cells[a] = c[a];
    return c[0] && c[1] && c[2];
}
