/* The density sketch (format-spec 14): baking it, the share of a chord it
 * gives a segment, and its block's bytes. */
#include "sketch.h"

#include "bytes.h"
#include "model.h"

#include <math.h>
#include <string.h>

#define SUB 4 /* points a node's mean takes along each axis */

static vxt__sketch *sketch_new(const uint32_t n[3], const double lo[3], const double hi[3],
                               const vxt_allocator *a) {
    vxt__sketch *s = vxt__calloc(a, 1, sizeof *s);
    if (!s) return NULL;
    if (vxt__grid3_init(&s->g, n, lo, hi, a) != VXT_OK ||
        !(s->code = vxt__malloc(a, vxt__grid3_count(&s->g)))) {
        vxt__sketch_free(s, a);
        return NULL;
    }
    return s;
}

void vxt__sketch_free(vxt__sketch *s, const vxt_allocator *a) {
    if (!s) return;
    vxt__free(a, s->code);
    vxt__grid3_free(&s->g, a);
    vxt__free(a, s);
}

/* The square-root code keeps relative precision where the density is thin,
 * which is where a share is most sensitive (the chord's faint ends). */
static void decode_codes(vxt__sketch *s) {
    size_t count = vxt__grid3_count(&s->g);
    for (size_t i = 0; i < count; i++) {
        double c = s->code[i] / 255.0;
        s->g.v[i] = (float)(s->scale * c * c);
    }
}

/* ---- baking -------------------------------------------------------------------- */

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
    vxt__sketch *s = sketch_new(n, t->lo, t->hi, t->ap);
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
    decode_codes(s);
    vxt__sketch_free(t->sketch, t->ap);
    t->sketch = s;
    return VXT_OK;
}

/* ---- lookups --------------------------------------------------------------------- */

/* Integral of the piecewise-linear r over [0, u] of one interval of width h. */
static inline double part_of(double r0, double r1, double u, double h) {
    return h * u * (r0 + 0.5 * (r1 - r0) * u);
}

double vxt_sketch_density(const vxt_texture *t, const double p[3]) {
    if (!t || !t->sketch) return 0;
    float c[3];
    vxt__grid3_coords(&t->sketch->g, p, c);
    return vxt__grid3_at(&t->sketch->g, c);
}

double vxt__sketch_share(const vxt__sketch *s, const double p[3], const double dn[3], double len, double fa,
                         double fb) {
    const vxt__grid3 *G = &s->g;
    double steps = ceil(len / G->step);
    /* a chord crosses at most n0 + n1 + n2 cells; the cap only guards NaN and
     * degenerate lengths */
    double most = 2.0 * (G->n[0] + G->n[1] + G->n[2]);
    int n = !(steps >= 1) ? 1 : steps > most ? (int)most : (int)steps;
    float g0[3], dg[3], g[3];
    vxt__grid3_coords(G, p, g0);
    for (int k = 0; k < 3; k++)
        dg[k] = (float)(dn[k] * (len / n) * G->inv[k]);
    /* the samples' sum is the whole chord's integral in units of h; the two
     * partial integrals take the interval each end falls in from its ends */
    double xa = fa * n, xb = fb * n, below_a = 0, below_b = 0;
    int ia = xa < n ? (int)xa : n, ib = xb < n ? (int)xb : n;
    /* the trapezoids up to sample i, in units of h: r_1 + ... + r_i + (r_0 - r_i) / 2 */
    float first = vxt__grid3_at(G, g0), r0 = first, sum = 0;
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++)
            g[k] = g0[k] + (float)(i + 1) * dg[k];
        float r1 = vxt__grid3_at(G, g);
        if (i == ia || i == ib) {
            double at = sum + 0.5 * ((double)first - r0);
            if (i == ia) below_a = at + part_of(r0, r1, xa - i, 1);
            if (i == ib) below_b = at + part_of(r0, r1, xb - i, 1);
        }
        sum += r1;
        r0 = r1;
    }
    double whole = sum + 0.5 * ((double)first - r0);
    if (ia >= n) below_a = whole;
    if (ib >= n) below_b = whole;
    double share = whole > 0 ? (below_b - below_a) / whole : fb - fa;
    return share < 0 ? 0 : share > 1 ? 1 : share;
}

/* ---- the dens block ------------------------------------------------------------- */

void vxt__sketch_put(const vxt__sketch *s, vxt__buf *b) {
    uint8_t *h = vxt__buf_grow(b, VXT__SKETCH_HEAD);
    if (!h) return;
    for (int k = 0; k < 3; k++)
        vxt__wr32(h + 4 * k, s->g.n[k]);
    vxt__wr32(h + 12, VXT__SKETCH_CODE_SQRT);
    vxt__wrf64(h + 16, s->scale);
    vxt__grid3_deflate(b, s->code, vxt__grid3_count(&s->g));
}

vxt_result vxt__sketch_parse(const uint8_t *p, uint64_t len, const double lo[3], const double hi[3],
                             uint64_t max_bytes, const vxt_allocator *a, vxt__sketch **out, vxt_diag *diag) {
    *out = NULL;
    VXT__FAIL_IF(len < VXT__SKETCH_HEAD + 8, diag, VXT_ERR_CORRUPT,
                 "block dens: length %llu, expected at least %d", (unsigned long long)len,
                 VXT__SKETCH_HEAD + 8);
    uint32_t n[3] = {vxt__rd32(p), vxt__rd32(p + 4), vxt__rd32(p + 8)}, enc = vxt__rd32(p + 12);
    VXT__FORWARD(vxt__grid3_check_dims(n, 1, max_bytes, "dens", diag));
    VXT__FAIL_IF(enc != VXT__SKETCH_CODE_SQRT, diag, VXT_ERR_UNSUPPORTED,
                 "dens.encoding = %u: this reader decodes 1 (square-root bytes)", enc);
    double scale = vxt__rdf64(p + 16);
    VXT__FAIL_IF(!(scale >= 0) || !isfinite(scale), diag, VXT_ERR_CORRUPT,
                 "dens.scale = %g: expected a finite density >= 0", scale);
    vxt__sketch *s = sketch_new(n, lo, hi, a);
    VXT__FAIL_IF(!s, diag, VXT_ERR_NOMEM, "out of memory for a %u x %u x %u sketch", n[0], n[1], n[2]);
    vxt_result r = vxt__grid3_inflate(p + VXT__SKETCH_HEAD, (size_t)(len - VXT__SKETCH_HEAD), s->code,
                                      vxt__grid3_count(&s->g), "dens", diag);
    if (r != VXT_OK) {
        vxt__sketch_free(s, a);
        return r;
    }
    s->scale = scale;
    decode_codes(s);
    *out = s;
    return VXT_OK;
}
