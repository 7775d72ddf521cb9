/* The per-face kinds' answers to the options, the container, the resolution
 * search, the export and the public samplers (vxt__kind_rules, kind.h). */
#include "kind.h"

#include <math.h>
#include <stdio.h>

static vxt_result check_options(const vxt_bake_options *opt, vxt_diag *diag) {
    VXT__FAIL_IF(opt->angles < 2 || opt->angles > 4096, diag, VXT_ERR_INVALID_ARG,
                 "angles = %d: expected 2 .. 4096", opt->angles);
    return VXT_OK;
}

static int check_texr(uint32_t na, uint32_t nb, uint32_t layout, char *msg, size_t n) {
    (void)layout; /* both layouts */
    if (na >= 2 && nb >= 2) return 0;
    snprintf(msg, n, "TEXR.angles = %u x %u: expected at least 2", na, nb);
    return 1;
}

static void bake_setup(vxt_texture *t, const vxt_bake_options *opt) {
    /* every direction is stored at both ends of a line unless lines are stored once */
    t->oblique_exits = !t->lines_once;
    t->lv[0].na = t->lv[0].nb = (uint32_t)opt->angles;
}

/* angles^2 values per spatial sample; coded direction tables grow about
 * linearly with the angle count (smooth regions stay coarse), not with its
 * square, so the cost proxy divides one angle count out. */
static void estimate(const double c[3], const vxt_bake_options *opt, int angles, double *values,
                     double *cost) {
    double e[3];
    for (int i = 0; i < 3; i++)
        e[i] = c[i] + (opt->layout == VXT_LAYOUT_NODES ? 1 : 0);
    double all = 2 * (e[1] * e[2] + e[0] * e[2] + e[0] * e[1]);
    *values = all * angles * angles;
    *cost = all * angles;
}

/* steps of about 1.2x: a coarser ladder overshoots (at E = 0.01 on the
 * cloud, 32 -> 48 cells doubled the file) */
static const int search_cells[] = {2,  3,  4,  5,  6,  8,  10, 12,  14,  16,  20,  24,  28,
                                   32, 40, 48, 56, 64, 80, 96, 112, 128, 160, 192, 224, 256};
static const int search_angles[] = {5, 9, 17, 33, 65, 129}; /* quadtree tables: 2^L + 1 */

static void describe(char *buf, size_t n, int cells, int angles) {
    snprintf(buf, n, "%d cells, %d angles, quadtree", cells, angles);
}

static int sample_index(const vxt__level *L, int face, uint32_t a, uint32_t b, size_t *s) {
    (void)face;
    if (a >= L->na || b >= L->nb) return 0;
    *s = (size_t)b * L->na + a;
    return 1;
}

static void export_layers(const vxt__level *L, vxt_export_layout *o) {
    for (int f = 0; f < VXT_FACES; f++) {
        o->layer_faces[f][0] = f;
        o->layer_faces[f][1] = -1;
        uint32_t h = L->grid[f][0] * L->grid[f][1];
        if (h > o->height) o->height = h;
    }
    o->width = L->na * L->nb;
    o->layers = VXT_FACES;
}

const vxt__kind_rules vxt__face_rules = {
    .check_options = check_options,
    .check_texr = check_texr,
    .bake_setup = bake_setup,
    .estimate = estimate,
    .search_cells = search_cells,
    .search_cells_n = sizeof search_cells / sizeof *search_cells,
    .search_angles = search_angles,
    .search_angles_n = sizeof search_angles / sizeof *search_angles,
    .search_near = 0.9,
    .search_stalls = 1,
    .describe = describe,
    .sample_index = sample_index,
    .export_layers = export_layers,
};
