/* Separable tent prefilters for levels of detail (format-spec 4.3).
 *
 * A coarse sample stands for the rays of its footprint, so it holds the
 * footprint's mean transmittance, stored as optical depth:
 *   tau_c = -log sum_i w_i exp(-tau_i),
 * with w the coarse sample's tent (hat) function over the fine samples along
 * each of the four axes.  The tent is separable and the mean is linear in
 * transmittance, so the 4D filter is four 1D passes; each pass works in log
 * space (offset by the smallest tau it sees) so that optically thick
 * footprints neither underflow nor lose precision. */
#include "prefilter.h"

#include <math.h>

void vxt__axis_filter_free(const vxt_allocator *a, vxt__axis_filter *af) {
    vxt__free(a, af->taps);
    vxt__free(a, af->index);
    vxt__free(a, af->w);
}

vxt_result vxt__axis_filter_make(const vxt_allocator *a, uint32_t n_in, uint32_t n_out, int centres,
                                 vxt__axis_filter *af) {
    memset(af, 0, sizeof *af);
    af->n_in = n_in;
    af->n_out = n_out;
    double r = centres ? (double)n_in / n_out : (n_out > 1 ? (double)(n_in - 1) / (n_out - 1) : n_in);
    if (r < 1) r = 1;
    uint32_t most = (uint32_t)(2 * r) + 3;
    af->taps = vxt__calloc(a, n_out, sizeof *af->taps);
    af->index = vxt__calloc(a, (size_t)n_out * most, sizeof *af->index);
    af->w = vxt__calloc(a, (size_t)n_out * most, sizeof *af->w);
    if (!af->taps || !af->index || !af->w) return VXT_ERR_NOMEM;
    uint32_t used = 0;
    for (uint32_t c = 0; c < n_out; c++) {
        double x;
        if (n_in == n_out)
            x = c;
        else if (centres)
            x = (c + 0.5) * r - 0.5;
        else
            x = n_out > 1 ? c * r : 0.5 * (n_in - 1);
        af->taps[c].first = used;
        double sum = 0;
        if (n_in == n_out) { /* unchanged axis: the sample itself */
            af->index[used] = c;
            af->w[used++] = 1;
            sum = 1;
        } else {
            long lo = (long)ceil(x - r), hi = (long)floor(x + r);
            for (long i = lo; i <= hi; i++) {
                double w = 1 - fabs((double)i - x) / r;
                if (i < 0 || i >= (long)n_in || w <= 0) continue; /* the footprint is cut by the border */
                af->index[used] = (uint32_t)i;
                af->w[used++] = w;
                sum += w;
            }
        }
        af->taps[c].count = used - af->taps[c].first;
        for (uint32_t i = af->taps[c].first; i < used; i++)
            af->w[i] /= sum;
    }
    return VXT_OK;
}

void vxt__axis_filter_keep_ends(vxt__axis_filter *af) {
    if (af->n_in == af->n_out || af->n_out < 2) return;
    uint32_t ends[2] = {0, af->n_out - 1}, src[2] = {0, af->n_in - 1};
    for (int e = 0; e < 2; e++) {
        vxt__filter_tap *tp = &af->taps[ends[e]];
        tp->count = 1;
        af->index[tp->first] = src[e];
        af->w[tp->first] = 1;
    }
}

void vxt__filter_pass(const float *in, float *out, size_t outer, size_t inner, const vxt__axis_filter *af) {
    for (size_t o = 0; o < outer; o++) {
        const float *src = in + o * af->n_in * inner;
        float *dst = out + o * af->n_out * inner;
        for (uint32_t c = 0; c < af->n_out; c++) {
            const vxt__filter_tap *tp = &af->taps[c];
            for (size_t x = 0; x < inner; x++) {
                double m = INFINITY;
                for (uint32_t i = 0; i < tp->count; i++) {
                    double v = src[(size_t)af->index[tp->first + i] * inner + x];
                    if (v < m) m = v;
                }
                double sum = 0;
                for (uint32_t i = 0; i < tp->count; i++) {
                    double v = src[(size_t)af->index[tp->first + i] * inner + x];
                    sum += af->w[tp->first + i] * exp(m - v);
                }
                double tau = m - log(sum);
                dst[(size_t)c * inner + x] = (float)(tau > 0 ? tau : 0);
            }
        }
    }
}
