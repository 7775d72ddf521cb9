/* The incremental decoder: bytes in, in pieces of any size; the texture
 * usable as soon as the header, blocks and index are in, and each chunk
 * usable as soon as it is.
 *
 * The stream never seeks: the container puts everything a reader needs before
 * the chunks, and the chunks in the order they are decoded.  It buffers at most
 * the header and blocks (bounded by the block limits) or one chunk (bounded by
 * max_chunk_bytes); a chunk that arrives whole in one piece is decoded in place. */
#include "reader.h"
#include "store.h"

#include <stdio.h>

typedef enum { S_HEAD, S_BLOCKS, S_CHUNKS, S_DONE, S_TAKEN } stage;

struct vxt_stream {
    vxt__reader R;
    vxt_diag err;
    vxt_result status;
    stage st;
    vxt__head head;
    vxt_texture *t;
    uint8_t *buf;
    size_t len, cap;
    uint64_t fed;
    size_t next; /* next chunk */
    vxt__chunk_scratch cs;
};

vxt_result vxt_stream_create(const vxt_open_options *opt, vxt_stream **out, vxt_diag *diag) {
    VXT__FAIL_IF(!out, diag, VXT_ERR_INVALID_ARG, "out is NULL");
    *out = NULL;
    vxt__reader R;
    VXT__FORWARD(vxt__reader_init(&R, opt, diag));
    VXT__FAIL_IF(R.opt.half_tables || R.opt.resident, diag, VXT_ERR_INVALID_ARG,
                 "open options: %s does not apply to a stream (its texture is read while it "
                 "arrives); call vxt_texture_hold on the texture vxt_stream_take returns",
                 R.opt.half_tables ? "half_tables" : "resident");
    vxt_stream *s = vxt__calloc(R.a, 1, sizeof *s);
    VXT__FAIL_IF(!s, diag, VXT_ERR_NOMEM, "out of memory");
    s->R = R;
    s->R.opt.lazy = 0;
    s->R.diag = &s->err;
    s->st = S_HEAD;
    *out = s;
    return VXT_OK;
}

static vxt_result fail(vxt_stream *s, vxt_result r) {
    s->status = r;
    return r;
}

/* Append to the buffer until it holds `want` bytes; returns what was taken.
 * The buffer grows with what arrives, not with what the header claims, so a
 * hostile size costs memory only as its bytes actually come in. */
static size_t take(vxt_stream *s, const uint8_t *p, size_t n, size_t want, vxt_result *r) {
    size_t need = want - s->len, k = n < need ? n : need;
    if (s->len + k > s->cap) {
        size_t cap = s->cap ? s->cap : 4096;
        while (cap < s->len + k)
            cap = cap > want / 2 ? want : cap * 2;
        uint8_t *nb = vxt__realloc(s->R.a, s->buf, cap);
        if (!nb) {
            *r = fail(s, vxt__fail(&s->err, VXT_ERR_NOMEM, "stream: out of memory for %zu bytes", cap));
            return 0;
        }
        s->buf = nb;
        s->cap = cap;
    }
    memcpy(s->buf + s->len, p, k);
    s->len += k;
    return k;
}

/* Chunks in file order: the tables', then the depth profiles' (format-spec 13). */
static size_t stream_chunks(const vxt_stream *s) {
    return vxt__chunk_count(s->t) + (s->t->profiles ? s->t->store->prof_count : 0);
}
static const vxt_chunk_info *stream_chunk(const vxt_stream *s, size_t i) {
    size_t ntab = vxt__chunk_count(s->t);
    return i < ntab ? vxt__chunk(s->t, i) : &s->t->store->prof_chunks[i - ntab];
}

/* Tables complete: lookups leave the checked path; everything in: done. */
static void finish_chunks(vxt_stream *s) {
    if (s->next >= vxt__chunk_count(s->t))
        atomic_store_explicit(&s->t->store->partial, 0, memory_order_release);
    if (s->next == stream_chunks(s)) {
        s->st = S_DONE;
        atomic_store_explicit(&s->t->store->prof_done, 1, memory_order_release);
        vxt__chunk_scratch_free(s->R.a, &s->cs);
        vxt__free(s->R.a, s->buf);
        s->buf = NULL;
        s->len = s->cap = 0;
    }
}

static vxt_result decode_next(vxt_stream *s, const uint8_t *bytes) {
    size_t row, ntab = vxt__chunk_count(s->t);
    if (s->next >= ntab) {
        vxt_result r = vxt__decode_profile_chunk(&s->R, s->t, s->next - ntab, bytes, NULL);
        if (r != VXT_OK) return fail(s, r);
        s->next++;
        s->R.bytes_read = s->fed;
        finish_chunks(s);
        return VXT_OK;
    }
    float *dst = vxt__chunk_dst(s->t, s->next, &row);
    vxt_result r = vxt__decode_chunk(&s->R, s->t, s->next, bytes, dst, row, &s->cs);
    if (r != VXT_OK) return fail(s, r);
    atomic_store_explicit(&s->t->store->ready[s->next], 1, memory_order_release);
    s->next++;
    s->R.bytes_read = s->fed;
    finish_chunks(s);
    return VXT_OK;
}

vxt_result vxt_stream_feed(vxt_stream *s, const void *data, size_t size, vxt_diag *diag) {
    VXT__FAIL_IF(!s || (!data && size), diag, VXT_ERR_INVALID_ARG, "stream or data is NULL");
    vxt_result r = s->status;
    const uint8_t *p = data;
    while (r == VXT_OK && size) {
        if (s->st == S_TAKEN) {
            r = vxt__fail(&s->err, VXT_ERR_INVALID_ARG, "stream: the texture was taken; no more input");
            break;
        }
        if (s->st == S_DONE) {
            r = fail(s, vxt__fail(&s->err, VXT_ERR_CORRUPT, "stream: bytes after the end of the file (%llu)",
                                  (unsigned long long)s->head.file_end));
            break;
        }
        if (s->st == S_HEAD || s->st == S_BLOCKS) {
            size_t want = s->st == S_HEAD ? VXT__MAGIC_LEN + VXT__HEADER_SIZE : (size_t)s->head.data_offset;
            size_t k = take(s, p, size, want, &r);
            p += k;
            size -= k;
            s->fed += k;
            if (r != VXT_OK || s->len < want) break;
            vxt__mem_src m = {s->buf, s->len};
            s->R.read = vxt__mem_read;
            s->R.user = &m;
            if (s->st == S_HEAD) {
                s->R.size = s->len;
                if ((r = vxt__read_head(&s->R, &s->head)) != VXT_OK) break;
                if (s->head.data_offset > SIZE_MAX) {
                    r = vxt__fail(&s->err, VXT_ERR_LIMIT, "stream: blocks too large for this machine");
                    break;
                }
                s->R.size = s->head.file_end;
                s->st = S_BLOCKS;
                continue;
            }
            vxt_texture *t;
            if ((r = vxt__read_blocks(&s->R, &s->head, 0, &t)) != VXT_OK) break;
            s->R.read = NULL;
            s->R.user = NULL;
            if ((r = vxt__store_stream(t, &s->err)) != VXT_OK) {
                vxt_texture_free(t);
                break;
            }
            s->t = t;
            s->len = 0;
            s->st = S_CHUNKS;
            s->R.bytes_read = s->fed;
            finish_chunks(s); /* a file with no chunks is complete now */
            continue;
        }
        /* S_CHUNKS */
        const vxt_chunk_info *c = stream_chunk(s, s->next);
        size_t want = VXT__CHUNK_LEADER + (size_t)c->stored_size;
        if (s->len == 0 && size >= want) { /* whole in this piece: no copy */
            s->fed += want;
            r = decode_next(s, p);
            p += want;
            size -= want;
            continue;
        }
        size_t k = take(s, p, size, want, &r);
        p += k;
        size -= k;
        s->fed += k;
        if (r != VXT_OK || s->len < want) break;
        s->len = 0;
        r = decode_next(s, s->buf);
    }
    if (r != VXT_OK) {
        s->status = r;
        if (diag) *diag = s->err;
    }
    return r;
}

vxt_result vxt_stream_finish(vxt_stream *s, vxt_diag *diag) {
    VXT__FAIL_IF(!s, diag, VXT_ERR_INVALID_ARG, "stream is NULL");
    if (s->status != VXT_OK) {
        if (diag) *diag = s->err;
        return s->status;
    }
    if (s->st == S_DONE || s->st == S_TAKEN) return VXT_OK;
    vxt_result r;
    if (s->st == S_CHUNKS)
        r = vxt__fail(
            &s->err, VXT_ERR_TRUNCATED, "input ended after %llu of %llu bytes: %zu of %zu chunks arrived",
            (unsigned long long)s->fed, (unsigned long long)s->head.file_end, s->next, stream_chunks(s));
    else
        r = vxt__fail(&s->err, VXT_ERR_TRUNCATED, "input ended after %llu bytes, in the %s",
                      (unsigned long long)s->fed, s->st == S_HEAD ? "header" : "blocks and index");
    s->status = r;
    if (diag) *diag = s->err;
    return r;
}

const vxt_texture *vxt_stream_texture(const vxt_stream *s) {
    return s && s->st != S_TAKEN ? s->t : NULL;
}

vxt_texture *vxt_stream_take(vxt_stream *s) {
    if (!s || s->st == S_TAKEN) return NULL;
    vxt_texture *t = s->t;
    s->t = NULL;
    s->st = S_TAKEN;
    return t;
}

static void fill_status(const vxt_stream *s, vxt_stream_status *st) {
    st->bytes_fed = s->fed;
    st->file_size = s->st == S_HEAD ? 0 : s->head.file_end;
    st->done = s->st == S_DONE;
    const vxt_texture *t = s->t;
    if (!t) return;
    st->have_texture = 1;
    st->chunk_count = stream_chunks(s); /* depth profiles' chunks included (after the tables') */
    st->chunks_done = s->next;
    /* levels arrive coarsest first, each one contiguous */
    for (int l = t->level_count - 1; l >= 0; l--) {
        const vxt__level *L = &t->lv[l];
        size_t end =
            L->chunk0[VXT_FACES - 1] + (size_t)L->tiles[VXT_FACES - 1][0] * L->tiles[VXT_FACES - 1][1];
        if (s->next < end) break;
        st->finest_complete = l;
    }
}

vxt_result vxt_stream_get_status(const vxt_stream *s, vxt_stream_status *out) {
    if (!out) return VXT_ERR_INVALID_ARG;
    vxt_stream_status st;
    memset(&st, 0, sizeof st);
    st.finest_complete = -1;
    if (s) fill_status(s, &st);
    if (!vxt__put_sized(out, &st, sizeof st, VXT__SIZE_1_0(vxt_stream_status, done)))
        return VXT_ERR_INVALID_ARG;
    return s ? VXT_OK : VXT_ERR_INVALID_ARG;
}

void vxt_stream_free(vxt_stream *s) {
    if (!s) return;
    const vxt_allocator *a = s->R.a;
    vxt_allocator copy;
    if (a) {
        copy = *a;
        a = &copy;
    }
    vxt_texture_free(s->t);
    vxt__free(a, s->buf);
    vxt__chunk_scratch_free(a, &s->cs);
    vxt__free(a, s);
}

void vxt_stream_destroy(vxt_stream *s) {
    vxt_stream_free(s);
}
