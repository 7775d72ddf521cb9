/* Node grids over the box (format-spec 14 and 15): the density sketch and the
 * light volume both hold one float a node, nodes spanning the box from corner
 * to corner, trilinear between them.  Their geometry, sampling and the zlib'd
 * payloads they are stored as (model/grid3.c); counts, node positions and the
 * threaded filling are the baker's (bake/grid3_fill.c). */
#ifndef VXT_GRID3_H
#define VXT_GRID3_H

#include "internal.h"

#define VXT__GRID_MIN_NODES 2
#define VXT__GRID_MAX_NODES 1024 /* per axis */

typedef struct vxt__grid3 {
    uint32_t n[3];      /* nodes along x, y, z (>= 2) */
    uint32_t stride[3]; /* x fastest */
    double lo[3];       /* the box's lower corner */
    double inv[3];      /* (n - 1) / box extent: object space to node units */
    double step;        /* the smallest node spacing */
    float *v;           /* one value a node */
} vxt__grid3;

/* Node counts for `cells` intervals along the box's longest edge, the other
 * edges in proportion (at least one interval); 0 if cells is out of range. */
int vxt__grid3_dims(const double lo[3], const double hi[3], int cells, uint32_t n[3]);
/* The grid's geometry for box [lo, hi] and its values (uninitialized). */
vxt_result vxt__grid3_init(vxt__grid3 *g, const uint32_t n[3], const double lo[3], const double hi[3],
                           const vxt_allocator *a);
void vxt__grid3_free(vxt__grid3 *g, const vxt_allocator *a);
static inline size_t vxt__grid3_count(const vxt__grid3 *g) {
    return (size_t)g->n[0] * g->n[1] * g->n[2];
}
/* Node (ix) in object space. */
void vxt__grid3_node(const vxt__grid3 *g, const double hi[3], const uint32_t ix[3], double p[3]);

/* The trilinear grid at node coordinates c, clamped to the grid (NaN to the
 * first node), in float (node units stay below 2^10). */
static inline float vxt__grid3_at(const vxt__grid3 *g, const float c[3]) {
    size_t off = 0;
    float f[3];
    for (int k = 0; k < 3; k++) {
        float top = (float)(g->n[k] - 1), x = c[k] > 0 ? c[k] : 0;
        x = x < top ? x : top;
        uint32_t i = (uint32_t)x;
        i = i < g->n[k] - 2 ? i : g->n[k] - 2;
        f[k] = x - (float)i;
        off += (size_t)i * g->stride[k];
    }
    const float *v = g->v + off;
    size_t sy = g->stride[1], sz = g->stride[2];
    float x00 = v[0] + (v[1] - v[0]) * f[0], x10 = v[sy] + (v[sy + 1] - v[sy]) * f[0];
    float x01 = v[sz] + (v[sz + 1] - v[sz]) * f[0], x11 = v[sz + sy] + (v[sz + sy + 1] - v[sz + sy]) * f[0];
    float y0 = x00 + (x10 - x00) * f[1], y1 = x01 + (x11 - x01) * f[1];
    return y0 + (y1 - y0) * f[2];
}
/* Object point p in node coordinates. */
static inline void vxt__grid3_coords(const vxt__grid3 *g, const double p[3], float c[3]) {
    for (int k = 0; k < 3; k++)
        c[k] = (float)((p[k] - g->lo[k]) * g->inv[k]);
}

/* Fill out[] (one double a node) with fn(ctx, node point, node index) in
 * slabs of z on up to `threads` threads (<= 0: the online cores); each node
 * is computed alone, so any thread count gives the same values. */
typedef double (*vxt__node_fn)(const void *ctx, const double p[3], const uint32_t ix[3]);
void vxt__grid3_fill(const vxt__grid3 *g, const double hi[3], vxt__node_fn fn, const void *ctx, double *out,
                     int threads);

/* Check a grid block's node counts (`what`: the block's name for messages)
 * and that its decoded size (bytes_per_node, plus the float a node) fits
 * max_bytes. */
vxt_result vxt__grid3_check_dims(const uint32_t n[3], size_t bytes_per_node, uint64_t max_bytes,
                                 const char *what, vxt_diag *diag);
/* Inflate exactly `want` bytes from a zlib stream that ends where its n bytes
 * do; the message names `what`. */
vxt_result vxt__grid3_inflate(const uint8_t *in, size_t n, uint8_t *out, size_t want, const char *what,
                              vxt_diag *diag);
/* Append `count` bytes zlib'd (level 9) to b (b->failed on error). */
void vxt__grid3_deflate(vxt__buf *b, const uint8_t *p, size_t count);

#endif
