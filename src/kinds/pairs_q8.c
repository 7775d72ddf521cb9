/* Face-pair tables held in 8 bits a value (vxt_texture_hold, VXT_RESIDENT_Q8):
 * a quarter of float32's memory, so tables that outgrow a cache level as
 * binary16 may fit as q8.  Each block -- one entry node's exit nodes on one
 * exit face, the 4 x 4 exit windows of a lookup never leave one -- holds
 * sqrt(tau) in 256 even steps between its least and greatest: a value is
 * (base + q step)^2.  The square root spends the steps where transmittance
 * moves (|dT/ds| = 2 s exp(-s^2) <= 0.86), so one held value's error in T is
 * at most 0.43 step; the largest errors in tau and in T over every held value
 * are measured as the tables are held (vxt_info.resident_max_dtau, _dt). */
#include "kind.h"
#include "store.h"

#include <math.h>
#include <string.h>

#if defined(__GNUC__)
typedef float v4f __attribute__((vector_size(16)));
typedef uint8_t v4b __attribute__((vector_size(4)));

#if defined(__SSE2__)
#include <emmintrin.h>
/* x86-64's baseline has no byte-to-int widening instruction, and a compiler
 * widens __builtin_convertvector's bytes one at a time: two unpacks with zero instead */
static inline v4f widen4_q8(const uint8_t *p) {
    int32_t w;
    memcpy(&w, p, sizeof w); /* unaligned */
    __m128i z = _mm_setzero_si128(), b = _mm_cvtsi32_si128(w);
    return (v4f)_mm_cvtepi32_ps(_mm_unpacklo_epi16(_mm_unpacklo_epi8(b, z), z));
}
#else
static inline v4f widen4_q8(const uint8_t *p) {
    v4b b;
    memcpy(&b, p, sizeof b); /* unaligned */
    return __builtin_convertvector(b, v4f);
}
#endif

static inline v4f load4_q8(const uint8_t *p, float base, float step) {
    v4f s = base + widen4_q8(p) * step;
    return s * s;
}

/* The block parameters of spatial sample (j, k) of face f toward exit face g. */
static inline const float *block_of(const vxt__level *L, int f, size_t cell, int g) {
    return L->q8p[f] + cell * (2 * VXT_FACES) + 2 * (size_t)g;
}

/* Catmull-Rom with four taps on every axis as the float32 kernel (16 entry
 * nodes' 4 x 4 exit blocks, each decoded with its block's base and step);
 * otherwise every tap of nonzero weight. */
float vxt__pairs_q8_sum(const vxt_texture *t, int l, const vxt__entry *e, const vxt__axis ax[4]) {
    const vxt__level *L = &t->lv[l];
    int f = e->f, g = e->g;
    size_t per = L->per_cell[f], row = L->grid[g][0], J = L->grid[f][0];
    size_t cell0 = ax[1].i0 * J + ax[0].i0;
    const uint8_t *tab = L->q8[f] + cell0 * per + L->exit_off[f][g] + ax[3].i0 * row + ax[2].i0;
    v4f ju = {ax[2].w[0], ax[2].w[1], ax[2].w[2], ax[2].w[3]}, acc = {0, 0, 0, 0};
    if (ax[0].n == 4 && ax[1].n == 4 && ax[2].n == 4 && ax[3].n == 4) {
        v4f wx[4];
        for (int y = 0; y < 4; y++)
            wx[y] = ju * ax[3].w[y];
        const v4f wa = {ax[0].w[0], ax[0].w[1], ax[0].w[2], ax[0].w[3]};
        for (int b = 0; b < 4; b++) {
            const v4f wab = wa * ax[1].w[b]; /* w_b w_a, as the float32 kernel forms them */
            for (int a = 0; a < 4; a++) {
                size_t c = (size_t)b * J + (size_t)a;
                const uint8_t *r = tab + c * per;
                const float *p = block_of(L, f, cell0 + c, g);
                v4f s = load4_q8(r, p[0], p[1]) * wx[0] + load4_q8(r + row, p[0], p[1]) * wx[1] +
                        load4_q8(r + 2 * row, p[0], p[1]) * wx[2] + load4_q8(r + 3 * row, p[0], p[1]) * wx[3];
                acc += s * wab[a];
            }
        }
        return (acc[0] + acc[1]) + (acc[2] + acc[3]);
    }
    float sum = 0;
    for (int b = 0; b < ax[1].n; b++)
        for (int a = 0; a < ax[0].n; a++) {
            float w = ax[1].w[b] * ax[0].w[a];
            if (w == 0) continue; /* the border kernels' zero taps */
            size_t c = (size_t)b * J + (size_t)a;
            const uint8_t *r = tab + c * per;
            const float *p = block_of(L, f, cell0 + c, g);
            float s = 0;
            for (int y = 0; y < ax[3].n; y++, r += row) {
                float rs = 0;
                for (int x = 0; x < ax[2].n; x++) {
                    float v = p[0] + (float)r[x] * p[1];
                    rs += ax[2].w[x] * (v * v);
                }
                s += ax[3].w[y] * rs;
            }
            sum += w * s;
        }
    return sum;
}

/* One block: n values at src to q at dst, its base and step at p; the
 * largest errors in tau and T into *dtau, *dt. */
static void hold_block(const float *src, uint8_t *dst, size_t n, float *p, double *dtau, double *dt) {
    float lo = INFINITY, hi = 0;
    for (size_t i = 0; i < n; i++) {
        float s = sqrtf(src[i]);
        lo = s < lo ? s : lo;
        hi = s > hi ? s : hi;
    }
    if (!(lo <= hi)) lo = hi = 0; /* an empty block */
    float step = (hi - lo) / 255.0f;
    p[0] = lo;
    p[1] = step;
    for (size_t i = 0; i < n; i++) {
        float s = sqrtf(src[i]), q = step > 0 ? rintf((s - lo) / step) : 0;
        q = q < 0 ? 0 : q > 255 ? 255 : q;
        dst[i] = (uint8_t)q;
        float v = lo + q * step;
        v *= v;
        double et = fabs((double)v - src[i]), eT = fabs(exp(-(double)v) - exp(-(double)src[i]));
        *dtau = et > *dtau ? et : *dtau;
        *dt = eT > *dt ? eT : *dt;
    }
}

/* One level's face: every sample's blocks (exit faces after f). */
static void hold_face(const vxt__level *L, int f, uint8_t *q, float *p, double *dtau, double *dt) {
    size_t cells = (size_t)L->grid[f][0] * L->grid[f][1], per = L->per_cell[f];
    for (size_t c = 0; c < cells; c++)
        for (int g = f + 1; g < VXT_FACES; g++) {
            size_t at = c * per + L->exit_off[f][g], n = (size_t)L->grid[g][0] * L->grid[g][1];
            hold_block(L->tab[f] + at, q + at, n, p + c * (2 * VXT_FACES) + 2 * (size_t)g, dtau, dt);
        }
}

static void free_held(vxt_texture *t, uint8_t *q[][VXT_FACES], float *p[][VXT_FACES]) {
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            vxt__free(t->ap, q[l][f]);
            vxt__free(t->ap, p[l][f]);
        }
}

vxt_result vxt__pairs_hold_q8(vxt_texture *t, vxt_diag *diag) {
    VXT__FAIL_IF(vxt__lazy_of(t) || vxt__incomplete(t), diag, VXT_ERR_UNSUPPORTED,
                 "q8 tables: the texture must be resident and complete (this one is %s)",
                 vxt__lazy_of(t) ? "lazy" : "a stream still arriving");
    uint8_t *q[VXT__MAX_LEVELS][VXT_FACES] = {{NULL}};
    float *p[VXT__MAX_LEVELS][VXT_FACES] = {{NULL}};
    double dtau = 0, dt = 0;
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            const vxt__level *L = &t->lv[l];
            uint64_t n = vxt__level_face_values(L, f);
            size_t cells = (size_t)L->grid[f][0] * L->grid[f][1];
            q[l][f] = vxt__malloc(t->ap, n ? (size_t)n : 1);
            p[l][f] = vxt__malloc(t->ap, cells * 2 * VXT_FACES * sizeof(float));
            if (!q[l][f] || !p[l][f]) { /* the texture stays as it was */
                free_held(t, q, p);
                return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for level %d face %d's q8 table", l, f);
            }
            memset(p[l][f], 0, cells * 2 * VXT_FACES * sizeof(float));
            hold_face(L, f, q[l][f], p[l][f], &dtau, &dt);
        }
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            vxt__free(t->ap, t->lv[l].tab[f]);
            t->lv[l].tab[f] = NULL;
            t->lv[l].q8[f] = q[l][f];
            t->lv[l].q8p[f] = p[l][f];
        }
    t->q8 = 1;
    t->held_max_dtau = dtau;
    t->held_max_dt = dt;
    return VXT_OK;
}
#else
float vxt__pairs_q8_sum(const vxt_texture *t, int l, const vxt__entry *e, const vxt__axis ax[4]) {
    (void)t, (void)l, (void)e, (void)ax;
    return 0;
}
vxt_result vxt__pairs_hold_q8(vxt_texture *t, vxt_diag *diag) {
    (void)t;
    return vxt__fail(diag, VXT_ERR_UNSUPPORTED, "q8 tables: this build has no vector extensions");
}
#endif /* __GNUC__ */

float vxt__q8_at(const vxt__level *L, int f, size_t cell, size_t i) {
    int g = f + 1;
    while (g + 1 < VXT_FACES && i >= L->exit_off[f][g + 1])
        g++;
    const float *p = L->q8p[f] + cell * (2 * VXT_FACES) + 2 * (size_t)g;
    float v = p[0] + (float)L->q8[f][cell * L->per_cell[f] + i] * p[1];
    return v * v;
}
