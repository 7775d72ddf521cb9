/* The chunk codec seam (format-spec 5, 6), in the manner of OpenEXRCore: each
 * codec is one file (codec_flat.c, codec_quadtree.c, codec_quant.c) defining
 * a vxt__codec -- its index-entry rules, its decoder and its encoder -- and
 * one line in codec.c's registry.  The container's reader and writer reach a
 * codec only through here. */
#ifndef VXT_CODEC_H
#define VXT_CODEC_H

#include "internal.h"

struct vxt__reader;
struct vxt__chunk_scratch;
struct vxt__qt_scratch;

/* An index entry as the codec's rules see it (container_index.c). */
typedef struct vxt__codec_entry {
    struct vxt__reader *R; /* errors go to its diag */
    const vxt_texture *t;
    const vxt__level *L;
    uint32_t index, codec, filter;
    uint64_t raw_size, cells; /* spatial samples in the tile */
    size_t per_cell;
    uint64_t tile_raw_max; /* the largest flat tile the reader accepts */
    int direction_tables;  /* the kind stores per-face direction tables (quadtree codecs need them) */
} vxt__codec_entry;

/* A chunk to decode: its payload, once inflated if the codec says so, is the
 * raw_size bytes at cs->raw -- at cs->filt for an entry with filter 1 (the
 * flat codecs undo it into cs->raw); both hold raw_size bytes. */
typedef struct vxt__codec_decode {
    struct vxt__reader *R;
    vxt_texture *t; /* quantized codecs record the file's budget on it */
    const vxt_chunk_info *c;
    size_t index, raw_size, per_cell, row_cells;
    struct vxt__chunk_scratch *cs;
    float *dst; /* the tile's first spatial sample, rows of row_cells samples */
} vxt__codec_decode;

/* A tile to encode, and the writer's scratch for it (raw and filt hold a
 * flat tile; qt is grown by the quadtree codec to the level's direction count). */
typedef struct vxt__codec_encode {
    const vxt_texture *t;
    uint32_t level, face, j0, k0, nj, nk;
    uint8_t *raw, *filt;
    struct vxt__qt_scratch *qt;
    uint32_t *qt_n;
} vxt__codec_encode;

/* What an encoder hands back: the stored payload (the caller frees it), its
 * sizes, CRC-32, codec and filter. */
typedef struct vxt__coded {
    uint8_t *data;
    size_t size, raw_size;
    uint32_t crc, codec, filter;
} vxt__coded;

typedef struct vxt__codec {
    uint32_t id;
    const char *name; /* in messages: "zlib", "quadtree", ... */
    int inflate;      /* the stored payload is a zlib stream of raw_size bytes */
    int parallel;     /* the writer codes its chunks on all cores (they code independently)
                         and gives its encoder no scratch (raw, filt, qt NULL) */
    vxt_result (*check)(const vxt__codec_entry *e);
    vxt_result (*decode)(const vxt__codec_decode *d);
    /* NULL for a codec libvxt reads but no longer writes */
    vxt_result (*encode)(const vxt__codec_encode *e, vxt__coded *out, vxt_diag *diag);
} vxt__codec;

/* The codec with this id, NULL if none. */
const vxt__codec *vxt__codec_find(uint32_t id);
/* "0 (none), 1 (zlib), ... or 5 (...)": the codecs a reader knows, for messages. */
void vxt__codec_list(char *buf, size_t n);
/* codec_common.c.  Rules every codec shares: filter 1 only where allowed, binary32 samples
 * where needed. */
vxt_result vxt__codec_check_common(const vxt__codec_entry *e, int filter_ok, int needs_f32);
/* The CRC-32 of out's payload, and out's stored size = raw_size (a codec that
 * stores its stream as coded). */
void vxt__coded_seal(vxt__coded *out);
/* zlib-compress src (out->raw_size bytes) into out at `level`. */
vxt_result vxt__coded_deflate(const vxt_texture *t, vxt__coded *out, const uint8_t *src, int level,
                              vxt_diag *diag);

extern const vxt__codec vxt__codec_none, vxt__codec_zlib, vxt__codec_quadtree, vxt__codec_qt_opacity,
    vxt__codec_quant, vxt__codec_quant_rc;

#endif
