/* A part's cells in the level-0 tables: within a face they are one run of
 * values (part.h); the merge places values, profiles and radiance through it,
 * a lit part gathers its radiance through it. */
#include "part.h"

#include <string.h>

void vxt__part_runs(const vxt_texture *t, const vxt_part *P, void *const tab[VXT_FACES], void *vals,
                    size_t elem, int to_tables) {
    uint64_t face_start = 0, done = 0; /* values (and lines) copied */
    for (int f = 0; f < VXT_FACES; f++) {
        uint64_t n = (uint64_t)t->faces[f].grid[0] * t->faces[f].grid[1], per = t->lv[0].per_cell[f];
        uint64_t b = P->cell_begin > face_start ? P->cell_begin : face_start;
        uint64_t e = P->cell_end < face_start + n ? P->cell_end : face_start + n;
        if (b < e) {
            char *in_tab = (char *)tab[f] + (size_t)((b - face_start) * per) * elem,
                 *in_vals = (char *)vals + done * elem;
            size_t m = (size_t)((e - b) * per) * elem;
            memcpy(to_tables ? in_tab : in_vals, to_tables ? in_vals : in_tab, m);
            done += (e - b) * per;
        }
        face_start += n;
    }
}
