/* Lazy textures: chunks fetched from the source on first use and kept in a
 * least-recently-used cache of bounded size.
 *
 * One mutex guards the cache.  A lookup takes it once, and reads each of its
 * four spatial samples' tables right after fetching them, so an eviction
 * (always under the lock) never pulls a table from under a reader, and a cache
 * smaller than four chunks is slow but still correct. */
#include "profile.h"
#include "reader.h"
#include "store.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>

#define NONE SIZE_MAX

/* Slots: the table chunks in file order, then the depth-profile chunks. */
typedef struct slot {
    void *data;        /* decoded tile (floats, or profiles), NULL if not resident */
    size_t prev, next; /* LRU list, most recent first */
    unsigned char bad; /* failed once: not retried */
} slot;

struct vxt__lazy {
    pthread_mutex_t mu;
    vxt__reader R;
    vxt_diag err;
    vxt_result status;
    vxt__chunk_scratch cs;
    uint8_t *buf;
    size_t cap;
    slot *slots;
    size_t head, tail;
    uint64_t cached, fetched, evictions;
    void *owned;
    void (*release)(void *p, const vxt_allocator *a);
};

static size_t slot_count(const vxt_texture *t) {
    return vxt__chunk_count(t) + (t->profiles ? t->store->prof_count : 0);
}

static const vxt_chunk_info *slot_chunk(const vxt_texture *t, size_t ci) {
    size_t ntab = vxt__chunk_count(t);
    return ci < ntab ? vxt__chunk(t, ci) : &t->store->prof_chunks[ci - ntab];
}

static size_t tile_bytes(const vxt_texture *t, size_t ci) {
    const vxt_chunk_info *c = slot_chunk(t, ci);
    const vxt__level *L = &t->lv[c->level];
    size_t one = ci < vxt__chunk_count(t) ? sizeof(float) : sizeof(vxt__profile);
    return (size_t)c->nj * c->nk * L->per_cell[c->face] * one;
}

vxt_result vxt__lazy_attach(vxt_texture *t, const vxt__reader *R, vxt_diag *diag) {
    struct vxt__lazy *z = vxt__calloc(t->ap, 1, sizeof *z);
    VXT__FAIL_IF(!z, diag, VXT_ERR_NOMEM, "out of memory for the chunk cache");
    z->slots = vxt__calloc(t->ap, slot_count(t) ? slot_count(t) : 1, sizeof *z->slots);
    if (!z->slots || pthread_mutex_init(&z->mu, NULL) != 0) {
        vxt__free(t->ap, z->slots);
        vxt__free(t->ap, z);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for the chunk cache");
    }
    for (size_t i = 0; i < slot_count(t); i++)
        z->slots[i].prev = z->slots[i].next = NONE;
    z->head = z->tail = NONE;
    z->R = *R;
    z->R.a = t->ap;
    z->R.diag = &z->err;
    z->status = VXT_OK;
    t->store->lazy = z;
    return VXT_OK;
}

void vxt__lazy_own(vxt_texture *t, void *p, void (*release)(void *p, const vxt_allocator *a)) {
    t->store->lazy->owned = p;
    t->store->lazy->release = release;
}

void vxt__lazy_free(vxt_texture *t) {
    struct vxt__lazy *z = vxt__lazy_of(t);
    if (!z) return;
    for (size_t i = 0; i < slot_count(t); i++)
        vxt__free(t->ap, z->slots[i].data);
    vxt__free(t->ap, z->slots);
    vxt__free(t->ap, z->buf);
    vxt__chunk_scratch_free(t->ap, &z->cs);
    if (z->release) z->release(z->owned, t->ap);
    pthread_mutex_destroy(&z->mu);
    vxt__free(t->ap, z);
    t->store->lazy = NULL;
}

void vxt__lazy_lock(const vxt_texture *t) {
    pthread_mutex_lock(&t->store->lazy->mu);
}

void vxt__lazy_unlock(const vxt_texture *t) {
    pthread_mutex_unlock(&t->store->lazy->mu);
}

static void unlink_slot(struct vxt__lazy *z, size_t i) {
    slot *s = &z->slots[i];
    if (s->prev != NONE)
        z->slots[s->prev].next = s->next;
    else
        z->head = s->next;
    if (s->next != NONE)
        z->slots[s->next].prev = s->prev;
    else
        z->tail = s->prev;
    s->prev = s->next = NONE;
}

static void push_front(struct vxt__lazy *z, size_t i) {
    slot *s = &z->slots[i];
    s->prev = NONE;
    s->next = z->head;
    if (z->head != NONE) z->slots[z->head].prev = i;
    z->head = i;
    if (z->tail == NONE) z->tail = i;
}

static void record(struct vxt__lazy *z, vxt_result r) {
    if (z->status == VXT_OK) z->status = r; /* the first error's message stays in z->err */
}

/* Read and decode chunk ci into data (tile_bytes of it); failures go to diag. */
static vxt_result decode_into(vxt_texture *t, struct vxt__lazy *z, size_t ci, void *data, vxt_diag *diag) {
    const vxt_chunk_info *c = slot_chunk(t, ci);
    size_t n = VXT__CHUNK_LEADER + (size_t)c->stored_size;
    if (n > z->cap) {
        uint8_t *nb = vxt__realloc(t->ap, z->buf, n);
        VXT__FAIL_IF(!nb, diag, VXT_ERR_NOMEM, "chunk %zu: out of memory", ci);
        z->buf = nb;
        z->cap = n;
    }
    VXT__FAIL_IF(z->R.read(z->R.user, c->offset, z->buf, n) != n, diag, VXT_ERR_IO,
                 "chunk %zu: read of %zu bytes at offset %llu failed", ci, n, (unsigned long long)c->offset);
    z->R.bytes_read += n;
    z->fetched++;
    z->R.diag = diag;
    size_t ntab = vxt__chunk_count(t);
    vxt_result r = ci < ntab ? vxt__decode_chunk(&z->R, t, ci, z->buf, data, c->nj, &z->cs)
                             : vxt__decode_profile_chunk(&z->R, t, ci - ntab, z->buf, data);
    z->R.diag = &z->err; /* never left pointing at a caller's diag */
    return r;
}

/* Fetch and decode chunk ci into the cache; 0 on failure (recorded: the first
 * error's message stays in z->err). */
static int fetch(vxt_texture *t, struct vxt__lazy *z, size_t ci) {
    size_t bytes = tile_bytes(t, ci);
    vxt_diag local;
    vxt_diag *diag = z->status == VXT_OK ? &z->err : &local;
    void *data = vxt__malloc(t->ap, bytes ? bytes : 1);
    vxt_result r = data ? decode_into(t, z, ci, data, diag)
                        : vxt__fail(diag, VXT_ERR_NOMEM, "chunk %zu: out of memory for %zu bytes", ci, bytes);
    if (r != VXT_OK) {
        vxt__free(t->ap, data);
        record(z, r);
        return 0;
    }
    /* make room, oldest first; the chunk being fetched is never the victim */
    while (z->tail != NONE && z->cached + bytes > z->R.opt.cache_bytes) {
        size_t v = z->tail;
        unlink_slot(z, v);
        vxt__free(t->ap, z->slots[v].data);
        z->slots[v].data = NULL;
        z->cached -= tile_bytes(t, v);
        z->evictions++;
    }
    z->slots[ci].data = data;
    z->cached += bytes;
    push_front(z, ci);
    return 1;
}

vxt_result vxt_texture_check_chunk(const vxt_texture *tc, size_t i, vxt_diag *diag) {
    VXT__FAIL_IF(!tc || i >= vxt__chunk_count(tc), diag, VXT_ERR_INVALID_ARG, "no chunk %zu", i);
    struct vxt__lazy *z = vxt__lazy_of(tc);
    if (!z) return VXT_OK;              /* opened whole: every chunk was checked then */
    vxt_texture *t = (vxt_texture *)tc; /* the cache is the mutable part of a const texture */
    pthread_mutex_lock(&z->mu);
    vxt_result r = VXT_OK;
    if (!z->slots[i].data) {
        size_t bytes = tile_bytes(t, i);
        void *data = vxt__malloc(t->ap, bytes ? bytes : 1);
        r = data ? decode_into(t, z, i, data, diag)
                 : vxt__fail(diag, VXT_ERR_NOMEM, "chunk %zu: out of memory for %zu bytes", i, bytes);
        vxt__free(t->ap, data);
    }
    pthread_mutex_unlock(&z->mu);
    return r;
}

/* Slot ci resident and most recent; NULL if it cannot be. */
static void *touch(vxt_texture *t, struct vxt__lazy *z, size_t ci) {
    slot *s = &z->slots[ci];
    if (!s->data) {
        if (s->bad) return NULL;
        if (!fetch(t, z, ci)) {
            s->bad = 1;
            return NULL;
        }
    } else if (z->head != ci) {
        unlink_slot(z, ci);
        push_front(z, ci);
    }
    return s->data;
}

const float *vxt__lazy_cell(const vxt_texture *tc, int l, int f, uint32_t j, uint32_t k) {
    vxt_texture *t = (vxt_texture *)tc; /* the cache is the mutable part of a const texture */
    size_t ci = vxt__chunk_of(t, l, f, j, k);
    const float *data = touch(t, t->store->lazy, ci);
    if (!data) return NULL;
    const vxt_chunk_info *c = vxt__chunk(t, ci);
    return data + ((size_t)(k - c->k0) * c->nj + (j - c->j0)) * t->lv[l].per_cell[f];
}

const struct vxt__profile *vxt__lazy_profiles(const vxt_texture *tc, int f, uint32_t j, uint32_t k) {
    vxt_texture *t = (vxt_texture *)tc;
    if (!t->profiles || t->store->prof_count == 0) return NULL;
    /* level 0's tiles, in the table chunks' order: the same tile index */
    size_t pi = vxt__chunk_of(t, 0, f, j, k) - t->lv[0].chunk0[0];
    const vxt__profile *data = touch(t, t->store->lazy, vxt__chunk_count(t) + pi);
    if (!data) return NULL;
    const vxt_chunk_info *c = &t->store->prof_chunks[pi];
    return data + ((size_t)(k - c->k0) * c->nj + (j - c->j0)) * t->lv[0].per_cell[f];
}

static void fill_io_stats(const vxt_texture *t, vxt_io_stats *out) {
    struct vxt__lazy *z = vxt__lazy_of(t);
    if (!z) {
        out->bytes_read = t->store ? t->store->bytes_read : 0;
        out->chunks_fetched = vxt__chunk_count(t);
        return;
    }
    pthread_mutex_lock(&z->mu);
    out->bytes_read = z->R.bytes_read;
    out->chunks_fetched = z->fetched;
    out->evictions = z->evictions;
    out->cached_bytes = z->cached;
    pthread_mutex_unlock(&z->mu);
}

vxt_result vxt_texture_io_stats(const vxt_texture *t, vxt_io_stats *out) {
    if (!out) return VXT_ERR_INVALID_ARG;
    vxt_io_stats st;
    memset(&st, 0, sizeof st);
    if (t) fill_io_stats(t, &st);
    if (!vxt__put_sized(out, &st, sizeof st, VXT__SIZE_1_0(vxt_io_stats, cached_bytes)))
        return VXT_ERR_INVALID_ARG;
    return t ? VXT_OK : VXT_ERR_INVALID_ARG;
}

vxt_result vxt_texture_status(const vxt_texture *t, vxt_diag *diag) {
    VXT__FAIL_IF(!t, diag, VXT_ERR_INVALID_ARG, "texture is NULL");
    struct vxt__lazy *z = vxt__lazy_of(t);
    if (!z) return VXT_OK;
    pthread_mutex_lock(&z->mu);
    vxt_result r = z->status;
    if (diag) *diag = z->err;
    pthread_mutex_unlock(&z->mu);
    return r;
}
