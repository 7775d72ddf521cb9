/* The decoder's pieces shared by the whole-file reader (container_read.c), the
 * incremental one (stream.c) and the lazy chunk cache (cache.c). */
#ifndef VXT_READER_H
#define VXT_READER_H

#include "quadtree.h"

typedef struct vxt__reader vxt__reader;
typedef vxt__reader reader; /* the decoder's files call it R */

/* The error idiom (alloc.h) with the reader's diag. */
#define FAIL(code, ...)          vxt__fail(R->diag, code, __VA_ARGS__)
#define FAIL_IF(cond, code, ...) VXT__FAIL_IF(cond, R->diag, code, __VA_ARGS__)

#define CRC_BAD(got, want) VXT__CRC_BAD(got, want)

struct vxt__reader {
    vxt_read_fn read;
    void *user;
    uint64_t size; /* bytes the source holds (for a stream: what the header declares) */
    vxt_open_options opt;
    const vxt_allocator *a;
    vxt_diag *diag;
    uint64_t bytes_read;
};

/* The in-memory source: vxt_open_memory's buffer, a mapped file, the prefix
 * of a stream that has arrived. */
typedef struct vxt__mem_src {
    const uint8_t *p;
    size_t n;
} vxt__mem_src;
size_t vxt__mem_read(void *user, uint64_t off, void *dst, size_t size);

/* n bytes at off from the reader's source, bounds-checked against its size
 * and counted; `what` names them in the error. */
vxt_result vxt__reader_read(vxt__reader *R, uint64_t off, void *dst, size_t n, const char *what);

/* What the magic and header say. */
typedef struct vxt__head {
    uint16_t major, minor;
    uint64_t required, optional, data_offset, file_end;
} vxt__head;

/* Buffers reused from chunk to chunk. */
typedef struct vxt__chunk_scratch {
    uint8_t *raw, *filt;
    size_t cap;
    vxt__qt_scratch qt;
    uint32_t qt_n;
    uint32_t *quant; /* codec 4: the cells a tile's next cell is predicted from */
    size_t quant_cap;
} vxt__chunk_scratch;

/* Fill a reader's options from opt (NULL: defaults); VXT_ERR_INVALID_ARG if bad. */
vxt_result vxt__reader_init(vxt__reader *R, const vxt_open_options *opt, vxt_diag *diag);
/* Check the magic and the header (bytes 0 .. 76). */
vxt_result vxt__read_head(vxt__reader *R, vxt__head *h);
/* Read and check the blocks and the index (bytes 76 .. data_offset) into a new
 * texture, with its tables allocated unless `lazy`. */
vxt_result vxt__read_blocks(vxt__reader *R, const vxt__head *h, int lazy, vxt_texture **out);
/* container_index.c: check the count INDX entries at idx (chunks from
 * data_off; *chunks_end where the last ends) and the count prof entries at idx
 * (from off), filling the texture's chunk tables. */
vxt_result vxt__check_index(vxt__reader *R, vxt_texture *t, const uint8_t *idx, uint32_t count,
                            uint64_t data_off, uint64_t data_end, uint64_t *chunks_end);
vxt_result vxt__check_profiles(vxt__reader *R, vxt_texture *t, const uint8_t *idx, uint32_t count,
                               uint64_t off, uint64_t data_end);
/* Check and decode chunk ci (its leader and payload, `bytes` of
 * 32 + stored_size) into dst: the table of its first spatial sample, rows of
 * `row_cells` samples. */
vxt_result vxt__decode_chunk(vxt__reader *R, vxt_texture *t, size_t ci, const uint8_t *bytes, float *dst,
                             size_t row_cells, vxt__chunk_scratch *cs);
void vxt__chunk_scratch_free(const vxt_allocator *a, vxt__chunk_scratch *cs);
/* Check and decode profile chunk pi (format-spec 13) into the texture's
 * level-0 profile arrays, or into `tile` (its cells in tile order, each a run
 * of the face's lines: the lazy cache). */
struct vxt__profile;
vxt_result vxt__decode_profile_chunk(vxt__reader *R, vxt_texture *t, size_t pi, const uint8_t *bytes,
                                     struct vxt__profile *tile);
/* Where chunk ci of a texture with tables goes: (dst, row_cells). */
float *vxt__chunk_dst(const vxt_texture *t, size_t ci, size_t *row_cells);

#endif
