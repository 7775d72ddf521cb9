/* Reader state: what a texture read from a file carries beside its model — the
 * file's chunk index, a stream's readiness flags, a lazy texture's chunk cache
 * and what opening read.  The reader creates it (store.c); a baked texture has
 * none.  Lookups reach it only through vxt__cell (model.h). */
#ifndef VXT_STORE_H
#define VXT_STORE_H

#include "internal.h"

#include <stdatomic.h>

struct vxt__lazy; /* chunk cache of a lazily opened texture (cache.c) */

struct vxt__store {
    vxt_chunk_info *chunks; /* the index of the file the texture was read from */
    size_t chunk_count;
    /* While a stream is arriving: one flag per chunk (file order), set with
     * release order once its samples are in; `partial` drops to 0 when all are. */
    _Atomic(unsigned char) *ready;
    _Atomic(int) partial;
    _Atomic(int) prof_done; /* a stream's depth profiles are all in */
    /* the profile chunks (format-spec 13), after the table chunks in the file */
    vxt_chunk_info *prof_chunks;
    size_t prof_count;
    struct vxt__lazy *lazy;
    uint64_t bytes_read; /* what opening read (a lazy texture counts in its cache) */
};

/* Give t a store with a zeroed index of `count` chunks. */
vxt_result vxt__store_attach(vxt_texture *t, size_t count, vxt_diag *diag);
/* Readiness flags for a stream, all clear. */
vxt_result vxt__store_stream(vxt_texture *t, vxt_diag *diag);
/* Free t's store: the texture destructor, and the levels builder (the file's
 * index and flags no longer describe the tables it builds). */
void vxt__store_free(vxt_texture *t);

static inline size_t vxt__chunk_count(const vxt_texture *t) {
    return t->store ? t->store->chunk_count : 0;
}
static inline const vxt_chunk_info *vxt__chunk(const vxt_texture *t, size_t ci) {
    return &t->store->chunks[ci];
}
static inline struct vxt__lazy *vxt__lazy_of(const vxt_texture *t) {
    return t->store ? t->store->lazy : NULL;
}
/* The chunk (file order) holding spatial sample (j, k) of face f at level l. */
static inline size_t vxt__chunk_of(const vxt_texture *t, int l, int f, uint32_t j, uint32_t k) {
    const vxt__level *L = &t->lv[l];
    return L->chunk0[f] + (size_t)(k / t->tile_cells) * L->tiles[f][0] + j / t->tile_cells;
}

/* Depth profiles answer segment queries: baked, or read whole (a stream's
 * last chunk in). */
int vxt__profiles_ready(const vxt_texture *t);

/* Make t lazy: keep the reader's source for fetching chunks (cache.c). */
struct vxt__reader;
vxt_result vxt__lazy_attach(vxt_texture *t, const struct vxt__reader *R, vxt_diag *diag);
/* Hand the lazy cache something to release with the texture (a mapping). */
void vxt__lazy_own(vxt_texture *t, void *p, void (*release)(void *p, const vxt_allocator *a));
/* Free a lazy texture's cache (cache.c). */
void vxt__lazy_free(vxt_texture *t);
/* Samples of spatial sample (j, k), face f, level l of a lazy texture, fetching
 * its chunk on first use; call with the cache locked (cache.c). */
const float *vxt__lazy_cell(const vxt_texture *t, int l, int f, uint32_t j, uint32_t k);
/* The depth profiles of level-0 spatial sample (j, k) of face f of a lazy
 * texture, fetching their chunk on first use; with the cache locked. */
const struct vxt__profile *vxt__lazy_profiles(const vxt_texture *t, int f, uint32_t j, uint32_t k);
void vxt__lazy_lock(const vxt_texture *t);
void vxt__lazy_unlock(const vxt_texture *t);

#endif
