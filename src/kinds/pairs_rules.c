/* The face-pair kind's answers to the options, the container, the
 * resolution search, the export and the public samplers (vxt__kind_rules,
 * kind.h). */
#include "kind.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static vxt_result check_options(const vxt_bake_options *opt, vxt_diag *diag) {
    VXT__FAIL_IF(opt->lines_once, diag, VXT_ERR_INVALID_ARG,
                 "lines_once with face-pair tables: they store each line once already");
    VXT__FAIL_IF(opt->layout != VXT_LAYOUT_NODES, diag, VXT_ERR_INVALID_ARG,
                 "face-pair tables sample nodes (layout 0) only");
    return VXT_OK;
}

static int check_texr(uint32_t na, uint32_t nb, uint32_t layout, char *msg, size_t n) {
    if (na != 0 || nb != 0)
        snprintf(msg, n, "TEXR.angles = %u x %u: face-pair tables (param 2) need 0 x 0", na, nb);
    else if (layout != 0)
        snprintf(msg, n, "TEXR.layout = %u: face-pair tables (param 2) need 0 (nodes)", layout);
    else
        return 0;
    return 1;
}

static int check_faces(const vxt_texture *t, char *msg, size_t n) {
    uint32_t cells[3];
    if (vxt__pairs_axis_counts(t, cells)) return 0;
    snprintf(msg, n,
             "FACE[].J/K: face-pair tables need faces that meet at an edge to have the same node count "
             "along it (at least 2)");
    return 1;
}

static void bake_setup(vxt_texture *t, const vxt_bake_options *opt) {
    (void)opt; /* lines between face nodes: no directions, each line stored once */
    t->oblique_exits = 0;
    t->lv[0].na = t->lv[0].nb = 0;
}

/* Every node of one face against every node of another; codec 5 costs about
 * the same per value at any cell count. */
static void estimate(const double c[3], const vxt_bake_options *opt, int angles, double *values,
                     double *cost) {
    (void)opt, (void)angles;
    double e[3] = {c[0] + 1, c[1] + 1, c[2] + 1};
    double face[3] = {e[1] * e[2], e[0] * e[2], e[0] * e[1]}, all = 2 * (face[0] + face[1] + face[2]);
    double sq = 2 * (face[0] * face[0] + face[1] * face[1] + face[2] * face[2]);
    *values = *cost = (all * all - sq) / 2; /* sum over unordered pairs of distinct faces */
}

/* face pairs grow as n^4: steps of about 1.05-1.1x in n */
static const int search_cells[] = {2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
                                   21, 22, 23, 24, 26, 28, 30, 32, 34, 36, 38, 40, 44, 48, 52, 56, 60, 64};
static const int search_angles[] = {0}; /* no directions to search */

static void describe(char *buf, size_t n, int cells, int angles) {
    (void)angles;
    snprintf(buf, n, "%d cells, face pairs, codec 5", cells);
}

static int sample_index(const vxt__level *L, int face, uint32_t a, uint32_t b, size_t *s) {
    if (a >= L->per_cell[face] || b != 0) return 0; /* a: the value's index in the sample's run */
    *s = a;
    return 1;
}

static void export_layers(const vxt__level *L, vxt_export_layout *o) {
    int p = 0;
    for (int f = 0; f < VXT_FACES; f++)
        for (int g = f + 1; g < VXT_FACES; g++, p++) {
            o->layer_faces[p][0] = f;
            o->layer_faces[p][1] = g;
            uint32_t h = L->grid[f][0] * L->grid[f][1], w = L->grid[g][0] * L->grid[g][1];
            if (h > o->height) o->height = h;
            if (w > o->width) o->width = w;
        }
    o->layers = (uint32_t)p;
}

/* vxt_sample_line: each line is stored at its lower face, as exit node
 * (jb, kb) of face fb in the run of entry node (ja, ka). */
static int line_sample(const vxt__level *L, int fa, uint32_t ja, uint32_t ka, int fb, uint32_t jb,
                       uint32_t kb, int *face, uint32_t *j, uint32_t *k, uint32_t *a) {
    if (fa > fb) {
        int f = fa;
        uint32_t x = ja, y = ka;
        fa = fb, ja = jb, ka = kb;
        fb = f, jb = x, kb = y;
    }
    if (jb >= L->grid[fb][0] || kb >= L->grid[fb][1]) return 0;
    *face = fa, *j = ja, *k = ka;
    *a = (uint32_t)(L->exit_off[fa][fb] + (size_t)kb * L->grid[fb][0] + jb);
    return 1;
}

const vxt__kind_rules vxt__pairs_rules = {
    .check_options = check_options,
    .check_texr = check_texr,
    .check_faces = check_faces,
    .bake_setup = bake_setup,
    .estimate = estimate,
    .search_cells = search_cells,
    .search_cells_n = sizeof search_cells / sizeof *search_cells,
    .search_angles = search_angles,
    .search_angles_n = 1,
    /* codec 5's rounding mostly averages out in the 256-tap kernel, so a grid
     * whose estimate is at the target may still pass once written; with no
     * directions to hold them up and small ladder steps, the walk goes on to
     * the largest table */
    .search_near = 1.0,
    .search_stalls = 0,
    .describe = describe,
    .sample_index = sample_index,
    .export_layers = export_layers,
    .line_sample = line_sample,
    .hold_half = vxt__pairs_hold_half,
    .hold_q8 = vxt__pairs_hold_q8,
};
