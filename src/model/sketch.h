/* The density sketch (format-spec 14): a coarse grid of the density over the
 * box, stored beside the tables so that a segment of a line -- a ray from
 * inside, a shadow ray, the part of a view ray in front of geometry -- reads
 * the chord's tau (the tables) times the share of it the sketch puts between
 * the segment's ends.  The share only needs the density's shape along the
 * line, which a coarse grid holds: on the demo cloud a 33^3 byte grid (18 KB)
 * answers segments better than the 3.8 MB of depth profiles of the same
 * 16-cell tables (docs/benchmarks.md). */
#ifndef VXT_SKETCH_H
#define VXT_SKETCH_H

#include "grid3.h"

#define VXT__SKETCH_HEAD      24 /* the dens payload before its zlib stream */
#define VXT__SKETCH_CODE_SQRT 1  /* encoding 1: density = scale * (code / 255)^2 */

typedef struct vxt__sketch {
    vxt__grid3 g;  /* the decoded density */
    double scale;  /* the density code 255 stands for */
    uint8_t *code; /* a byte a node, x fastest: what the file stores */
} vxt__sketch;

/* Sample src's density over t's box into a new sketch on t (each node the
 * mean of 4^3 points over the node's cell, clipped to the box), on up to
 * `threads` threads; replaces any sketch t had. */
/* A sketch of n nodes over [lo, hi], its values and codes unset. */
vxt__sketch *vxt__sketch_new(const uint32_t n[3], const double lo[3], const double hi[3],
                             const vxt_allocator *a);
/* Its values from its codes and scale. */
void vxt__sketch_decode(vxt__sketch *s);
vxt_result vxt__sketch_bake(const vxt_source *src, vxt_texture *t, int cells, int threads, vxt_diag *diag);
/* The bake's sketch (opt->sketch_cells, opt->threads) onto t (bake.c). */
vxt_result vxt__bake_sketch(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                            vxt_diag *diag);
/* The share of the chord from object point p along unit dn for len that lies
 * between fractions fa and fb (format-spec 14.3), in [0, 1]. */
double vxt__sketch_share(const vxt__sketch *s, const double p[3], const double dn[3], double len, double fa,
                         double fb);
/* The dens block's payload (format-spec 14.2) appended to b (b->failed on
 * no memory). */
void vxt__sketch_put(const vxt__sketch *s, vxt__buf *b);
/* A dens payload of len bytes checked and decoded into a sketch for the box
 * [lo, hi]; its decoded bytes must fit max_bytes.  Errors name the field. */
vxt_result vxt__sketch_parse(const uint8_t *p, uint64_t len, const double lo[3], const double hi[3],
                             uint64_t max_bytes, const vxt_allocator *a, vxt__sketch **out, vxt_diag *diag);
void vxt__sketch_free(vxt__sketch *s, const vxt_allocator *a);

#endif
