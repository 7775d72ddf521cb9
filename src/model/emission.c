/* Emission tables (format-spec 16.4): for every face-pair line, the light
 * emitted inside it that reaches each of its ends, in the radiance tables'
 * layout; and their block, emis.  Unlike S they are not a fraction of a
 * light: encoding 1 keeps float32 values, encoding 3 (emission_codes.c)
 * codes of a step per run rather than codes of [0, 1]. */
#include "radiance.h"

#include "grid3.h"

#include <math.h>
#include <string.h>

#define EMIS_HEAD    40   /* version 1's header; version 2 adds the colour */
#define EMIS_COLORED 2    /* the version whose header records a colour */
#define EMIS_F32     1    /* float32 values, zlib */
#define EMIS_QUANT   2    /* codec 5 streams a tile, within the budget */
#define EMIS_CODES   3    /* 16-bit codes of a step a run, zlib */
#define EMIS_MAX     1e30 /* a value's bound: sums of 256 weighted taps stay finite */

vxt_result vxt__radiance_new_emission(const vxt_texture *t, vxt__radiance *R) {
    for (int w = 0; w < 2; w++)
        for (int f = 0; f < VXT_FACES; f++) {
            uint64_t n = vxt__face_values(t, f);
            if (n > SIZE_MAX / sizeof(float) ||
                !(R->e[w][f] = vxt__calloc(t->ap, n ? (size_t)n : 1, sizeof(float))))
                return VXT_ERR_NOMEM; /* the caller frees R, and with it what was allocated */
        }
    return VXT_OK;
}

void vxt__emission_put(const vxt_texture *t, vxt__buf *b) {
    const vxt__radiance *R = t->rad;
    size_t name = strlen(R->e_name), head = EMIS_HEAD + (vxt__emission_colored(R) ? 24 : 0);
    uint8_t *h = vxt__buf_grow(b, head);
    if (!h || vxt__buf_put(b, R->e_name, name) != 0) {
        b->failed = 1;
        return;
    }
    h = b->p + b->len - name - head; /* the put may have moved the buffer */
    uint64_t n = vxt__radiance_values(t);
    uint32_t enc = R->e_budget > 0 ? EMIS_QUANT : R->e_float32 ? EMIS_F32 : EMIS_CODES;
    vxt__wr32(h, vxt__emission_colored(R) ? EMIS_COLORED : 1);
    vxt__wr32(h + 4, enc);
    vxt__wrf64(h + 8, R->e_scale);
    vxt__wrf64(h + 16, R->e_budget);
    vxt__wr64(h + 24, enc == EMIS_F32 ? 8 * n : enc == EMIS_CODES ? vxt__emission_codes_size(t) : 0);
    vxt__wr32(h + 32, (uint32_t)name);
    vxt__wr32(h + 36, 0);
    for (int c = 0; c < 3 && vxt__emission_colored(R); c++)
        vxt__wrf64(h + EMIS_HEAD + 8 * c, R->e_color[c]);
    if (R->e_budget > 0) {
        vxt__radiance_put_quant(t, ((vxt__radiance *)R)->e, R->e_budget, b);
        return;
    }
    if (enc == EMIS_CODES) {
        vxt__emission_put_codes(t, b);
        return;
    }
    uint8_t *raw = vxt__malloc(b->a, (size_t)(8 * n));
    if (!raw) {
        b->failed = 1;
        return;
    }
    size_t at = 0;
    for (int f = 0; f < VXT_FACES; f++)
        for (int w = 0; w < 2; w++)
            for (uint64_t i = 0; i < vxt__face_values(t, f); i++, at += 4)
                vxt__wrf32(raw + at, R->e[w][f][i]);
    vxt__grid3_deflate(b, raw, (size_t)(8 * n));
    vxt__free(b->a, raw);
}

/* The version: 1 (white), or 2 and its colour, each channel finite and >= 0;
 * *head the header's bytes before the name. */
static vxt_result parse_version(const uint8_t *p, uint64_t len, vxt__radiance *R, size_t *head,
                                vxt_diag *diag) {
    uint32_t ver = vxt__rd32(p);
    VXT__FAIL_IF(ver != 1 && ver != EMIS_COLORED, diag, VXT_ERR_UNSUPPORTED,
                 "emis.version = %u: this reader reads 1 and 2", ver);
    *head = EMIS_HEAD + (ver == EMIS_COLORED ? 24 : 0);
    VXT__FAIL_IF(len < *head + 8, diag, VXT_ERR_CORRUPT, "block emis: length %llu, expected at least %zu",
                 (unsigned long long)len, *head + 8);
    for (int c = 0; c < 3; c++) {
        R->e_color[c] = ver == EMIS_COLORED ? vxt__rdf64(p + EMIS_HEAD + 8 * c) : 1;
        VXT__FAIL_IF(!(R->e_color[c] >= 0) || !isfinite(R->e_color[c]), diag, VXT_ERR_CORRUPT,
                     "emis.color[%d] = %g: expected a finite value >= 0", c, R->e_color[c]);
    }
    return VXT_OK;
}

/* The header: version (and colour), encoding, a scale > 0, a budget for
 * encoding 2 alone, the raw size encodings 1 and 3 inflate to, and the name;
 * *head + *name: where the values begin. */
static vxt_result parse_head(const vxt_texture *t, const uint8_t *p, uint64_t len, vxt__radiance *R,
                             uint32_t *enc, size_t *head, uint32_t *name, vxt_diag *diag) {
    VXT__FORWARD(parse_version(p, len, R, head, diag));
    *enc = vxt__rd32(p + 4);
    VXT__FAIL_IF(
        *enc != EMIS_F32 && *enc != EMIS_QUANT && *enc != EMIS_CODES, diag, VXT_ERR_UNSUPPORTED,
        "emis.encoding = %u: this reader decodes 1 (float32), 2 (codec 5 tiles) and 3 (16-bit codes)", *enc);
    R->e_scale = vxt__rdf64(p + 8);
    R->e_budget = vxt__rdf64(p + 16);
    R->e_float32 = *enc == EMIS_F32; /* written again as read */
    uint64_t raw = vxt__rd64(p + 24), want = *enc == EMIS_F32     ? 8 * vxt__radiance_values(t)
                                             : *enc == EMIS_CODES ? vxt__emission_codes_size(t)
                                                                  : 0;
    *name = vxt__rd32(p + 32);
    VXT__FAIL_IF(!(R->e_scale > 0) || !isfinite(R->e_scale), diag, VXT_ERR_CORRUPT,
                 "emis.scale = %g: expected a finite value > 0", R->e_scale);
    VXT__FAIL_IF(*enc == EMIS_QUANT ? !(R->e_budget > 0 && R->e_budget < 1) : R->e_budget != 0, diag,
                 VXT_ERR_CORRUPT, "emis.budget = %g: expected %s", R->e_budget,
                 *enc == EMIS_QUANT ? "0 < budget < 1 (encoding 2)" : "0 (encodings 1 and 3)");
    VXT__FAIL_IF(raw != want, diag, VXT_ERR_CORRUPT, "emis.raw_size = %llu: expected %llu (encoding %u: %s)",
                 (unsigned long long)raw, (unsigned long long)want, *enc,
                 *enc == EMIS_F32     ? "two float32 a line of level 0"
                 : *enc == EMIS_CODES ? "two 16-bit codes a line and two steps a spatial sample of level 0"
                                      : "0");
    VXT__FAIL_IF(*name >= sizeof R->e_name || *name > len - *head || vxt__rd32(p + 36) != 0, diag,
                 VXT_ERR_CORRUPT,
                 "emis.name_length = %u (expected 0 .. %zu, within the block) or reserved %u != 0", *name,
                 sizeof R->e_name - 1, vxt__rd32(p + 36));
    memcpy(R->e_name, p + *head, *name);
    R->e_name[*name] = 0;
    VXT__FAIL_IF(memchr(R->e_name, 0, *name) != NULL, diag, VXT_ERR_CORRUPT, "emis.name: holds a NUL byte");
    return VXT_OK;
}

/* Encoding 1: exactly 8 bytes a line inflated, each value as float32. */
static vxt_result parse_f32(vxt_texture *t, vxt__radiance *R, const uint8_t *p, size_t n, vxt_diag *diag) {
    uint64_t want = 8 * vxt__radiance_values(t);
    uint8_t *raw = vxt__malloc(t->ap, (size_t)want + 1);
    VXT__FAIL_IF(!raw, diag, VXT_ERR_NOMEM, "out of memory for emission tables");
    vxt_result r = vxt__grid3_inflate(p, n, raw, (size_t)want, "emis", diag);
    size_t at = 0;
    for (int f = 0; f < VXT_FACES && r == VXT_OK; f++)
        for (int w = 0; w < 2; w++)
            for (uint64_t i = 0; i < vxt__face_values(t, f); i++, at += 4)
                R->e[w][f][i] = vxt__rdf32(raw + at);
    vxt__free(t->ap, raw);
    return r;
}

/* Every value finite, >= 0 and at most EMIS_MAX (encoding 2: within its budget below 0). */
static vxt_result check_values(const vxt_texture *t, const vxt__radiance *R, vxt_diag *diag) {
    for (int f = 0; f < VXT_FACES; f++)
        for (int w = 0; w < 2; w++)
            for (uint64_t i = 0; i < vxt__face_values(t, f); i++) {
                float v = R->e[w][f][i];
                VXT__FAIL_IF(!(v >= -2 * R->e_budget && v <= EMIS_MAX), diag, VXT_ERR_CORRUPT,
                             "emis: face %d %s value %llu is %g: expected 0 .. %g", f, w ? "far" : "near",
                             (unsigned long long)i, (double)v, EMIS_MAX);
            }
    return VXT_OK;
}

vxt_result vxt__emission_parse(vxt_texture *t, const uint8_t *p, uint64_t len, uint64_t max_bytes,
                               vxt_diag *diag) {
    VXT__FAIL_IF(!t->rad, diag, VXT_ERR_CORRUPT, "block emis: without radiance tables (a radi block)");
    VXT__FAIL_IF(len < EMIS_HEAD + 8, diag, VXT_ERR_CORRUPT, "block emis: length %llu, expected at least %d",
                 (unsigned long long)len, EMIS_HEAD + 8);
    uint64_t n = vxt__radiance_values(t);
    VXT__FAIL_IF(20 * n > max_bytes, diag, VXT_ERR_LIMIT,
                 "emis: %llu lines decode past max_decoded_bytes %llu", (unsigned long long)n,
                 (unsigned long long)max_bytes);
    vxt__radiance *R = t->rad;
    uint32_t enc = 0, name = 0;
    size_t head = EMIS_HEAD;
    vxt_result r = vxt__radiance_new_emission(t, R);
    if (r != VXT_OK) r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for emission tables");
    if (r == VXT_OK) r = parse_head(t, p, len, R, &enc, &head, &name, diag);
    if (r == VXT_OK) {
        const uint8_t *v = p + head + name;
        size_t vn = (size_t)(len - head - name);
        r = enc == EMIS_F32     ? parse_f32(t, R, v, vn, diag)
            : enc == EMIS_CODES ? vxt__emission_parse_codes(t, v, vn, diag)
                                : vxt__radiance_parse_quant(t, R->e, R->e_budget, "emis", v, vn, diag);
    }
    if (r == VXT_OK) r = check_values(t, R, diag);
    if (r != VXT_OK) vxt__radiance_free_emission(R, t->ap);
    return r;
}

void vxt__radiance_free_emission(vxt__radiance *R, const vxt_allocator *a) {
    for (int w = 0; w < 2; w++)
        for (int f = 0; f < VXT_FACES; f++) {
            vxt__free(a, R->e[w][f]);
            R->e[w][f] = NULL;
        }
}
