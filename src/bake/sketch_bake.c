/* Baking the density sketch (format-spec 14): each node the mean density of
 * its cell, square-root coded. */
#include "sketch.h"

#include "model.h"

#include <math.h>

#define SUB 4 /* points a node's mean takes along each axis */

typedef struct sketch_ctx {
    const vxt_source *src;
    const vxt__grid3 *g;
    const double *lo, *hi;
} sketch_ctx;

/* The mean of SUB^3 points over the node's cell, clipped to the box: a
 * grid coarser than the source's voxels then holds their average, not
 * whichever voxel a node happens to hit. */
static double node_mean(const void *ctx, const double p[3], const uint32_t ix[3]) {
    const sketch_ctx *j = ctx;
    double c[SUB][3], sum = 0;
    (void)ix;
    for (int k = 0; k < 3; k++) {
        double h = (j->hi[k] - j->lo[k]) / (j->g->n[k] - 1);
        for (int i = 0; i < SUB; i++) {
            double v = p[k] + ((i + 0.5) / SUB - 0.5) * h;
            c[i][k] = v < j->lo[k] ? j->lo[k] : v > j->hi[k] ? j->hi[k] : v;
        }
    }
    for (int a = 0; a < SUB; a++)
        for (int b = 0; b < SUB; b++)
            for (int d = 0; d < SUB; d++) {
                double q[3] = {c[d][0], c[b][1], c[a][2]};
                double r = j->src->density(j->src->user, q);
                sum += r > 0 && isfinite(r) ? r : 0;
            }
    return sum / (SUB * SUB * SUB);
}

vxt_result vxt__sketch_bake(const vxt_source *src, vxt_texture *t, int cells, int threads, vxt_diag *diag) {
    uint32_t n[3];
    VXT__FAIL_IF(!vxt__grid3_dims(t->lo, t->hi, cells, n), diag, VXT_ERR_INVALID_ARG,
                 "sketch_cells = %d: expected 1 .. %d", cells, VXT__GRID_MAX_NODES - 1);
    vxt__sketch *s = vxt__sketch_new(n, t->lo, t->hi, t->ap);
    size_t count = (size_t)n[0] * n[1] * n[2];
    double *mean = s ? vxt__malloc(t->ap, count * sizeof *mean) : NULL;
    if (!mean) {
        vxt__sketch_free(s, t->ap);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for a %u x %u x %u sketch", n[0], n[1], n[2]);
    }
    sketch_ctx ctx = {src, &s->g, t->lo, t->hi};
    vxt__grid3_fill(&s->g, t->hi, node_mean, &ctx, mean, threads);
    double top = 0;
    for (size_t i = 0; i < count; i++)
        top = mean[i] > top ? mean[i] : top;
    s->scale = top;
    for (size_t i = 0; i < count; i++)
        s->code[i] = top > 0 ? (uint8_t)lround(255 * sqrt(mean[i] / top)) : 0;
    vxt__free(t->ap, mean);
    vxt__sketch_decode(s);
    vxt__sketch_free(t->sketch, t->ap);
    t->sketch = s;
    return VXT_OK;
}
