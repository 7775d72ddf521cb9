/* Radiance tables (format-spec 16): their lifetime and their block. */
#include "radiance.h"

#include "grid3.h"
#include "kind.h"

#include <math.h>
#include <string.h>

void vxt__radiance_free(vxt__radiance *R, const vxt_allocator *a) {
    if (!R) return;
    vxt__radiance_free_emission(R, a);
    for (int w = 0; w < 2; w++)
        for (int f = 0; f < VXT_FACES; f++)
            vxt__free(a, R->v[w][f]);
    vxt__free(a, R);
}

vxt__radiance *vxt__radiance_new(const vxt_texture *t) {
    vxt__radiance *R = vxt__calloc(t->ap, 1, sizeof *R);
    for (int c = 0; R && c < 3; c++)
        R->e_color[c] = 1; /* white unless a file or the options say otherwise */
    for (int w = 0; R && w < 2; w++)
        for (int f = 0; f < VXT_FACES; f++) {
            /* the last face holds no lines (none after it) yet has tiles: one
             * value, so that no tile's place is an offset from NULL */
            uint64_t n = vxt__face_values(t, f);
            if (n > SIZE_MAX / sizeof(float) ||
                !(R->v[w][f] = vxt__calloc(t->ap, n ? (size_t)n : 1, sizeof(float)))) {
                vxt__radiance_free(R, t->ap);
                return NULL;
            }
        }
    return R;
}

void vxt__radiance_put(const vxt_texture *t, vxt__buf *b) {
    const vxt__radiance *R = t->rad;
    uint8_t *h = vxt__buf_grow(b, VXT__RADI_HEAD);
    if (!h) return;
    uint64_t n = vxt__radiance_values(t);
    vxt__wr32(h, VXT__RADI_VERSION);
    vxt__wr32(h + 4, R->levels ? VXT__RADI_U16 : VXT__RADI_QUANT);
    vxt__wr32(h + 8, R->steps);
    vxt__wr32(h + 12, R->levels);
    for (int c = 0; c < 3; c++) {
        vxt__wrf64(h + 16 + 8 * c, R->color[c]);
        vxt__wrf64(h + 40 + 8 * c, R->albedo[c]);
    }
    vxt__wrf64(h + 64, R->g);
    if (!R->levels) {
        vxt__wrf64(h + 72, R->budget);
        vxt__radiance_put_quant(t, ((vxt__radiance *)R)->v, R->budget, b);
        return;
    }
    vxt__wr64(h + 72, 4 * n);
    uint8_t *raw = vxt__malloc(b->a, (size_t)(4 * n));
    if (!raw) {
        b->failed = 1;
        return;
    }
    size_t at = 0;
    for (int f = 0; f < VXT_FACES; f++)
        for (int w = 0; w < 2; w++) {
            uint16_t prev = 0; /* each array's codes as differences from the one before */
            for (uint64_t i = 0; i < vxt__face_values(t, f); i++, at += 2) {
                uint16_t c = vxt__radiance_code(R->v[w][f][i], R->levels), v = (uint16_t)(c - prev);
                prev = c;
                raw[at] = (uint8_t)v;
                raw[at + 1] = (uint8_t)(v >> 8);
            }
        }
    vxt__grid3_deflate(b, raw, (size_t)(4 * n));
    vxt__free(b->a, raw);
}

/* The header's recorded light: colour >= 0, albedo in [0, 1], |g| < 1. */
static vxt_result parse_head(const uint8_t *p, vxt__radiance *R, vxt_diag *diag) {
    uint32_t ver = vxt__rd32(p), enc = vxt__rd32(p + 4);
    VXT__FAIL_IF(ver != VXT__RADI_VERSION, diag, VXT_ERR_UNSUPPORTED,
                 "radi.version = %u: this reader reads 1", ver);
    VXT__FAIL_IF(enc != VXT__RADI_U16 && enc != VXT__RADI_QUANT, diag, VXT_ERR_UNSUPPORTED,
                 "radi.encoding = %u: this reader decodes 1 (16-bit codes) and 2 (codec 5 tiles)", enc);
    R->steps = vxt__rd32(p + 8);
    VXT__FAIL_IF(R->steps < 1 || R->steps > VXT__RADI_MAXSTEPS, diag, VXT_ERR_CORRUPT,
                 "radi.steps = %u: expected 1 .. %d", R->steps, VXT__RADI_MAXSTEPS);
    R->levels = vxt__rd32(p + 12);
    if (enc == VXT__RADI_QUANT) {
        R->budget = vxt__rdf64(p + 72);
        VXT__FAIL_IF(R->levels != 0, diag, VXT_ERR_CORRUPT, "radi.levels = %u: encoding 2 needs 0",
                     R->levels);
        VXT__FAIL_IF(!(R->budget > 0 && R->budget < 1), diag, VXT_ERR_CORRUPT,
                     "radi.budget = %g: expected 0 < budget < 1", R->budget);
    } else {
        VXT__FAIL_IF(R->levels < 1 || R->levels > 65535, diag, VXT_ERR_CORRUPT,
                     "radi.levels = %u: expected 1 .. 65535", R->levels);
    }
    for (int c = 0; c < 3; c++) {
        R->color[c] = vxt__rdf64(p + 16 + 8 * c);
        R->albedo[c] = vxt__rdf64(p + 40 + 8 * c);
        VXT__FAIL_IF(!(R->color[c] >= 0) || !isfinite(R->color[c]), diag, VXT_ERR_CORRUPT,
                     "radi.light_color[%d] = %g: expected a finite value >= 0", c, R->color[c]);
        VXT__FAIL_IF(!(R->albedo[c] >= 0 && R->albedo[c] <= 1), diag, VXT_ERR_CORRUPT,
                     "radi.albedo[%d] = %g: expected 0 .. 1", c, R->albedo[c]);
    }
    R->g = vxt__rdf64(p + 64);
    VXT__FAIL_IF(!(fabs(R->g) < 1), diag, VXT_ERR_CORRUPT, "radi.phase_g = %g: expected -1 < g < 1", R->g);
    return VXT_OK;
}

/* Decode the values; each code at most `levels` (S <= 1 - T <= 1: the
 * light's transmittance is at most 1). */
static vxt_result widen(vxt_texture *t, vxt__radiance *R, const uint8_t *raw, vxt_diag *diag) {
    size_t at = 0;
    for (int f = 0; f < VXT_FACES; f++)
        for (int w = 0; w < 2; w++) {
            uint16_t c = 0;
            for (uint64_t i = 0; i < vxt__face_values(t, f); i++, at += 2) {
                c = (uint16_t)(c + (raw[at] | raw[at + 1] << 8));
                VXT__FAIL_IF(c > R->levels, diag, VXT_ERR_CORRUPT,
                             "radi: face %d %s value %llu has code %u: expected 0 .. levels %u", f,
                             w ? "far" : "near", (unsigned long long)i, c, R->levels);
                R->v[w][f][i] = vxt__radiance_value(c, R->levels);
            }
        }
    return VXT_OK;
}

/* Encoding 1: the zlib'd codes, exactly raw_size bytes. */
static vxt_result parse_codes(vxt_texture *t, vxt__radiance *R, const uint8_t *p, uint64_t len,
                              vxt_diag *diag) {
    uint64_t n = vxt__radiance_values(t), raw_size = vxt__rd64(p + 72);
    VXT__FAIL_IF(raw_size != 4 * n, diag, VXT_ERR_CORRUPT,
                 "radi.raw_size = %llu: expected %llu (two 16-bit codes a line of level 0)",
                 (unsigned long long)raw_size, (unsigned long long)(4 * n));
    uint8_t *raw = vxt__malloc(t->ap, (size_t)(4 * n + 1));
    VXT__FAIL_IF(!raw, diag, VXT_ERR_NOMEM, "out of memory for radiance tables");
    vxt_result r = vxt__grid3_inflate(p + VXT__RADI_HEAD, (size_t)(len - VXT__RADI_HEAD), raw,
                                      (size_t)(4 * n), "radi", diag);
    if (r == VXT_OK) r = widen(t, R, raw, diag);
    vxt__free(t->ap, raw);
    return r;
}

/* Encoding 2: the streams, then every value a finite S at most 1 plus the
 * coding's error (S <= 1 - T <= 1). */
static vxt_result parse_coded(vxt_texture *t, vxt__radiance *R, const uint8_t *p, uint64_t len,
                              vxt_diag *diag) {
    VXT__FORWARD(vxt__radiance_parse_quant(t, R->v, R->budget, "radi", p + VXT__RADI_HEAD,
                                           (size_t)(len - VXT__RADI_HEAD), diag));
    for (int f = 0; f < VXT_FACES; f++)
        for (int w = 0; w < 2; w++)
            for (uint64_t i = 0; i < vxt__face_values(t, f); i++) {
                float v = R->v[w][f][i];
                VXT__FAIL_IF(!(v >= 0 && v <= 1 + 2 * R->budget), diag, VXT_ERR_CORRUPT,
                             "radi: face %d %s value %llu is %g: expected 0 .. 1 within the budget", f,
                             w ? "far" : "near", (unsigned long long)i, (double)v);
            }
    return VXT_OK;
}

vxt_result vxt__radiance_parse(vxt_texture *t, const uint8_t *p, uint64_t len, uint64_t max_bytes,
                               vxt_diag *diag) {
    VXT__FAIL_IF(len < VXT__RADI_HEAD + 8, diag, VXT_ERR_CORRUPT,
                 "block radi: length %llu, expected at least %d", (unsigned long long)len,
                 VXT__RADI_HEAD + 8);
    VXT__FAIL_IF(!vxt__kind_of(t)->radiance, diag, VXT_ERR_CORRUPT,
                 "block radi: radiance tables belong to face-pair tables (param 2), not param %d",
                 (int)t->param);
    uint64_t n = vxt__radiance_values(t);
    VXT__FAIL_IF(12 * n > max_bytes, diag, VXT_ERR_LIMIT,
                 "radi: %llu lines decode past max_decoded_bytes %llu", (unsigned long long)n,
                 (unsigned long long)max_bytes);
    vxt__radiance *R = vxt__radiance_new(t);
    vxt_result r =
        R ? parse_head(p, R, diag) : vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for radiance tables");
    if (r == VXT_OK) r = R->levels ? parse_codes(t, R, p, len, diag) : parse_coded(t, R, p, len, diag);
    if (r != VXT_OK) {
        vxt__radiance_free(R, t->ap);
        return r;
    }
    vxt__radiance_free(t->rad, t->ap);
    t->rad = R;
    return VXT_OK;
}
