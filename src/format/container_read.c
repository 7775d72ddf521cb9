/* The .vxt decoder's inputs and entry points: open options, the sources a
 * reader reads from (memory, callbacks, FILE, a mapped file), and the
 * whole-file open.  Every size, offset, checksum, enum and float is checked
 * before it is used (container_blocks.c, chunk_decode.c), and every limit
 * before anything is allocated. */
#include "codec.h"
#include "kind.h"
#include "reader.h"
#include "store.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <zlib.h>

static vxt_result open_reader(reader *R, vxt_texture **out) {
    vxt__head hd;
    vxt_result r = vxt__read_head(R, &hd);
    if (r != VXT_OK) return r;
    FAIL_IF(hd.file_end > R->size, VXT_ERR_TRUNCATED, "header: file should have %llu bytes, input has %llu",
            (unsigned long long)hd.file_end, (unsigned long long)R->size);
    FAIL_IF(hd.file_end < R->size, VXT_ERR_CORRUPT, "header: %llu bytes after the end of the data region",
            (unsigned long long)(R->size - hd.file_end));
    int lazy = R->opt.lazy != 0;
    vxt_texture *t;
    VXT__FORWARD(vxt__read_blocks(R, &hd, lazy, &t));
    if (lazy) {
        *out = t;
        return VXT_OK;
    }
    vxt__chunk_scratch cs;
    memset(&cs, 0, sizeof cs);
    uint8_t *buf = NULL;
    size_t cap = 0;
    size_t ntab = vxt__chunk_count(t), nprof = t->prof_resident ? t->store->prof_count : 0;
    for (size_t ci = 0; ci < ntab + nprof && r == VXT_OK; ci++) {
        const vxt_chunk_info *c = ci < ntab ? vxt__chunk(t, ci) : &t->store->prof_chunks[ci - ntab];
        size_t n = VXT__CHUNK_LEADER + (size_t)c->stored_size;
        if (n > cap) {
            uint8_t *nb = vxt__realloc(R->a, buf, n);
            if (!nb) {
                r = FAIL(VXT_ERR_NOMEM, "out of memory for chunk %zu", ci);
                break;
            }
            buf = nb;
            cap = n;
        }
        if ((r = vxt__reader_read(R, c->offset, buf, n, "chunk")) != VXT_OK) break;
        if (ci >= ntab) {
            r = vxt__decode_profile_chunk(R, t, ci - ntab, buf, NULL);
            continue;
        }
        size_t row;
        float *dst = vxt__chunk_dst(t, ci, &row);
        r = vxt__decode_chunk(R, t, ci, buf, dst, row, &cs);
    }
    vxt__free(R->a, buf);
    vxt__chunk_scratch_free(R->a, &cs);
    if (r != VXT_OK) {
        vxt_texture_free(t);
        return r;
    }
    *out = t;
    return VXT_OK;
}

static vxt_result open_common(vxt_read_fn read, void *user, uint64_t size, const vxt_open_options *opt,
                              vxt_texture **out, vxt_diag *diag) {
    VXT__FAIL_IF(!out, diag, VXT_ERR_INVALID_ARG, "out is NULL");
    *out = NULL;
    reader R;
    vxt_result r = vxt__reader_init(&R, opt, diag);
    if (r != VXT_OK) return r;
    R.read = read;
    R.user = user;
    R.size = size;
    r = open_reader(&R, out);
    if (r == VXT_OK && R.opt.lazy) {
        r = vxt__lazy_attach(*out, &R, diag);
        if (r != VXT_OK) {
            vxt_texture_free(*out);
            *out = NULL;
        }
    } else if (r == VXT_OK) {
        (*out)->store->bytes_read = R.bytes_read;
        vxt_resident form = R.opt.half_tables ? VXT_RESIDENT_F16 : (vxt_resident)R.opt.resident;
        if (form && vxt__kind_of(*out)->rules->hold_q8) r = vxt_texture_hold(*out, form, diag);
        if (r != VXT_OK) {
            vxt_texture_free(*out);
            *out = NULL;
        }
    }
    return r;
}

static void release_mem(void *p, const vxt_allocator *a) {
    vxt__free(a, p);
}

/* A mapping that outlives the call: the source of a lazy texture. */
typedef struct map_src {
    vxt__mem_src m;
    void *base;
    size_t len;
} map_src;

static void release_map(void *p, const vxt_allocator *a) {
    map_src *ms = p;
    if (ms->base) munmap(ms->base, ms->len);
    vxt__free(a, ms);
}

vxt_result vxt_open_memory(const void *data, size_t size, const vxt_open_options *opt, vxt_texture **out,
                           vxt_diag *diag) {
    VXT__FAIL_IF(!data && size, diag, VXT_ERR_INVALID_ARG, "data is NULL");
    vxt__mem_src m = {data, size};
    if (!opt || opt->struct_size <= offsetof(vxt_open_options, lazy) || !opt->lazy)
        return open_common(vxt__mem_read, &m, size, opt, out, diag);
    /* lazy: the caller's buffer stays; our view of it must too */
    vxt__mem_src *held = vxt__malloc(opt->alloc, sizeof *held);
    VXT__FAIL_IF(!held, diag, VXT_ERR_NOMEM, "out of memory");
    *held = m;
    vxt_result r = open_common(vxt__mem_read, held, size, opt, out, diag);
    if (r != VXT_OK)
        vxt__free(opt->alloc, held);
    else
        vxt__lazy_own(*out, held, release_mem);
    return r;
}

vxt_result vxt_open_callbacks(vxt_read_fn read, void *user, uint64_t size, const vxt_open_options *opt,
                              vxt_texture **out, vxt_diag *diag) {
    VXT__FAIL_IF(!read, diag, VXT_ERR_INVALID_ARG, "read callback is NULL");
    return open_common(read, user, size, opt, out, diag);
}

static size_t file_read(void *user, uint64_t off, void *dst, size_t size) {
    FILE *f = user;
    if (off > (uint64_t)INT64_MAX || fseeko(f, (off_t)off, SEEK_SET) != 0) return 0;
    return fread(dst, 1, size, f);
}

static void prefix_path(vxt_diag *diag, const char *path, const vxt_diag *local, vxt_result r) {
    if (!diag) return;
    diag->code = r;
    int n = snprintf(diag->message, sizeof diag->message, "%.120s: ", path);
    size_t used = n > 0 ? (size_t)n : 0, ml = strlen(local->message);
    if (ml > sizeof diag->message - 1 - used) ml = sizeof diag->message - 1 - used;
    memcpy(diag->message + used, local->message, ml);
    diag->message[used + ml] = 0;
}

/* Lazy open of a file: map it, so that a chunk costs no more than the pages it
 * spans, and the mapping lives as long as the texture. */
static vxt_result open_file_mapped(const char *path, int fd, uint64_t size, const vxt_open_options *opt,
                                   vxt_texture **out, vxt_diag *diag) {
    map_src *ms = vxt__calloc(opt->alloc, 1, sizeof *ms);
    VXT__FAIL_IF(!ms, diag, VXT_ERR_NOMEM, "out of memory");
    if (size > SIZE_MAX) {
        vxt__free(opt->alloc, ms);
        return vxt__fail(diag, VXT_ERR_LIMIT, "%s: too large to map on this machine", path);
    }
    if (size) {
        void *p = mmap(NULL, (size_t)size, PROT_READ, MAP_PRIVATE, fd, 0);
        if (p == MAP_FAILED) {
            vxt__free(opt->alloc, ms);
            return vxt__fail(diag, VXT_ERR_IO, "%s: cannot map: %s", path, strerror(errno));
        }
        ms->base = p;
        ms->len = (size_t)size;
    }
    ms->m.p = ms->base;
    ms->m.n = ms->len;
    vxt_result r = open_common(vxt__mem_read, &ms->m, size, opt, out, diag);
    if (r != VXT_OK)
        release_map(ms, opt->alloc);
    else
        vxt__lazy_own(*out, ms, release_map);
    return r;
}

vxt_result vxt_open_file(const char *path, const vxt_open_options *opt, vxt_texture **out, vxt_diag *diag) {
    VXT__FAIL_IF(!path, diag, VXT_ERR_INVALID_ARG, "path is NULL");
    if (out) *out = NULL;
    FILE *f;
    uint64_t fsize;
    VXT__FORWARD(vxt__open_regular(path, &f, &fsize, diag));
    vxt_diag local;
    vxt_result r;
    if (opt && opt->struct_size > offsetof(vxt_open_options, lazy) && opt->lazy)
        r = open_file_mapped(path, fileno(f), fsize, opt, out, &local);
    else
        r = open_common(file_read, f, fsize, opt, out, &local);
    fclose(f);
    if (r != VXT_OK) prefix_path(diag, path, &local, r);
    return r;
}
