/* A part's light volume and radiance tables (format-spec 12, version 3) as
 * the file holds them: its section written and read, and the merge's share —
 * it checks the light volumes agree and places the radiance (and emission) as
 * it places the values.  Baking them: part_lit_bake.c. */
#include "bytes.h"
#include "light.h"
#include "part.h"
#include "radiance.h"

#include <math.h>
#include <zlib.h> /* crc32 */

void vxt__part_put_lit(uint8_t *p, const vxt_part *P) {
    const vxt_bake_options *o = &P->opt;
    memset(p, 0, VXT__PART_LIT_BYTES);
    vxt__wr32(p, (uint32_t)o->light_cells);
    vxt__wr32(p + 4, (uint32_t)(o->radiance != 0));
    vxt__wr32(p + 8, (uint32_t)o->radiance_steps);
    vxt__wr32(p + 12, (uint32_t)P->emission);
    for (int i = 0; i < 3; i++) {
        vxt__wrf64(p + 16 + 8 * i, o->light_dir[i]);
        vxt__wrf64(p + 40 + 8 * i, o->light_color[i]);
        vxt__wrf64(p + 64 + 8 * i, o->albedo[i]);
    }
    vxt__wrf64(p + 88, o->phase_g);
}

static void get_lit(const uint8_t *p, vxt_bake_options *o) {
    o->light_cells = (int)vxt__rd32(p);
    o->radiance = (int)vxt__rd32(p + 4);
    o->radiance_steps = (int)vxt__rd32(p + 8);
    for (int i = 0; i < 3; i++) {
        o->light_dir[i] = vxt__rdf64(p + 16 + 8 * i);
        o->light_color[i] = vxt__rdf64(p + 40 + 8 * i);
        o->albedo[i] = vxt__rdf64(p + 64 + 8 * i);
    }
    o->phase_g = vxt__rdf64(p + 88);
}

/* The section after the values: the lit options, the light volume and its
 * CRC, then (radiance) both ends' S as f32, zlib'd, and their CRC; with
 * emission, its scale and name and their CRC before that stream, which then
 * holds both ends' emission after S. */
vxt_result vxt__part_lit_bytes(const vxt_part *P, vxt__buf *b) {
    size_t at = b->len;
    uint8_t *h = vxt__buf_grow(b, VXT__PART_LIT_BYTES + 8);
    if (!h) return VXT_ERR_NOMEM;
    vxt__part_put_lit(h, P);
    vxt__wr64(h + VXT__PART_LIT_BYTES, P->light_len);
    if (vxt__buf_put(b, P->light_bytes, P->light_len) != 0 || !vxt__buf_grow(b, 4)) return VXT_ERR_NOMEM;
    vxt__wr32(b->p + b->len - 4, (uint32_t)crc32(0, b->p + at, (uInt)(b->len - 4 - at)));
    if (!P->opt.radiance) return VXT_OK;
    if (P->emission) {
        size_t e = b->len, body = 72 + (P->emission == 2 ? VXT__PART_EMIS_COLOR : 0);
        uint8_t *q = vxt__buf_grow(b, body + 4);
        if (!q) return VXT_ERR_NOMEM;
        memset(q, 0, body + 4);
        vxt__wrf64(q, P->emis_scale);
        memcpy(q + 8, P->emis_name, strlen(P->emis_name));
        for (int c = 0; c < 3 && P->emission == 2; c++)
            vxt__wrf64(q + 72 + 8 * c, P->emis_color[c]);
        vxt__wr32(q + body, (uint32_t)crc32(0, b->p + e, (uInt)body));
    }
    const float *ends[4] = {P->rad[0], P->rad[1], P->emis[0], P->emis[1]};
    return vxt__part_put_floats(P, ends, P->emission ? 4 : 2, b);
}

/* With emission: its scale (> 0), name (NUL-terminated in 64 bytes) and, coloured
 * (emission 2), its colour under their CRC; *used: the section's bytes. */
static vxt_result read_emission(const uint8_t *p, size_t n, vxt_part *P, size_t *used, const char *path,
                                vxt_diag *diag) {
    size_t body = 72 + (P->emission == 2 ? VXT__PART_EMIS_COLOR : 0);
    *used = body + 4;
    VXT__FAIL_IF(n < *used, diag, VXT_ERR_TRUNCATED, "%s: emission: %zu bytes, expected %zu", path, n, *used);
    uint32_t crc = (uint32_t)crc32(0, p, (uInt)body), stored = vxt__rd32(p + body);
    VXT__FAIL_IF(VXT__CRC_BAD(crc, stored), diag, VXT_ERR_CRC, "%s: emission CRC-32 %08x, stored %08x", path,
                 crc, stored);
    for (int c = 0; c < 3; c++) {
        P->emis_color[c] = P->emission == 2 ? vxt__rdf64(p + 72 + 8 * c) : 1;
        VXT__FAIL_IF(!(P->emis_color[c] >= 0) || !isfinite(P->emis_color[c]), diag, VXT_ERR_CORRUPT,
                     "%s: emission: colour[%d] %g (finite, >= 0)", path, c, P->emis_color[c]);
    }
    P->emis_scale = vxt__rdf64(p);
    memcpy(P->emis_name, p + 8, sizeof P->emis_name);
    VXT__FAIL_IF(!(P->emis_scale > 0) || !isfinite(P->emis_scale) || P->emis_name[63] != 0, diag,
                 VXT_ERR_CORRUPT, "%s: emission: scale %g (finite, > 0) or a name without its NUL", path,
                 P->emis_scale);
    return VXT_OK;
}

/* Both ends' S from the zlib stream at p (n bytes to the end of the file). */
static vxt_result read_radiance(const uint8_t *p, size_t n, vxt_part *P, const char *path, vxt_diag *diag) {
    VXT__FAIL_IF(n < 12, diag, VXT_ERR_TRUNCATED, "%s: radiance: %zu bytes, expected at least 12", path, n);
    uint64_t zn = vxt__rd64(p);
    VXT__FAIL_IF(zn != n - 12, diag, zn > n - 12 ? VXT_ERR_TRUNCATED : VXT_ERR_CORRUPT,
                 "%s: radiance: %llu compressed bytes declared, %zu in the file", path,
                 (unsigned long long)zn, n - 12);
    uint32_t crc = (uint32_t)crc32(0, p + 8, (uInt)zn), stored = vxt__rd32(p + 8 + zn);
    VXT__FAIL_IF(VXT__CRC_BAD(crc, stored), diag, VXT_ERR_CRC, "%s: radiance CRC-32 %08x, stored %08x", path,
                 crc, stored);
    float *got[4] = {NULL, NULL, NULL, NULL};
    /* S is a fraction of the light; the emission is bounded as the emis block's values */
    vxt_result r = vxt__part_get_floats(P, p + 8, zn, P->emission ? 4 : 2, P->emission ? 1e30f : 1, got);
    memcpy(P->rad, got, sizeof P->rad);
    memcpy(P->emis, got + 2, sizeof P->emis);
    for (uint64_t i = 0; r == VXT_OK && P->emission && i < 2 * P->value_count; i++)
        if (!(P->rad[i / P->value_count][i % P->value_count] <= 1)) r = VXT_ERR_CORRUPT;
    VXT__FAIL_IF(r != VXT_OK, diag, r, "%s: radiance: %s (%llu values a line end, %llu compressed bytes)",
                 path,
                 r == VXT_ERR_INFLATE ? "the zlib stream is malformed or of the wrong length"
                 : r == VXT_ERR_NOMEM ? "out of memory"
                                      : "a value outside 0 .. 1, or more values than the bytes can hold",
                 (unsigned long long)P->value_count, (unsigned long long)zn);
    return VXT_OK;
}

vxt_result vxt__part_lit_read(const uint8_t *p, size_t n, vxt_part *P, const char *path, vxt_diag *diag) {
    VXT__FAIL_IF(n < VXT__PART_LIT_BYTES + 12, diag, VXT_ERR_TRUNCATED,
                 "%s: light section: %zu bytes, expected at least %u", path, n, VXT__PART_LIT_BYTES + 12);
    get_lit(p, &P->opt);
    const vxt_bake_options *o = &P->opt;
    double dl = sqrt(o->light_dir[0] * o->light_dir[0] + o->light_dir[1] * o->light_dir[1] +
                     o->light_dir[2] * o->light_dir[2]);
    VXT__FAIL_IF(
        o->light_cells < 1 || o->light_cells > 1023 || (unsigned)o->radiance > 1 || !(dl > 0) ||
            !isfinite(dl) || vxt__rd32(p + 12) > 2u * (uint32_t)o->radiance,
        diag, VXT_ERR_CORRUPT,
        "%s: light section: light_cells %d (1 .. 1023), radiance %d (0, 1), emission %u (0, or 1 or 2 with "
        "radiance), direction of length %g (> 0)",
        path, o->light_cells, o->radiance, vxt__rd32(p + 12), dl);
    P->emission = (int)vxt__rd32(p + 12);
    if (o->radiance) VXT__FORWARD(vxt__radiance_check(o, diag));
    uint64_t len = vxt__rd64(p + VXT__PART_LIT_BYTES);
    size_t hb = VXT__PART_LIT_BYTES + 8;
    VXT__FAIL_IF(len > n - hb - 4, diag, VXT_ERR_TRUNCATED, "%s: light volume: %llu bytes declared, %zu left",
                 path, (unsigned long long)len, n - hb - 4);
    uint32_t crc = (uint32_t)crc32(0, p, (uInt)(hb + len)), stored = vxt__rd32(p + hb + len);
    VXT__FAIL_IF(VXT__CRC_BAD(crc, stored), diag, VXT_ERR_CRC, "%s: light section CRC-32 %08x, stored %08x",
                 path, crc, stored);
    /* parsed only to check it (the merge parses the first part's again), within what its
     * bytes can inflate to (zlib's 1032:1): a small file never asks for a large grid */
    vxt__light *L = NULL;
    uint64_t most = 1032 * len + 65536;
    VXT__FORWARD(vxt__light_parse(p + hb, len, P->box_min, P->box_max, most, P->ap, &L, diag));
    vxt__light_free(L, P->ap);
    P->light_bytes = vxt__malloc(P->ap, len ? (size_t)len : 1);
    VXT__FAIL_IF(!P->light_bytes, diag, VXT_ERR_NOMEM, "out of memory");
    memcpy(P->light_bytes, p + hb, (size_t)len);
    P->light_len = (size_t)len;
    size_t at = hb + (size_t)len + 4;
    if (P->emission) {
        size_t used = 0;
        VXT__FORWARD(read_emission(p + at, n - at, P, &used, path, diag));
        at += used;
    }
    if (o->radiance) return read_radiance(p + at, n - at, P, path, diag);
    VXT__FAIL_IF(at != n, diag, VXT_ERR_CORRUPT, "%s: %zu bytes past the light volume", path, n - at);
    return VXT_OK;
}

const char *vxt__part_lit_differs(const vxt_part *a, const vxt_part *b) {
    uint8_t x[VXT__PART_LIT_BYTES], y[VXT__PART_LIT_BYTES];
    vxt__part_put_lit(x, a);
    vxt__part_put_lit(y, b);
    if (memcmp(x, y, sizeof x)) return "the light and radiance options";
    if (a->emission && (a->emis_scale != b->emis_scale || strcmp(a->emis_name, b->emis_name) ||
                        memcmp(a->emis_color, b->emis_color, sizeof a->emis_color)))
        return "the emission's scale, name and colour";
    if (a->light_len != b->light_len ||
        (a->light_len && memcmp(a->light_bytes, b->light_bytes, a->light_len)))
        return "the light volume";
    return NULL;
}

vxt_result vxt__part_lit_place(vxt_texture *t, const vxt_part *const *parts, size_t n, vxt_diag *diag) {
    const vxt_part *A = parts[0];
    if (A->opt.light_cells <= 0) return VXT_OK;
    vxt__light *L = NULL;
    VXT__FORWARD(
        vxt__light_parse(A->light_bytes, A->light_len, t->lo, t->hi, (uint64_t)1 << 32, t->ap, &L, diag));
    vxt__light_free(t->light, t->ap);
    t->light = L;
    t->format_minor = vxt__format_minor(t);
    if (!A->opt.radiance) return VXT_OK;
    vxt_bake_options o = A->opt; /* a part baked here still points at its sources: not read */
    o.emission = NULL;
    o.emission_name = NULL;
    VXT__FORWARD(vxt__radiance_alloc(t, &o, diag));
    vxt__radiance *R = t->rad;
    if (A->emission) { /* what a whole bake's vxt__radiance_alloc records of its emission */
        VXT__FAIL_IF(vxt__radiance_new_emission(t, R) != VXT_OK, diag, VXT_ERR_NOMEM,
                     "out of memory for emission tables");
        R->e_scale = A->emis_scale;
        memcpy(R->e_name, A->emis_name, sizeof R->e_name);
        memcpy(R->e_color, A->emis_color, sizeof R->e_color);
    }
    t->format_minor = vxt__format_minor(t);
    for (size_t i = 0; i < n; i++)
        for (int w = 0; w < 2; w++) {
            vxt__part_runs(t, parts[i], (void *const *)R->v[w], parts[i]->rad[w], sizeof(float), 1);
            if (A->emission)
                vxt__part_runs(t, parts[i], (void *const *)R->e[w], parts[i]->emis[w], sizeof(float), 1);
        }
    return VXT_OK;
}
