/* The per-face kind's sample weights, shared by its lookups (kind_face.c)
 * and its exact taps (face_bake.c), which must blend the same samples. */
#ifndef VXT_FACE_WEIGHTS_H
#define VXT_FACE_WEIGHTS_H

#include <stddef.h>
#include <stdint.h>

/* Split a fractional sample coordinate into a base index, a step to the next
 * sample (0 on a one-sample axis) and a weight, clamping to the table. */
static inline void axis_weights(double f, uint32_t n, size_t *i0, size_t *step, float *w) {
    if (n < 2 || !(f > 0)) { /* also NaN */
        *i0 = 0;
        *step = n < 2 ? 0 : 1;
        *w = 0;
        return;
    }
    double top = (double)(n - 1);
    if (f >= top) {
        *i0 = n - 2;
        *step = 1;
        *w = 1;
        return;
    }
    size_t i = (size_t)f;
    *i0 = i;
    *step = 1;
    *w = (float)(f - (double)i);
}

/* Catmull-Rom taps along one direction axis: four clamped indices and weights
 * (they sum to 1 and reproduce the samples at integer coordinates). */
static inline void cubic_weights(double f, uint32_t n, size_t idx[4], float w[4]) {
    double top = (double)(n - 1);
    if (!(f > 0)) f = 0; /* also NaN */
    if (f > top) f = top;
    size_t i = (size_t)f;
    if (i > n - 2) i = n - 2;
    float x = (float)(f - (double)i), x2 = x * x, x3 = x2 * x;
    w[0] = 0.5f * (-x3 + 2 * x2 - x);
    w[1] = 0.5f * (3 * x3 - 5 * x2 + 2);
    w[2] = 0.5f * (-3 * x3 + 4 * x2 + x);
    w[3] = 0.5f * (x3 - x2);
    idx[0] = i > 0 ? i - 1 : 0;
    idx[1] = i;
    idx[2] = i + 1;
    idx[3] = i + 2 < n ? i + 2 : n - 1;
}

#endif
