/* The density sketch (format-spec 14): the share of a chord it gives a
 * segment, and its block's bytes (baked by bake/sketch_bake.c). */
#include "sketch.h"

#include "bytes.h"
#include "model.h"

#include <math.h>
#include <string.h>

vxt__sketch *vxt__sketch_new(const uint32_t n[3], const double lo[3], const double hi[3],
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
void vxt__sketch_decode(vxt__sketch *s) {
    size_t count = vxt__grid3_count(&s->g);
    for (size_t i = 0; i < count; i++) {
        double c = s->code[i] / 255.0;
        s->g.v[i] = (float)(s->scale * c * c);
    }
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
    vxt__sketch *s = vxt__sketch_new(n, lo, hi, a);
    VXT__FAIL_IF(!s, diag, VXT_ERR_NOMEM, "out of memory for a %u x %u x %u sketch", n[0], n[1], n[2]);
    vxt_result r = vxt__grid3_inflate(p + VXT__SKETCH_HEAD, (size_t)(len - VXT__SKETCH_HEAD), s->code,
                                      vxt__grid3_count(&s->g), "dens", diag);
    if (r != VXT_OK) {
        vxt__sketch_free(s, a);
        return r;
    }
    s->scale = scale;
    vxt__sketch_decode(s);
    *out = s;
    return VXT_OK;
}
