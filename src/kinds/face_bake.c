/* Per-face direction tables, the baking side (kind_face.c holds the kind and
 * its lookups): every direction of a spatial sample integrated, and the exact
 * taps the resolution search weighs a grid's error by. */
#include "face_weights.h"
#include "kind.h"

int vxt__lookup_taps(const vxt_texture *t, int face, double u, double v, double fa, double fb,
                     vxt__tap taps[64]) {
    const vxt__level *L = &t->lv[0];
    uint32_t J = L->grid[face][0], K = L->grid[face][1];
    size_t j0, js, k0, ks;
    float wu, wv;
    axis_weights(u * L->pos_scale[face][0] + t->pos_bias, J, &j0, &js, &wu);
    axis_weights(v * L->pos_scale[face][1] + t->pos_bias, K, &k0, &ks, &wv);
    size_t ia[4], ib[4];
    float wa[4], wb[4];
    int nd;
    if (t->interp == VXT_INTERP_CUBIC) {
        cubic_weights(fa, L->na, ia, wa);
        cubic_weights(fb, L->nb, ib, wb);
        nd = 4;
    } else {
        size_t a0, as, b0, bs;
        float x, y;
        axis_weights(fa, L->na, &a0, &as, &x);
        axis_weights(fb, L->nb, &b0, &bs, &y);
        ia[0] = a0, ia[1] = a0 + as, wa[0] = 1 - x, wa[1] = x;
        ib[0] = b0, ib[1] = b0 + bs, wb[0] = 1 - y, wb[1] = y;
        nd = 2;
    }
    uint32_t sj[4] = {(uint32_t)j0, (uint32_t)(j0 + js), (uint32_t)j0, (uint32_t)(j0 + js)};
    uint32_t sk[4] = {(uint32_t)k0, (uint32_t)k0, (uint32_t)(k0 + ks), (uint32_t)(k0 + ks)};
    float wc[4] = {(1 - wu) * (1 - wv), wu * (1 - wv), (1 - wu) * wv, wu * wv};
    int n = 0;
    for (int c = 0; c < 4; c++)
        for (int y = 0; y < nd; y++)
            for (int x = 0; x < nd; x++) {
                taps[n].j = sj[c];
                taps[n].k = sk[c];
                taps[n].a = (uint32_t)ia[x];
                taps[n].b = (uint32_t)ib[y];
                taps[n].w = wc[c] * wb[y] * wa[x];
                taps[n].g = -1;
                n++;
            }
    return n;
}

static double tau_from(const vxt_texture *t, const vxt_source *src, int f, const double p[3],
                       const double l[3]) {
    const vxt_face_info *F = &t->faces[f];
    double d[3];
    for (int i = 0; i < 3; i++)
        d[i] = l[0] * F->S[i] + l[1] * F->Up[i] + l[2] * F->N[i];
    double te = vxt__exit_distance(t->lo, t->hi, p, d);
    double tau = vxt_source_integrate(src, p, d, 0, te);
    return tau >= 0 ? tau : 0; /* a user callback's NaN or rounding below zero */
}

double vxt__sample_tau(const vxt_texture *t, const vxt_source *src, int f, uint32_t j, uint32_t k,
                       const double dl[3]) {
    double p[3];
    vxt__sample_point(t, f, j, k, p);
    return tau_from(t, src, f, p, dl);
}

/* The bake context: the na x nb face-local unit directions. */
vxt_result vxt__face_bake_begin(const vxt_texture *t, void **ctx) {
    size_t nd = (size_t)t->lv[0].na * t->lv[0].nb;
    double *dirs = vxt__malloc(t->ap, nd * 3 * sizeof(double));
    *ctx = dirs;
    if (!dirs) return VXT_ERR_NOMEM;
    for (uint32_t b = 0; b < t->lv[0].nb; b++)
        for (uint32_t a = 0; a < t->lv[0].na; a++)
            vxt_param_to_dir(t->param, t->lv[0].na, a, b, dirs + 3 * ((size_t)b * t->lv[0].na + a));
    return VXT_OK;
}

void vxt__face_bake_cell(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                         uint32_t k, float *out) {
    const double *dirs = ctx;
    double p[3];
    vxt__sample_point(t, f, j, k, p);
    size_t n = t->lv[0].per_cell[f];
    for (size_t s = 0; s < n; s++)
        out[s] = (float)tau_from(t, src, f, p, dirs + 3 * s);
}

void vxt__face_bake_end(const vxt_texture *t, void *ctx) {
    vxt__free(t->ap, ctx);
}

int vxt__face_taps(const vxt_texture *t, const vxt__entry *e, vxt__tap *out) {
    return vxt__lookup_taps(t, e->f, e->x[0], e->x[1], e->x[2], e->x[3], out);
}

/* rounded to what the table stores, as the lookup will see it */
double vxt__face_tap_value(const vxt_texture *t, const void *ctx, const vxt_source *src, int f,
                           const vxt__tap *tp) {
    const double *dirs = ctx;
    return (float)vxt__sample_tau(t, src, f, tp->j, tp->k, dirs + 3 * ((size_t)tp->b * t->lv[0].na + tp->a));
}

uint32_t vxt__face_default_tile(const vxt_texture *t) {
    (void)t;
    return 16;
}

/* Halve down to 3 directions or 2 cells. */
int vxt__face_default_levels(const vxt_texture *t) {
    int nodes = t->layout == VXT_LAYOUT_NODES;
    uint32_t na = t->lv[0].na, cells = 0;
    for (int f = 0; f < VXT_FACES; f++)
        for (int e = 0; e < 2; e++) {
            uint32_t c = t->faces[f].grid[e] - (nodes ? 1 : 0);
            if (c > cells) cells = c;
        }
    int count = 1; /* the halving rule of vxt__texture_prepare, on the largest axis */
    while (count < VXT__MAX_LEVELS && na > 3 && cells > 2) {
        na = (na - 1 + 1) / 2 + 1;
        cells = (cells + 1) / 2;
        count++;
    }
    return count;
}
