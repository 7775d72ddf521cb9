/* The .vxt encoder: header, blocks, index, then the zlib chunks, front to
 * back (no seeking), so a reader can use the file as it arrives. */
#include "codec.h"
#include "kind.h"
#include "light.h"
#include "profile.h"
#include "quadtree.h"
#include "radiance.h"
#include "sketch.h"
#include "store.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

const uint8_t vxt__magic[VXT__MAGIC_LEN] = {0xAB, 'V', 'X', 'T', ' ', '1', 0xBB, '\r', '\n', 0x1A, '\n', 0};

static void put32(vxt__buf *b, uint32_t v) {
    uint8_t *p = vxt__buf_grow(b, 4);
    if (p) vxt__wr32(p, v);
}
static void putf64s(vxt__buf *b, const double *v, int n) {
    uint8_t *p = vxt__buf_grow(b, (size_t)n * 8);
    if (p)
        for (int i = 0; i < n; i++)
            vxt__wrf64(p + 8 * i, v[i]);
}
static void putbytes(vxt__buf *b, const void *d, size_t n) {
    vxt__buf_put(b, d, n);
}

/* Begin a block; returns the offset of its header for end_block(). */
static size_t begin_block(vxt__buf *b, uint32_t type) {
    size_t at = b->len;
    uint8_t *p = vxt__buf_grow(b, VXT__BLOCK_HEAD);
    if (p) vxt__wr32(p, type);
    return at;
}
static void end_block(vxt__buf *b, size_t at) {
    if (b->failed) return;
    vxt__wr64(b->p + at + 8, (uint64_t)(b->len - at - VXT__BLOCK_HEAD));
    uint32_t crc = (uint32_t)crc32(0L, b->p + at, (uInt)(b->len - at));
    put32(b, crc);
}

typedef struct chunk {
    uint32_t level, face, j0, k0, nj, nk, codec, filter;
    int prof; /* a depth-profile chunk (format-spec 13) */
    uint8_t *data;
    size_t size, raw_size;
    uint32_t crc;
} chunk;

/* The codec of t's table chunks: its kind's budget codec with an error
 * budget, else zlib. */
static const vxt__codec *codec_for(const vxt_texture *t) {
    return vxt__codec_find(t->max_error > 0 ? vxt__kind_of(t)->budget_codec : VXT__CODEC_ZLIB);
}

/* Chunk c through codec C (codec.h), into c whatever the outcome (the owner
 * frees c->data). */
static vxt_result encode_one(const vxt__codec *C, const vxt__codec_encode *job, chunk *c, vxt_diag *diag) {
    vxt__coded out = {NULL, 0, 0, 0, C->id, VXT__FILTER_NONE};
    vxt_result r = C->encode(job, &out, diag);
    c->data = out.data;
    c->size = out.size;
    c->raw_size = out.raw_size;
    c->crc = out.crc;
    c->codec = out.codec;
    c->filter = out.filter;
    return r;
}

/* The encode job of chunk c, with the writer's scratch (none for a parallel codec). */
static vxt__codec_encode job_of(const vxt_texture *t, const chunk *c, uint8_t *raw, uint8_t *filt,
                                vxt__qt_scratch *qt, uint32_t *qt_n) {
    vxt__codec_encode e = {t, c->level, c->face, c->j0, c->k0, c->nj, c->nk, raw, filt, qt, qt_n};
    return e;
}

/* Level 0's depth profiles, one chunk per tile after every table chunk,
 * range-coded (codec 5, filter 3: stored as coded, format-spec 13.2). */
static vxt_result encode_profile_chunk(const vxt_texture *t, chunk *c, vxt_diag *diag) {
    const vxt__level *L = &t->lv[0];
    uint32_t J = L->grid[c->face][0];
    size_t per = L->per_cell[c->face], ncells = (size_t)c->nj * c->nk;
    const vxt__profile **cells = vxt__malloc(t->ap, ncells * sizeof *cells);
    VXT__FAIL_IF(!cells, diag, VXT_ERR_NOMEM, "out of memory writing depth profiles");
    for (uint32_t k = 0; k < c->nk; k++)
        for (uint32_t j = 0; j < c->nj; j++)
            cells[(size_t)k * c->nj + j] = t->prof[c->face] + ((size_t)(c->k0 + k) * J + c->j0 + j) * per;
    vxt__buf out = {NULL, 0, 0, t->ap, 0};
    vxt_result r = vxt__profile_encode(cells, ncells, c->nj, per, &out, t->ap);
    vxt__free(t->ap, cells);
    if (r != VXT_OK) {
        vxt__free(t->ap, out.p);
        return vxt__fail(diag, r, "out of memory writing depth profiles");
    }
    c->data = out.p;
    c->raw_size = c->size = out.len;
    c->crc = (uint32_t)crc32(0L, c->data, (uInt)c->size);
    return VXT_OK;
}

static vxt_result encode_profiles(const vxt_texture *t, chunk *ch, vxt_diag *diag) {
    const vxt__level *L = &t->lv[0];
    uint32_t tc = t->tile_cells;
    size_t ci = 0;
    vxt_result r = VXT_OK;
    for (int f = 0; f < VXT_FACES && r == VXT_OK; f++) {
        uint32_t J = L->grid[f][0], K = L->grid[f][1];
        for (uint32_t k0 = 0; k0 < K && r == VXT_OK; k0 += tc)
            for (uint32_t j0 = 0; j0 < J && r == VXT_OK; j0 += tc) {
                chunk *c = &ch[ci++];
                *c = (chunk){0,
                             (uint32_t)f,
                             j0,
                             k0,
                             J - j0 < tc ? J - j0 : tc,
                             K - k0 < tc ? K - k0 : tc,
                             VXT__CODEC_QUANT_RC,
                             VXT__FILTER_PROFILE,
                             1,
                             NULL,
                             0,
                             0,
                             0};
                r = encode_profile_chunk(t, c, diag);
            }
    }
    return r;
}

/* A parallel codec's chunks on every online core (codec 5: each tries up to
 * ten predictors, so coding costs about what baking does).  Chunks code independently, so the
 * bytes do not depend on the threads; a failure reports the first failing
 * chunk's diagnostic. */
typedef struct code_pool {
    const vxt_texture *t;
    const vxt__codec *C;
    chunk *ch;
    size_t n;
    atomic_size_t next;
    atomic_int failed;
} code_pool;

typedef struct code_worker {
    code_pool *pool;
    size_t failed_at; /* SIZE_MAX: none */
    vxt_result r;
    vxt_diag diag;
    pthread_t tid;
} code_worker;

static void *code_work(void *arg) {
    code_worker *w = arg;
    code_pool *p = w->pool;
    while (!atomic_load(&p->failed)) {
        size_t i = atomic_fetch_add(&p->next, 1);
        if (i >= p->n) break;
        vxt__codec_encode job = job_of(p->t, &p->ch[i], NULL, NULL, NULL, NULL);
        vxt_result r = encode_one(p->C, &job, &p->ch[i], &w->diag);
        if (r != VXT_OK) {
            w->r = r;
            w->failed_at = i;
            atomic_store(&p->failed, 1);
        }
    }
    return NULL;
}

static vxt_result encode_parallel(const vxt_texture *t, const vxt__codec *C, chunk *ch, size_t n,
                                  vxt_diag *diag) {
    enum { MOST = 16 };
    code_pool pool = {t, C, ch, n, 0, 0};
    code_worker w[MOST];
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    int threads = cores < 1 ? 1 : cores > MOST ? MOST : (int)cores, started = 1;
    if ((size_t)threads > n) threads = n ? (int)n : 1;
    for (int i = 0; i < threads; i++)
        w[i] = (code_worker){&pool, SIZE_MAX, VXT_OK, {VXT_OK, ""}, 0};
    for (; started < threads; started++) /* if none starts, this thread codes them all */
        if (pthread_create(&w[started].tid, NULL, code_work, &w[started]) != 0) break;
    code_work(&w[0]);
    for (int i = 1; i < started; i++)
        pthread_join(w[i].tid, NULL);
    int first = -1;
    for (int i = 0; i < started; i++)
        if (w[i].failed_at != SIZE_MAX && (first < 0 || w[i].failed_at < w[first].failed_at)) first = i;
    if (first < 0) return VXT_OK;
    if (diag) *diag = w[first].diag;
    return w[first].r;
}

/* Every chunk of every level in the progressive order (coarsest level first,
 * so any prefix holds whole levels), encoded through the texture's codec: in
 * order here, or on all cores after the loop for a parallel codec. */
static vxt_result encode_all(const vxt_texture *t, chunk *ch, vxt_diag *diag) {
    const vxt__codec *C = codec_for(t);
    uint32_t tc = t->tile_cells;
    size_t most = 0; /* values per spatial sample, the largest face (level 0 holds the most) */
    for (int f = 0; f < VXT_FACES; f++)
        if (t->lv[0].per_cell[f] > most) most = t->lv[0].per_cell[f];
    size_t tile_bytes = (size_t)tc * tc * most * vxt__sample_size(t->type);
    uint8_t *raw = C->parallel ? NULL : vxt__malloc(t->ap, tile_bytes);
    uint8_t *filt = C->parallel ? NULL : vxt__malloc(t->ap, tile_bytes);
    vxt__qt_scratch qt;
    uint32_t qt_n = 0;
    memset(&qt, 0, sizeof qt);
    vxt_result r = C->parallel || (raw && filt) ? VXT_OK : vxt__fail(diag, VXT_ERR_NOMEM, "out of memory");
    size_t ci = 0;
    for (int l = t->level_count - 1; l >= 0 && r == VXT_OK; l--) {
        const vxt__level *L = &t->lv[l];
        for (int f = 0; f < VXT_FACES && r == VXT_OK; f++) {
            uint32_t J = L->grid[f][0], K = L->grid[f][1];
            for (uint32_t k0 = 0; k0 < K && r == VXT_OK; k0 += tc)
                for (uint32_t j0 = 0; j0 < J && r == VXT_OK; j0 += tc) {
                    chunk *c = &ch[ci++];
                    c->level = (uint32_t)l;
                    c->face = (uint32_t)f;
                    c->j0 = j0;
                    c->k0 = k0;
                    c->nj = J - j0 < tc ? J - j0 : tc;
                    c->nk = K - k0 < tc ? K - k0 : tc;
                    if (!C->parallel) {
                        vxt__codec_encode job = job_of(t, c, raw, filt, &qt, &qt_n);
                        r = encode_one(C, &job, c, diag);
                    }
                }
        }
    }
    vxt__free(t->ap, raw);
    vxt__free(t->ap, filt);
    vxt__qt_scratch_free(&qt);
    if (r == VXT_OK && C->parallel) r = encode_parallel(t, C, ch, ci, diag);
    return r;
}

/* The blocks TEXR .. END after the magic and header; the index entries are
 * zeros at *index_entries until fill_index. */
static void put_blocks(const vxt_texture *t, vxt__buf *b, size_t nchunks, size_t *index_entries, size_t nprof,
                       size_t *prof_entries) {
    size_t at = begin_block(b, VXT__FOURCC('T', 'E', 'X', 'R'));
    put32(b, (uint32_t)t->param);
    put32(b, t->lv[0].na);
    put32(b, t->lv[0].nb);
    put32(b, VXT_FACES);
    put32(b, (uint32_t)t->level_count);
    put32(b, t->tile_cells);
    put32(b, (uint32_t)t->interp);
    put32(b, (uint32_t)t->layout);
    putf64s(b, t->lo, 3);
    putf64s(b, t->hi, 3);
    put32(b, (uint32_t)t->has_transform);
    put32(b, 0);
    putf64s(b, t->o2w, 12);
    putf64s(b, t->w2o, 12);
    end_block(b, at);

    at = begin_block(b, VXT__FOURCC('F', 'A', 'C', 'E'));
    for (int f = 0; f < VXT_FACES; f++) {
        const vxt_face_info *F = &t->faces[f];
        put32(b, (uint32_t)f);
        put32(b, F->grid[0]);
        put32(b, F->grid[1]);
        put32(b, 0);
        putf64s(b, F->S, 3);
        putf64s(b, F->Up, 3);
        putf64s(b, F->N, 3);
        putf64s(b, F->origin, 3);
        putf64s(b, F->extent, 2);
        putf64s(b, F->T, 12);
        putf64s(b, F->Tinv, 12);
    }
    end_block(b, at);

    at = begin_block(b, VXT__FOURCC('C', 'H', 'A', 'N'));
    put32(b, 1);
    char name[16] = "tau";
    putbytes(b, name, 16);
    put32(b, 1); /* semantic: optical depth */
    put32(b, (uint32_t)t->type);
    end_block(b, at);

    if (t->meta_count) {
        at = begin_block(b, VXT__FOURCC('m', 'e', 't', 'a'));
        put32(b, (uint32_t)t->meta_count);
        for (size_t i = 0; i < t->meta_count; i++) {
            size_t kl = strlen(t->meta_key[i]) + 1, vl = strlen(t->meta_val[i]) + 1;
            put32(b, (uint32_t)kl);
            putbytes(b, t->meta_key[i], kl);
            put32(b, (uint32_t)vl);
            putbytes(b, t->meta_val[i], vl);
        }
        end_block(b, at);
    }

    at = begin_block(b, VXT__FOURCC('I', 'N', 'D', 'X'));
    put32(b, (uint32_t)nchunks);
    put32(b, VXT__INDEX_ENTRY);
    *index_entries = b->len;
    vxt__buf_grow(b, nchunks * VXT__INDEX_ENTRY);
    end_block(b, at);
    if (nprof) {
        at = begin_block(b, VXT__FOURCC('p', 'r', 'o', 'f'));
        put32(b, (uint32_t)nprof);
        put32(b, VXT__INDEX_ENTRY);
        put32(b, VXT__PROFILE_KNOTS);
        put32(b, VXT__PROFILE_GRID);
        putf64s(b, &t->profile_error, 1);
        *prof_entries = b->len;
        vxt__buf_grow(b, nprof * VXT__INDEX_ENTRY);
        end_block(b, at);
    }
    if (t->sketch) {
        at = begin_block(b, VXT__FOURCC('d', 'e', 'n', 's'));
        vxt__sketch_put(t->sketch, b);
        end_block(b, at);
    }
    if (t->light) {
        at = begin_block(b, VXT__FOURCC('l', 'i', 't', 'e'));
        vxt__light_put(t->light, b);
        end_block(b, at);
    }
    if (t->rad) {
        at = begin_block(b, VXT__FOURCC('r', 'a', 'd', 'i'));
        vxt__radiance_put(t, b);
        end_block(b, at);
    }
    if (t->rad && t->rad->e[0][0]) {
        at = begin_block(b, VXT__FOURCC('e', 'm', 'i', 's'));
        vxt__emission_put(t, b);
        end_block(b, at);
    }
    at = begin_block(b, VXT__FOURCC('E', 'N', 'D', ' '));
    end_block(b, at);
}

/* count entries of ch at `entries` of a block of `head` bytes before them,
 * their offsets from *off on; then that block's CRC, computed over zeros, again. */
static void fill_entries(vxt__buf *b, const chunk *ch, size_t count, size_t entries, size_t head,
                         uint64_t *off) {
    for (size_t i = 0; i < count; i++) {
        uint8_t *e = b->p + entries + i * VXT__INDEX_ENTRY;
        const chunk *c = &ch[i];
        vxt__wr32(e + 0, c->level);
        vxt__wr32(e + 4, c->face);
        vxt__wr32(e + 8, c->j0);
        vxt__wr32(e + 12, c->k0);
        vxt__wr32(e + 16, c->nj);
        vxt__wr32(e + 20, c->nk);
        vxt__wr32(e + 24, c->codec);
        vxt__wr32(e + 28, c->filter);
        vxt__wr64(e + 32, *off);
        vxt__wr64(e + 40, c->size);
        vxt__wr64(e + 48, c->raw_size);
        vxt__wr32(e + 56, c->crc);
        *off += VXT__CHUNK_LEADER + c->size;
    }
    size_t at = entries - head - VXT__BLOCK_HEAD;
    size_t len = VXT__BLOCK_HEAD + head + count * VXT__INDEX_ENTRY;
    vxt__wr32(b->p + at + len, (uint32_t)crc32(0L, b->p + at, (uInt)len));
}

/* The index entries (table chunks, then profile chunks) and the header, now
 * the chunks' sizes are known. */
static void fill_index(const vxt_texture *t, vxt__buf *b, const chunk *ch, size_t nchunks, size_t nprof,
                       size_t blocks_at, size_t index_entries, size_t prof_entries) {
    uint64_t data_offset = b->len, off = data_offset;
    fill_entries(b, ch, nchunks, index_entries, 8, &off);
    if (nprof) fill_entries(b, ch + nchunks, nprof, prof_entries, 24, &off);
    uint8_t *h = b->p + VXT__MAGIC_LEN;
    vxt__wr16(h + 0, VXT_FORMAT_MAJOR);
    vxt__wr16(h + 2, (uint16_t)vxt__format_minor(t));
    vxt__wr32(h + 4, VXT__HEADER_SIZE);
    vxt__wr64(h + 8, t->lines_once ? VXT__FEATURE_LINES_ONCE : 0); /* required features */
    vxt__wr64(h + 16, (t->oblique_exits ? VXT__FEATURE_OBLIQUE_EXITS : 0) |
                          (nprof ? VXT__FEATURE_PROFILES : 0) | (t->sketch ? VXT__FEATURE_SKETCH : 0) |
                          (t->light ? VXT__FEATURE_LIGHT : 0) | (t->rad ? VXT__FEATURE_RADIANCE : 0) |
                          (t->rad && t->rad->e[0][0] ? VXT__FEATURE_EMISSION : 0)); /* optional features */
    vxt__wr64(h + 24, blocks_at);
    vxt__wr64(h + 32, data_offset - blocks_at);
    vxt__wr64(h + 40, data_offset);
    vxt__wr64(h + 48, off - data_offset);
    vxt__wr32(h + 60, (uint32_t)crc32(0L, b->p, VXT__MAGIC_LEN + 60));
}

/* The head, then each chunk behind its leader. */
static vxt_result emit(const vxt__buf *b, const chunk *ch, size_t nchunks, vxt_write_fn write, void *user,
                       vxt_diag *diag) {
    VXT__FAIL_IF(write(user, b->p, b->len) != 0, diag, VXT_ERR_IO, "write failed (header and index)");
    for (size_t i = 0; i < nchunks; i++) {
        uint8_t lead[VXT__CHUNK_LEADER] = {0};
        vxt__wr32(lead, ch[i].prof ? VXT__FOURCC('P', 'R', 'F', 'L') : VXT__FOURCC('C', 'H', 'N', 'K'));
        vxt__wr32(lead + 4, ch[i].level);
        vxt__wr32(lead + 8, ch[i].face);
        vxt__wr32(lead + 12, ch[i].j0);
        vxt__wr32(lead + 16, ch[i].k0);
        vxt__wr64(lead + 24, ch[i].size);
        VXT__FAIL_IF(write(user, lead, sizeof lead) != 0 || write(user, ch[i].data, ch[i].size) != 0, diag,
                     VXT_ERR_IO, "write failed (chunk %zu)", i);
    }
    return VXT_OK;
}

vxt_result vxt_write(const vxt_texture *t, vxt_write_fn write, void *user, vxt_diag *diag) {
    VXT__FAIL_IF(!t || !write, diag, VXT_ERR_INVALID_ARG, "texture or sink is NULL");
    VXT__FAIL_IF(vxt__incomplete(t), diag, VXT_ERR_INVALID_ARG,
                 "texture is read lazily or was streamed: open it whole to rewrite it");
    VXT__FORWARD(vxt__need_float_tables(t, "write", diag));
    VXT__FAIL_IF(t->profiles && (!t->prof_resident || !vxt__profiles_ready(t)), diag, VXT_ERR_INVALID_ARG,
                 "texture's depth profiles are not all in memory (skipped, or a stream that stopped "
                 "short): open the whole file to rewrite it");
    size_t nchunks = 0, nprof = 0;
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++)
            nchunks += (size_t)t->lv[l].tiles[f][0] * t->lv[l].tiles[f][1];
    if (t->profiles)
        for (int f = 0; f < VXT_FACES; f++)
            nprof += (size_t)t->lv[0].tiles[f][0] * t->lv[0].tiles[f][1];
    chunk *ch = vxt__calloc(t->ap, nchunks + nprof, sizeof *ch);
    vxt__buf b = {NULL, 0, 0, t->ap, 0};
    vxt_result r = ch ? encode_all(t, ch, diag) : vxt__fail(diag, VXT_ERR_NOMEM, "out of memory");
    if (r == VXT_OK && nprof) r = encode_profiles(t, ch + nchunks, diag);
    if (r == VXT_OK) {
        /* magic + fixed header; offsets are filled once the blocks are laid out */
        putbytes(&b, vxt__magic, VXT__MAGIC_LEN);
        vxt__buf_grow(&b, VXT__HEADER_SIZE);
        size_t blocks_at = b.len, index_entries = 0, prof_entries = 0;
        put_blocks(t, &b, nchunks, &index_entries, nprof, &prof_entries);
        if (!b.failed) fill_index(t, &b, ch, nchunks, nprof, blocks_at, index_entries, prof_entries);
        if (b.failed) r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory building the header");
    }
    if (r == VXT_OK) r = emit(&b, ch, nchunks + nprof, write, user, diag);
    if (ch)
        for (size_t i = 0; i < nchunks + nprof; i++)
            vxt__free(t->ap, ch[i].data);
    vxt__free(t->ap, ch);
    vxt__free(t->ap, b.p);
    return r;
}

static int mem_write(void *user, const void *data, size_t size) {
    vxt__buf *b = user;
    putbytes(b, data, size);
    return b->failed ? -1 : 0;
}

vxt_result vxt_write_memory(const vxt_texture *t, void **data, size_t *size, vxt_diag *diag) {
    VXT__FAIL_IF(!t || !data || !size, diag, VXT_ERR_INVALID_ARG, "NULL argument");
    *data = NULL;
    *size = 0;
    vxt__buf b = {NULL, 0, 0, t->ap, 0};
    vxt_result r = vxt_write(t, mem_write, &b, diag);
    if (r != VXT_OK) {
        vxt__free(t->ap, b.p);
        return r;
    }
    *data = b.p;
    *size = b.len;
    return VXT_OK;
}

static vxt_result write_texture(void *user, vxt_write_fn write, void *sink, vxt_diag *diag) {
    return vxt_write((const vxt_texture *)user, write, sink, diag);
}

vxt_result vxt_write_file(const vxt_texture *t, const char *path, vxt_diag *diag) {
    VXT__FAIL_IF(!t || !path, diag, VXT_ERR_INVALID_ARG, "NULL argument");
    return vxt__write_atomic(path, t->ap, write_texture, (void *)t, diag);
}
