/* Container constants shared by the writer and the readers, and the cell-delta filter (filter.c). */
#ifndef VXT_CONTAINER_H
#define VXT_CONTAINER_H

#include <stddef.h>
#include <stdint.h>

/* ---- container constants (container_read.c / container_write.c) ---- */
#define VXT__MAGIC_LEN 12
extern const uint8_t vxt__magic[VXT__MAGIC_LEN];
#define VXT__HEADER_SIZE       64
#define VXT__BLOCK_HEAD        16
#define VXT__TEXR_SIZE         280
#define VXT__FACE_REC          320
#define VXT__CHAN_REC          24
#define VXT__INDEX_ENTRY       64
#define VXT__CHUNK_LEADER      32
#define VXT__CODEC_NONE        0
#define VXT__CODEC_ZLIB        1
#define VXT__CODEC_QUADTREE    2
#define VXT__CODEC_QT_OPACITY  3 /* codec 2 coding opacity 1 - exp(-tau) (section 6.3) */
#define VXT__CODEC_QUANT       4 /* uniform steps, predicted from the previous cell (section 6.4) */
#define VXT__CODEC_QUANT_RC    5 /* codec 4's residuals range-coded instead of zlib'd (section 6.5) */
#define VXT__FILTER_NONE       0
#define VXT__FILTER_CELL_DELTA 1
#define VXT__FILTER_PROFILE    3 /* depth-profile chunks only, range-coded (format-spec 13.2) */
#define VXT__FOURCC(a, b, c, d)                                                                              \
    ((uint32_t)(a) | ((uint32_t)(b) << 8) | ((uint32_t)(c) << 16) | ((uint32_t)(d) << 24))

/* Tile geometry: tiles of `tc` cells, k-major then j, per face. */
static inline uint32_t vxt__tiles_along(uint32_t cells, uint32_t tc) {
    return (cells + tc - 1) / tc;
}

/* The cell-delta filter on `count` words of `w` bytes arranged as `cells`
 * runs of `per_cell` words (filter.c). */
void vxt__filter_encode(const uint8_t *in, uint8_t *out, size_t cells, size_t per_cell, size_t w);
void vxt__filter_decode(const uint8_t *in, uint8_t *out, size_t cells, size_t per_cell, size_t w);

#endif
