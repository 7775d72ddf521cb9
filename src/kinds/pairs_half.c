/* Face-pair tables held as binary16 (vxt_texture_hold_half): half the memory
 * of float32 tables, so twice the lines per cache level.  A Catmull-Rom pair
 * lookup reads about 64 cache lines from 16 entry nodes' runs; with the
 * demo cloud's 24-cell tables (23 MB as float32, 12 MB as binary16, beside
 * the host's L3) single lookups measured 1.5x faster (docs/benchmarks.md).
 * Widening is exact (F16C where the CPU has it, else four integer vector
 * operations), so both paths answer bit for bit alike. */
#include "kind.h"
#include "store.h"

#include <math.h>
#include <string.h>

#if defined(__GNUC__)
typedef float v4f __attribute__((vector_size(16)));
typedef int32_t v4i __attribute__((vector_size(16)));
typedef uint16_t v4h __attribute__((vector_size(8)));

/* Held values are finite, >= 0 and normal or zero (hold_level): their bits
 * shifted into a binary32's place, rescaled by 2^(127 - 15), are the value. */
static inline float vxt__half_widen(uint16_t h) {
    uint32_t b = (uint32_t)h << 13;
    float f;
    memcpy(&f, &b, sizeof f);
    return f * 0x1p112f;
}

static inline v4f load4_soft(const uint16_t *p) {
    v4h h;
    memcpy(&h, p, sizeof h); /* unaligned */
    v4i b = __builtin_convertvector(h, v4i) << 13;
    return (v4f)b * 0x1p112f;
}

#define HALF_FN    sum_soft
#define HALF_ATTR  /* any target */
#define HALF_LOAD4 load4_soft
#include "pairs_half_kernel.h"
#undef HALF_FN
#undef HALF_ATTR
#undef HALF_LOAD4

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#include <immintrin.h>
#define HAVE_F16C 1
__attribute__((target("f16c"))) static inline v4f load4_f16c(const uint16_t *p) {
    return (v4f)_mm_cvtph_ps(_mm_loadl_epi64((const __m128i *)(const void *)p));
}
#define HALF_FN    sum_f16c
#define HALF_ATTR  __attribute__((target("f16c")))
#define HALF_LOAD4 load4_f16c
#include "pairs_half_kernel.h"
#endif

float vxt__pairs_half_sum(const vxt_texture *t, int l, const vxt__entry *e, const vxt__axis ax[4]) {
#if defined(HAVE_F16C)
    if (t->half == VXT__HALF_F16C) return sum_f16c(&t->lv[l], e, ax);
#endif
    return sum_soft(&t->lv[l], e, ax);
}

/* Round to nearest; values below binary16's least normal (6.1e-5, a
 * transmittance within 6.1e-5 of 1) to 0, so no widening meets a subnormal
 * (slow on some cores), and above its largest finite (65504) to it. */
static void hold_level(const float *src, uint16_t *dst, uint64_t n, double *dtau, double *dt) {
    for (uint64_t i = 0; i < n; i++) {
        float v = src[i];
        v = v >= 0x1p-14f ? v : 0; /* NaN too */
        dst[i] = vxt__f32_to_f16(v < 65504.0f ? v : 65504.0f);
        double w = vxt__f16_to_f32(dst[i]), et = fabs(w - src[i]), eT = fabs(exp(-w) - exp(-(double)src[i]));
        *dtau = et > *dtau ? et : *dtau;
        *dt = eT > *dt ? eT : *dt;
    }
}

/* F16C's instructions are VEX-coded: the CPU must have them and the OS must
 * save the AVX state (CPUID.1:ECX bits 27-29, XCR0 bits 1-2).  CPUID rather
 * than __builtin_cpu_supports, whose feature names differ between compilers. */
static int cpu_half_path(void) {
#if defined(HAVE_F16C)
    unsigned a, b, c, d;
    if (__get_cpuid(1, &a, &b, &c, &d) && (c >> 27 & 7u) == 7u) {
        unsigned lo, hi;
        __asm__("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
        if ((lo & 6u) == 6u) return VXT__HALF_F16C;
    }
#endif
    return VXT__HALF_SOFT;
}
#endif /* __GNUC__ */

vxt_result vxt__pairs_hold_half(vxt_texture *t, vxt_diag *diag) {
    VXT__FAIL_IF(vxt__lazy_of(t) || vxt__incomplete(t), diag, VXT_ERR_UNSUPPORTED,
                 "binary16 tables: the texture must be resident and complete (this one is %s)",
                 vxt__lazy_of(t) ? "lazy" : "a stream still arriving");
#if defined(__GNUC__)
    uint16_t *h[VXT__MAX_LEVELS][VXT_FACES] = {{NULL}};
    double dtau = 0, dt = 0;
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            uint64_t n = vxt__level_face_values(&t->lv[l], f);
            if (n == 0) continue;
            h[l][f] = vxt__malloc(t->ap, (size_t)n * sizeof(uint16_t));
            if (!h[l][f]) { /* the texture stays as it was */
                for (int m = 0; m <= l; m++)
                    for (int g = 0; g < VXT_FACES; g++)
                        vxt__free(t->ap, h[m][g]);
                return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for level %d face %d's binary16 table",
                                 l, f);
            }
            hold_level(t->lv[l].tab[f], h[l][f], n, &dtau, &dt);
        }
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            vxt__free(t->ap, t->lv[l].tab[f]);
            t->lv[l].tab[f] = NULL;
            t->lv[l].half[f] = h[l][f];
        }
    t->half = cpu_half_path();
    t->held_max_dtau = dtau;
    t->held_max_dt = dt;
    return VXT_OK;
#else
    return vxt__fail(diag, VXT_ERR_UNSUPPORTED, "binary16 tables: this build has no vector extensions");
#endif
}

vxt_result vxt__need_float_tables(const vxt_texture *t, const char *what, vxt_diag *diag) {
    VXT__FAIL_IF(t && (t->half || t->q8), diag, VXT_ERR_UNSUPPORTED,
                 "%s: the tables are held as %s (vxt_texture_hold or the open option "
                 "resident); read the file again without it",
                 what, t->q8 ? "q8" : "binary16");
    return VXT_OK;
}
