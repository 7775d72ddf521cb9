/* The four kernel axes of a face-pair lookup (entry j, entry k, exit j, exit
 * k), shared by its lookups (kind_pairs.c) and its exact taps (pairs_bake.c),
 * which must weigh the same nodes alike. */
#ifndef VXT_PAIRS_AXES_H
#define VXT_PAIRS_AXES_H

#include "kind.h"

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
static void pairs_cubic_axes4(const vxt__level *L, const vxt__entry *e, vxt__axis ax[4]) {
    const int face[4] = {e->f, e->f, e->g, e->g};
    size_t i[4];
    uint32_t count[4];
    v4f x;
    for (int a = 0; a < 4; a++) {
        count[a] = L->grid[face[a]][a & 1];
        double top = (double)(count[a] - 1), f = e->x[a] * L->pos_scale[face[a]][a & 1];
        if (!(f > 0)) f = 0;
        if (f > top) f = top;
        i[a] = (size_t)f;
        if (i[a] > count[a] - 2) i[a] = count[a] - 2;
        x[a] = (float)(f - (double)i[a]);
    }
    v4f x2 = x * x, x3 = x2 * x;
    v4f wm = 0.5f * (-x3 + 2 * x2 - x), w0 = 0.5f * (3 * x3 - 5 * x2 + 2), w1 = 0.5f * (-3 * x3 + 4 * x2 + x),
        w2 = 0.5f * (x3 - x2);
    for (int a = 0; a < 4; a++) {
        vxt__axis *o = &ax[a];
        o->n = 4;
        if (i[a] == 0) {
            o->i0 = 0;
            o->w[0] = w0[a] + 3 * wm[a];
            o->w[1] = w1[a] - 3 * wm[a];
            o->w[2] = w2[a] + wm[a];
            o->w[3] = 0;
        } else if (i[a] == count[a] - 2) {
            o->i0 = count[a] - 4;
            o->w[0] = 0;
            o->w[1] = wm[a] + w2[a];
            o->w[2] = w0[a] - 3 * w2[a];
            o->w[3] = w1[a] + 3 * w2[a];
        } else {
            o->i0 = i[a] - 1;
            o->w[0] = wm[a];
            o->w[1] = w0[a];
            o->w[2] = w1[a];
            o->w[3] = w2[a];
        }
    }
}
#endif

/* The four axes of a lookup at e: entry j, entry k, exit j, exit k. */
static inline void vxt__pairs_axes(const vxt_texture *t, const vxt__level *L, const vxt__entry *e,
                                   vxt__axis ax[4]) {
    int cubic = t->interp == VXT_INTERP_CUBIC;
#if defined(__GNUC__)
    if (cubic && L->grid[e->f][0] >= 4 && L->grid[e->f][1] >= 4 && L->grid[e->g][0] >= 4 &&
        L->grid[e->g][1] >= 4) {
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
