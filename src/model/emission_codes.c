/* Emission tables' encoding 3 (format-spec 16.4): 16-bit codes of a step per
 * run.  X is not a fraction of a light as S is, so no one step fits every
 * file; one per entry node and end (a lookup blends values of 16 such runs)
 * holds each value within half a step, 2^-16 of its run's largest.  The step
 * is a power of two, so quantizing quantized values changes nothing: the
 * values a part keeps merge into a whole bake's codes, byte for byte. */
#include "radiance.h"

#include "grid3.h"

#include <math.h>

#define STEP_MIN (-126) /* 2^-126: values below 2^-111 code as 0 */
#define STEP_MAX 83     /* 65535 x 2^83 < 1e30, every value's bound */

/* The least k with every value at most 65535 x 2^k (clamped to the range). */
static int run_step(const float *v, size_t n) {
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = v[i] > m ? v[i] : m; /* NaN: not taken */
    if (!(m > 0)) return STEP_MIN;
    int k;
    frexp(m, &k);
    k -= 16; /* m < 2^(k+16): 65535 x 2^k is at most one doubling short of m, never past it */
    while (k < STEP_MAX && ldexp(65535.0, k) < m)
        k++;
    return k < STEP_MIN ? STEP_MIN : k > STEP_MAX ? STEP_MAX : k;
}

static uint16_t code_of(float v, int k) {
    double c = floor(ldexp(v, -k) + 0.5);
    return !(c > 0) ? 0 : c > 65535 ? 65535 : (uint16_t)c;
}

void vxt__emission_quantize(float *v, size_t n) {
    int k = run_step(v, n);
    for (size_t i = 0; i < n; i++)
        v[i] = ldexpf((float)code_of(v[i], k), k);
}

/* Face f's runs: one a spatial sample, of per_cell values. */
static uint64_t face_runs(const vxt_texture *t, int f) {
    return (uint64_t)t->lv[0].grid[f][0] * t->lv[0].grid[f][1];
}

uint64_t vxt__emission_codes_size(const vxt_texture *t) {
    uint64_t n = 0;
    for (int f = 0; f < VXT_FACES; f++)
        n += 2 * (face_runs(t, f) + 2 * vxt__face_values(t, f));
    return n;
}

/* One face and end: its runs' steps (a signed byte each), then its codes as
 * differences modulo 2^16 from the code before (section 16.2's rule). */
static size_t put_face(const vxt_texture *t, int f, const float *v, uint8_t *raw) {
    size_t per = t->lv[0].per_cell[f], runs = (size_t)face_runs(t, f), at = runs;
    uint16_t prev = 0;
    for (size_t c = 0; c < runs; c++) {
        int k = run_step(v + c * per, per);
        raw[c] = (uint8_t)(int8_t)k;
        for (size_t s = 0; s < per; s++, at += 2) {
            uint16_t code = code_of(v[c * per + s], k), d = (uint16_t)(code - prev);
            prev = code;
            raw[at] = (uint8_t)d;
            raw[at + 1] = (uint8_t)(d >> 8);
        }
    }
    return at;
}

void vxt__emission_put_codes(const vxt_texture *t, vxt__buf *b) {
    size_t n = (size_t)vxt__emission_codes_size(t), at = 0;
    uint8_t *raw = vxt__malloc(b->a, n ? n : 1);
    if (!raw) {
        b->failed = 1;
        return;
    }
    for (int f = 0; f < VXT_FACES; f++)
        for (int w = 0; w < 2; w++)
            at += put_face(t, f, t->rad->e[w][f], raw + at);
    vxt__grid3_deflate(b, raw, n);
    vxt__free(b->a, raw);
}

static vxt_result get_face(const vxt_texture *t, int f, int w, const uint8_t *raw, float *v, size_t *used,
                           vxt_diag *diag) {
    size_t per = t->lv[0].per_cell[f], runs = (size_t)face_runs(t, f), at = runs;
    uint16_t code = 0;
    for (size_t c = 0; c < runs; c++) {
        int k = (int8_t)raw[c];
        VXT__FAIL_IF(k < STEP_MIN || k > STEP_MAX, diag, VXT_ERR_CORRUPT,
                     "emis: face %d %s run %zu has step 2^%d: expected 2^%d .. 2^%d", f, w ? "far" : "near",
                     c, k, STEP_MIN, STEP_MAX);
        for (size_t s = 0; s < per; s++, at += 2) {
            code = (uint16_t)(code + (raw[at] | raw[at + 1] << 8));
            v[c * per + s] = ldexpf((float)code, k);
        }
    }
    *used = at;
    return VXT_OK;
}

vxt_result vxt__emission_parse_codes(vxt_texture *t, const uint8_t *p, size_t n, vxt_diag *diag) {
    size_t want = (size_t)vxt__emission_codes_size(t), at = 0, used = 0;
    uint8_t *raw = vxt__malloc(t->ap, want + 1);
    VXT__FAIL_IF(!raw, diag, VXT_ERR_NOMEM, "out of memory for emission tables");
    vxt_result r = vxt__grid3_inflate(p, n, raw, want, "emis", diag);
    for (int f = 0; f < VXT_FACES && r == VXT_OK; f++)
        for (int w = 0; w < 2 && r == VXT_OK; w++, at += used)
            r = get_face(t, f, w, raw + at, t->rad->e[w][f], &used, diag);
    vxt__free(t->ap, raw);
    return r;
}
