/* Separable tent prefilters for levels of detail (prefilter.c). */
#ifndef VXT_PREFILTER_H
#define VXT_PREFILTER_H

#include "internal.h"

typedef struct vxt__filter_tap {
    uint32_t first, count; /* into the weights of one output sample */
} vxt__filter_tap;

typedef struct vxt__axis_filter {
    vxt__filter_tap *taps; /* per output sample */
    uint32_t *index;       /* fine sample of each weight */
    double *w;             /* weights, summing to 1 per output sample */
    uint32_t n_in, n_out;
} vxt__axis_filter;

/* Tent weights from n_in fine to n_out coarse samples.  `centres`: samples at
 * (i + 1/2) / n, else at i / (n - 1) (nodes and direction samples). */
vxt_result vxt__axis_filter_make(const vxt_allocator *a, uint32_t n_in, uint32_t n_out, int centres,
                                 vxt__axis_filter *af);
/* Nodes on a grid's two ends take the fine end node alone (the footprint cut
 * to the box edge): face-pair tables, so that the tables sharing an edge's
 * lines filter them alike (format-spec 4.4). */
void vxt__axis_filter_keep_ends(vxt__axis_filter *af);
void vxt__axis_filter_free(const vxt_allocator *a, vxt__axis_filter *af);
/* One pass over [outer][n_in][inner] into [outer][n_out][inner]: the tent
 * mean of transmittance, as optical depth. */
void vxt__filter_pass(const float *in, float *out, size_t outer, size_t inner, const vxt__axis_filter *af);

#endif
