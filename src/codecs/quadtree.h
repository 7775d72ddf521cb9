/* Internal: quadtree coding of one cell's direction table (quadtree.c). */
#ifndef VXT_QUADTREE_H
#define VXT_QUADTREE_H

#include "internal.h"

typedef struct vxt__qt_budget {
    vxt_error_metric metric;
    double tol;          /* the bound at every table sample */
    double quantum;      /* stored values are multiples of it */
    const uint8_t *care; /* n x n: 0 = a sample no lookup reads (lines stored once); NULL = all */
    /* codec 3: values are the metric's map of tau (valuemap.h: opacity or
     * scaled opacity), not tau: the budget is then nearly a plain bound on the
     * coded value and dense regions, where opacity is flat at 1, cost nothing */
    int mapped;
} vxt__qt_budget;

typedef struct vxt__qt_scratch {
    const vxt_allocator *a;
    uint8_t *split, *known;
    int64_t *k;
    float *r, *out;
    /* the previous cell of the chunk, quantized: neighbouring cells see nearly
     * the same lines, so its surpluses predict this cell's */
    int64_t *prevk;
    int have_prev;
    float *v; /* the table in the coded domain (codec 3: mapped) */
} vxt__qt_scratch;

typedef struct vxt__qt_stats {
    uint64_t nodes, values;
} vxt__qt_stats;

/* Levels L of a table with n = 2^L + 1 samples a side, or -1. */
int vxt__qt_levels(uint32_t n);
vxt_result vxt__qt_scratch_init(vxt__qt_scratch *sc, uint32_t n, const vxt_allocator *a);
void vxt__qt_scratch_free(vxt__qt_scratch *sc);
/* Start a chunk: its first cell has no previous cell to predict from. */
static inline void vxt__qt_chunk_begin(vxt__qt_scratch *sc) {
    sc->have_prev = 0;
}
/* Encode one cell's table; sc->out receives what a decoder reconstructs. */
vxt_result vxt__qt_encode_cell(const float *truth, uint32_t n, const vxt__qt_budget *bud, vxt__qt_scratch *sc,
                               vxt__buf *out, vxt__qt_stats *stats);
/* Decode one cell from [*p, end) into dst (n x n); advances *p.  map is the
 * metric whose value map codec 3 coded, VXT_ERROR_TAU for codec 2. */
vxt_result vxt__qt_decode_cell(const uint8_t **p, const uint8_t *end, uint32_t n, double quantum,
                               vxt_error_metric map, vxt__qt_scratch *sc, float *dst);
/* Optical depth of a reconstructed codec 3 value under metric m's map. */
float vxt__qt_tau_of_coded(float v, double quantum, vxt_error_metric m);
/* The integer prediction of a new vertex from its parent node (x0, y0, s). */
int64_t vxt__qt_predict(const int64_t *k, uint32_t n, uint32_t x, uint32_t y, uint32_t x0, uint32_t y0,
                        uint32_t s);

#endif
