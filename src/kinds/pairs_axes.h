/* The four kernel axes of a face-pair lookup (entry j, entry k, exit j, exit
 * k), shared by its lookups (kind_pairs.c) and its exact taps (pairs_bake.c),
 * which must weigh the same nodes alike. */
#ifndef VXT_PAIRS_AXES_H
#define VXT_PAIRS_AXES_H

#include "kind.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

static inline void pairs_axis_of(const vxt__level *L, int face, int e, double x, int cubic, vxt__axis *a) {
    double f = x * L->pos_scale[face][e];
    if (cubic)
        vxt__axis_cubic_extrap(f, L->grid[face][e], a);
    else
        vxt__axis_linear(f, L->grid[face][e], a);
}

#if defined(__GNUC__)
typedef float v4f __attribute__((vector_size(16)));
/* vxt__axis_cubic_extrap on the four axes at once (grids of 4 nodes or more):
 * the weights' polynomials as one vector, the same operations in the same
 * order as the scalar kernel, so both give the same bits. */
typedef int32_t v4i __attribute__((vector_size(16)));
static inline v4f pairs_sel(v4i m, v4f a, v4f b) { /* a where m, else b */
    return (v4f)(((v4i)a & m) | ((v4i)b & ~m));
}
#if defined(__SSE2__)
/* Entry j, k on face f and exit j, k on face g, two axes a vector: each
 * face's two scales, grid counts and coordinates sit side by side. */
static inline void pairs_cubic_prep(const vxt__level *L, const vxt__entry *e, v4i *iv, v4i *last, v4f *x) {
    __m128i c_f = _mm_loadl_epi64((const __m128i *)L->grid[e->f]),
            c_g = _mm_loadl_epi64((const __m128i *)L->grid[e->g]);
    __m128i cnt = _mm_unpacklo_epi64(c_f, c_g), two = _mm_set1_epi32(2);
    __m128 xs[2];
    for (int h = 0; h < 2; h++) {
        const __m128i c = h ? c_g : c_f;
        __m128d top = _mm_cvtepi32_pd(_mm_sub_epi32(c, _mm_set1_epi32(1)));
        __m128d f = _mm_mul_pd(_mm_loadu_pd(e->x + 2 * h), _mm_loadu_pd(L->pos_scale[h ? e->g : e->f]));
        f = _mm_min_pd(_mm_max_pd(f, _mm_setzero_pd()), top); /* NaN: 0, as !(f > 0) */
        __m128i i = _mm_cvttpd_epi32(f), lim = _mm_sub_epi32(c, two);
        __m128i over = _mm_cmpgt_epi32(i, lim);
        i = _mm_or_si128(_mm_and_si128(over, lim), _mm_andnot_si128(over, i));
        xs[h] = _mm_cvtpd_ps(_mm_sub_pd(f, _mm_cvtepi32_pd(i)));
        if (h)
            *iv = (v4i)_mm_unpacklo_epi64((__m128i)*iv, i);
        else
            *iv = (v4i)i;
    }
    *x = (v4f)_mm_movelh_ps(xs[0], xs[1]);
    *last = (v4i)_mm_sub_epi32(cnt, two);
}
#else
static inline void pairs_cubic_prep(const vxt__level *L, const vxt__entry *e, v4i *iv, v4i *last, v4f *x) {
    for (int a = 0; a < 4; a++) {
        int face = a < 2 ? e->f : e->g;
        uint32_t count = L->grid[face][a & 1];
        double top = (double)(count - 1), f = e->x[a] * L->pos_scale[face][a & 1];
        if (!(f > 0)) f = 0;
        if (f > top) f = top;
        int64_t i = (int64_t)f;
        if (i > (int64_t)count - 2) i = (int64_t)count - 2;
        (*x)[a] = (float)(f - (double)i);
        (*iv)[a] = (int32_t)i;
        (*last)[a] = (int32_t)count - 2;
    }
}
#endif
static void pairs_cubic_axes4(const vxt__level *L, const vxt__entry *e, vxt__axis ax[4]) {
    v4i iv, last;
    v4f x;
    pairs_cubic_prep(L, e, &iv, &last, &x);
    v4f x2 = x * x, x3 = x2 * x;
    v4f wm = 0.5f * (-x3 + 2 * x2 - x), w0 = 0.5f * (3 * x3 - 5 * x2 + 2), w1 = 0.5f * (-3 * x3 + 4 * x2 + x),
        w2 = 0.5f * (x3 - x2), zero = {0, 0, 0, 0};
    /* the border kernels by lane, selected, not branched: the same sums as
     * vxt__axis_cubic_extrap's (count >= 4, so the two borders never meet) */
    v4i left = iv == 0, right = iv == last, one = {1, 1, 1, 1};
    v4f W0 = pairs_sel(left, w0 + 3 * wm, pairs_sel(right, zero, wm));
    v4f W1 = pairs_sel(left, w1 - 3 * wm, pairs_sel(right, wm + w2, w0));
    v4f W2 = pairs_sel(left, w2 + wm, pairs_sel(right, w0 - 3 * w2, w1));
    v4f W3 = pairs_sel(left, zero, pairs_sel(right, w1 + 3 * w2, w2));
    v4i i0 = (iv - one) & ~left; /* left: 0; right: count - 4 = last - 2 = i - 2 */
    i0 -= one & right;
#if defined(__SSE2__)
    /* lanes are axes: the transpose gives each axis its four weights */
    __m128 t0 = _mm_unpacklo_ps((__m128)W0, (__m128)W1), t1 = _mm_unpacklo_ps((__m128)W2, (__m128)W3);
    __m128 t2 = _mm_unpackhi_ps((__m128)W0, (__m128)W1), t3 = _mm_unpackhi_ps((__m128)W2, (__m128)W3);
    _mm_storeu_ps(ax[0].w, _mm_movelh_ps(t0, t1));
    _mm_storeu_ps(ax[1].w, _mm_movehl_ps(t1, t0));
    _mm_storeu_ps(ax[2].w, _mm_movelh_ps(t2, t3));
    _mm_storeu_ps(ax[3].w, _mm_movehl_ps(t3, t2));
    for (int a = 0; a < 4; a++) {
        ax[a].n = 4;
        ax[a].i0 = (size_t)i0[a];
    }
#else
    for (int a = 0; a < 4; a++) {
        ax[a].n = 4;
        ax[a].i0 = (size_t)i0[a];
        ax[a].w[0] = W0[a];
        ax[a].w[1] = W1[a];
        ax[a].w[2] = W2[a];
        ax[a].w[3] = W3[a];
    }
#endif
}
#endif

/* The four axes of a lookup at e: entry j, entry k, exit j, exit k. */
static inline void vxt__pairs_axes(const vxt_texture *t, const vxt__level *L, const vxt__entry *e,
                                   vxt__axis ax[4]) {
    int cubic = t->interp == VXT_INTERP_CUBIC;
#if defined(__GNUC__)
    const uint32_t *gf = L->grid[e->f], *gg = L->grid[e->g];
    /* 4 nodes or more on every axis, and counts the vector path's int32 lanes hold */
    if (cubic && gf[0] >= 4 && gf[1] >= 4 && gg[0] >= 4 && gg[1] >= 4 &&
        ((gf[0] | gf[1] | gg[0] | gg[1]) >> 31) == 0) {
        pairs_cubic_axes4(L, e, ax);
        return;
    }
#endif
    pairs_axis_of(L, e->f, 0, e->x[0], cubic, &ax[0]);
    pairs_axis_of(L, e->f, 1, e->x[1], cubic, &ax[1]);
    pairs_axis_of(L, e->g, 0, e->x[2], cubic, &ax[2]);
    pairs_axis_of(L, e->g, 1, e->x[3], cubic, &ax[3]);
}

#endif
