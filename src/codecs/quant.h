/* Codec 4 and 5's stream (format-spec 6.4, 6.5; quant.c): quantized,
 * predicted, range-coded values of a tile.  The chunk codec around it is
 * codec_quant.c. */
#ifndef VXT_QUANT_H
#define VXT_QUANT_H

#include "internal.h"

/* What an encoder codes: `cells` spatial samples of `per_cell` values each,
 * in tile order, handed out by `cell`. */
typedef struct vxt__codec_job {
    const vxt_allocator *a;
    size_t cells, per_cell, nj; /* nj: spatial samples per tile row */
    const float *(*cell)(void *user, size_t c);
    void *user;
    double max_error;
    vxt_error_metric metric;
    const vxt__run_layout *layout;
    int predictor; /* section 6.4: 0-7 bit 0 exit rows, bit 1 planar over entry nodes, bit 2 exit columns;
                      8-10 coarse to fine over the exit grid; 11-16 over the tile's four axes */
} vxt__codec_job;

/* Where a decoder puts a tile: rows of row_cells spatial samples of per_cell values. */
typedef struct vxt__tile_out {
    float *dst;
    size_t row_cells, per_cell;
    uint32_t nj, nk;
} vxt__tile_out;

/* The highest predictor a codec 4/5 header may name (format-spec 6.4, version 1.4). */
#define VXT__QUANT_PREDICTOR_MAX 16

/* Codec 4's stream header. */
typedef struct vxt__quant_head {
    double quantum, max_error;
    uint32_t metric;
    int word, predictor;
    int entropy; /* 0 byte planes (codec 4, zlib around them), 1 range-coded (codec 5) */
} vxt__quant_head;

/* Codec 5 (codec_quant.c): append the stream (header and range-coded
 * residuals) to out.  libvxt reads codec 4 and writes codec 5. */
vxt_result vxt__quant_encode(const vxt__codec_job *job, vxt__buf *out, vxt_diag *diag);
/* Check a raw codec 4 stream of n bytes holding `values` words: VXT_OK,
 * VXT_ERR_TRUNCATED or VXT_ERR_CORRUPT. */
vxt_result vxt__quant_header(const uint8_t *raw, size_t n, size_t values, vxt__quant_head *h);
/* The words of scratch vxt__quant_decode needs for a tile of nj x nk cells. */
size_t vxt__quant_scratch_words(const vxt__quant_head *h, size_t nj, size_t nk, size_t per);
/* Decode a checked stream of raw_n bytes; scratch holds
 * vxt__quant_scratch_words words.  VXT_ERR_NOMEM, or VXT_ERR_CORRUPT for a range-coded stream that is
 * damaged (runs out, runs on, or codes an impossible value). */
vxt_result vxt__quant_decode(const uint8_t *raw, size_t raw_n, const vxt__quant_head *h,
                             const vxt__tile_out *o, const vxt__run_layout *lay, uint32_t *scratch,
                             const vxt_allocator *a);
/* A stored step count as optical depth under the metric's value map (valuemap.h). */
float vxt__quant_tau(uint64_t k, double quantum, vxt_error_metric m);

#endif
