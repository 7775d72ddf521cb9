/* The light volume (format-spec 15): shadow rays from it and its block's
 * bytes (baked by bake/light_bake.c). */
#include "light.h"

#include "bytes.h"
#include "kind.h"

#include <math.h>
#include <string.h>

vxt__light *vxt__light_new(const uint32_t n[3], const double lo[3], const double hi[3],
                           const vxt_allocator *a) {
    vxt__light *L = vxt__calloc(a, 1, sizeof *L);
    if (!L) return NULL;
    if (vxt__grid3_init(&L->g, n, lo, hi, a) != VXT_OK ||
        !(L->code = vxt__malloc(a, vxt__grid3_count(&L->g) * sizeof *L->code))) {
        vxt__light_free(L, a);
        return NULL;
    }
    return L;
}

void vxt__light_free(vxt__light *L, const vxt_allocator *a) {
    if (!L) return;
    vxt__free(a, L->code);
    vxt__grid3_free(&L->g, a);
    vxt__free(a, L);
}

void vxt__light_decode(vxt__light *L) {
    size_t count = vxt__grid3_count(&L->g);
    for (size_t i = 0; i < count; i++)
        L->g.v[i] = (float)(L->code[i] / 65535.0);
}

/* ---- lookups --------------------------------------------------------------------- */

double vxt_light_transmittance(const vxt_texture *t, const double p[3]) {
    if (!t || !t->light) return 1;
    float c[3];
    vxt__grid3_coords(&t->light->g, p, c);
    return vxt__grid3_at(&t->light->g, c);
}

double vxt__light_tau(const vxt__light *L, const double p[3]) {
    float c[3];
    vxt__grid3_coords(&L->g, p, c);
    double T = vxt__grid3_at(&L->g, c);
    return -log(T > VXT__LIGHT_T_MIN ? (T < 1 ? T : 1) : VXT__LIGHT_T_MIN);
}

/* ---- the lite block ------------------------------------------------------------- */

/* Each x row as differences from the node before it (mod 2^16), little-endian:
 * neighbouring nodes see nearly the same path to the light. */
void vxt__light_put(const vxt__light *L, vxt__buf *b) {
    uint8_t *h = vxt__buf_grow(b, VXT__LIGHT_HEAD);
    if (!h) return;
    for (int k = 0; k < 3; k++)
        vxt__wr32(h + 4 * k, L->g.n[k]);
    vxt__wr32(h + 12, VXT__LIGHT_CODE_U16);
    for (int k = 0; k < 3; k++)
        vxt__wrf64(h + 16 + 8 * k, L->dir[k]);
    size_t count = vxt__grid3_count(&L->g);
    uint8_t *raw = vxt__malloc(b->a, 2 * count);
    if (!raw) {
        b->failed = 1;
        return;
    }
    for (size_t i = 0; i < count; i++) {
        uint16_t v = (uint16_t)(L->code[i] - (i % L->g.n[0] ? L->code[i - 1] : 0));
        raw[2 * i] = (uint8_t)v;
        raw[2 * i + 1] = (uint8_t)(v >> 8);
    }
    vxt__grid3_deflate(b, raw, 2 * count);
    vxt__free(b->a, raw);
}

vxt_result vxt__light_parse(const uint8_t *p, uint64_t len, const double lo[3], const double hi[3],
                            uint64_t max_bytes, const vxt_allocator *a, vxt__light **out, vxt_diag *diag) {
    *out = NULL;
    VXT__FAIL_IF(len < VXT__LIGHT_HEAD + 8, diag, VXT_ERR_CORRUPT,
                 "block lite: length %llu, expected at least %d", (unsigned long long)len,
                 VXT__LIGHT_HEAD + 8);
    uint32_t n[3] = {vxt__rd32(p), vxt__rd32(p + 4), vxt__rd32(p + 8)}, enc = vxt__rd32(p + 12);
    VXT__FORWARD(vxt__grid3_check_dims(n, 2, max_bytes, "lite", diag));
    VXT__FAIL_IF(enc != VXT__LIGHT_CODE_U16, diag, VXT_ERR_UNSUPPORTED,
                 "lite.encoding = %u: this reader decodes 1 (16-bit transmittance)", enc);
    double d[3] = {vxt__rdf64(p + 16), vxt__rdf64(p + 24), vxt__rdf64(p + 32)};
    double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    VXT__FAIL_IF(!(fabs(dl - 1) <= 1e-6), diag, VXT_ERR_CORRUPT,
                 "lite.direction = (%g, %g, %g): expected a unit vector", d[0], d[1], d[2]);
    vxt__light *L = vxt__light_new(n, lo, hi, a);
    VXT__FAIL_IF(!L, diag, VXT_ERR_NOMEM, "out of memory for a %u x %u x %u light volume", n[0], n[1], n[2]);
    memcpy(L->dir, d, sizeof d);
    size_t count = vxt__grid3_count(&L->g);
    vxt_result r = vxt__grid3_inflate(p + VXT__LIGHT_HEAD, (size_t)(len - VXT__LIGHT_HEAD),
                                      (uint8_t *)L->code, 2 * count, "lite", diag);
    if (r != VXT_OK) {
        vxt__light_free(L, a);
        return r;
    }
    const uint8_t *raw = (const uint8_t *)L->code; /* in place: each code read before it is written */
    uint16_t prev = 0;
    for (size_t i = 0; i < count; i++) {
        uint16_t v = (uint16_t)(raw[2 * i] | raw[2 * i + 1] << 8);
        prev = (uint16_t)((i % n[0] ? prev : 0) + v);
        L->code[i] = prev;
    }
    vxt__light_decode(L);
    *out = L;
    return VXT_OK;
}
