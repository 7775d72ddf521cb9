/* The .vxt decoder: every size, offset, checksum, enum and float is checked
 * before it is used, and every limit before anything is allocated. */
#include "quadtree.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <zlib.h>

void vxt_open_options_init(vxt_open_options *o) {
    memset(o, 0, sizeof *o);
    o->struct_size = sizeof *o;
    o->max_decoded_bytes = (uint64_t)4 << 30;
    o->max_chunk_bytes = (uint64_t)256 << 20;
    o->max_cells_per_axis = 65536;
    o->max_angles = 4096;
    o->max_chunks = 1u << 20;
    o->max_meta_bytes = (uint64_t)16 << 20;
}

typedef struct reader {
    vxt_read_fn read;
    void *user;
    uint64_t size;
    vxt_open_options opt;
    const vxt_allocator *a;
    vxt_diag *diag;
} reader;

#define FAIL(code, ...) vxt__fail(R->diag, code, __VA_ARGS__)

/* Fuzzing builds accept bad checksums (as libpng's do) so that mutations reach
 * the parsers behind them; every other check still runs. */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define CRC_BAD(got, want) ((void)(got), (void)(want), 0)
#else
#define CRC_BAD(got, want) ((got) != (want))
#endif

static vxt_result rd(reader *R, uint64_t off, void *dst, size_t n, const char *what) {
    if (off > R->size || n > R->size - off)
        return FAIL(VXT_ERR_TRUNCATED, "%s: needs %zu bytes at offset %llu, input has %llu", what, n,
                    (unsigned long long)off, (unsigned long long)R->size);
    if (n && R->read(R->user, off, dst, n) != n)
        return FAIL(VXT_ERR_IO, "%s: read of %zu bytes at offset %llu failed", what, n,
                    (unsigned long long)off);
    return VXT_OK;
}

static int finite_all(const double *v, int n) {
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static void rdf64s(const uint8_t *p, double *v, int n) {
    for (int i = 0; i < n; i++)
        v[i] = vxt__rdf64(p + 8 * i);
}

static int near(double a, double b, double scale) {
    return fabs(a - b) <= 1e-9 * scale;
}

static vxt_result parse_texr(reader *R, vxt_texture *t, const uint8_t *p, uint64_t len) {
    if (len < VXT__TEXR_SIZE)
        return FAIL(VXT_ERR_CORRUPT, "TEXR block: length %llu, expected at least %d", (unsigned long long)len,
                    VXT__TEXR_SIZE);
    uint32_t param = vxt__rd32(p), na = vxt__rd32(p + 4), nb = vxt__rd32(p + 8);
    uint32_t faces = vxt__rd32(p + 12), levels = vxt__rd32(p + 16), tc = vxt__rd32(p + 20);
    uint32_t interp = vxt__rd32(p + 24), layout = vxt__rd32(p + 28), hasx = vxt__rd32(p + 80);
    if (param > 1)
        return FAIL(VXT_ERR_UNSUPPORTED, "TEXR.param = %u: expected 0 (hemi-oct) or 1 (paper)", param);
    if (na < 2 || nb < 2) return FAIL(VXT_ERR_CORRUPT, "TEXR.angles = %u x %u: expected at least 2", na, nb);
    if (na > R->opt.max_angles || nb > R->opt.max_angles)
        return FAIL(VXT_ERR_LIMIT, "TEXR.angles = %u x %u exceeds max_angles %u", na, nb, R->opt.max_angles);
    if (na != nb) return FAIL(VXT_ERR_UNSUPPORTED, "TEXR.angles = %u x %u: v1 needs a square grid", na, nb);
    if (faces != 6) return FAIL(VXT_ERR_CORRUPT, "TEXR.face_count = %u: expected 6", faces);
    if (levels != 1) return FAIL(VXT_ERR_UNSUPPORTED, "TEXR.level_count = %u: v1.0 reads 1", levels);
    if (tc < 1 || tc > 65536) return FAIL(VXT_ERR_CORRUPT, "TEXR.tile_cells = %u: expected 1 .. 65536", tc);
    if (interp != 0)
        return FAIL(VXT_ERR_UNSUPPORTED, "TEXR.interpolation = %u: expected 0 (bilinear)", interp);
    if (layout > 1)
        return FAIL(VXT_ERR_UNSUPPORTED, "TEXR.layout = %u: expected 0 (nodes) or 1 (centres)", layout);
    if (hasx > 1) return FAIL(VXT_ERR_CORRUPT, "TEXR.has_transform = %u: expected 0 or 1", hasx);
    rdf64s(p + 32, t->lo, 3);
    rdf64s(p + 56, t->hi, 3);
    if (!finite_all(t->lo, 3) || !finite_all(t->hi, 3)) return FAIL(VXT_ERR_CORRUPT, "TEXR.box: not finite");
    for (int i = 0; i < 3; i++)
        if (!(t->lo[i] < t->hi[i]))
            return FAIL(VXT_ERR_CORRUPT, "TEXR.box: min %g >= max %g on axis %d", t->lo[i], t->hi[i], i);
    rdf64s(p + 88, t->o2w, 12);
    rdf64s(p + 184, t->w2o, 12);
    if (!finite_all(t->o2w, 12) || !finite_all(t->w2o, 12))
        return FAIL(VXT_ERR_CORRUPT, "TEXR.object_to_world / world_to_object: not finite");
    double inv[12];
    if (!vxt__affine_invert(t->o2w, inv))
        return FAIL(VXT_ERR_CORRUPT, "TEXR.object_to_world: not invertible");
    for (int i = 0; i < 12; i++)
        if (!near(inv[i], t->w2o[i], 1 + fabs(inv[i])))
            return FAIL(VXT_ERR_CORRUPT, "TEXR.world_to_object[%d] = %g: not the inverse (%g)", i, t->w2o[i],
                        inv[i]);
    static const double id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    if (!hasx && (memcmp(t->o2w, id, sizeof id) || memcmp(t->w2o, id, sizeof id)))
        return FAIL(VXT_ERR_CORRUPT, "TEXR.has_transform = 0 but the matrices are not identity");
    t->param = (vxt_param)param;
    t->na = na;
    t->nb = nb;
    t->tile_cells = tc;
    t->layout = (vxt_layout)layout;
    t->has_transform = (int)hasx;
    return VXT_OK;
}

static vxt_result parse_face(reader *R, vxt_texture *t, const uint8_t *p, uint64_t len) {
    if (len != (uint64_t)VXT_FACES * VXT__FACE_REC)
        return FAIL(VXT_ERR_CORRUPT, "FACE block: length %llu, expected %d", (unsigned long long)len,
                    VXT_FACES * VXT__FACE_REC);
    vxt_face_info canon[VXT_FACES];
    vxt__face_frames(t->lo, t->hi, canon);
    double scale = 0;
    for (int i = 0; i < 3; i++)
        scale += fabs(t->lo[i]) + fabs(t->hi[i]);
    for (int f = 0; f < VXT_FACES; f++) {
        const uint8_t *q = p + (size_t)f * VXT__FACE_REC;
        vxt_face_info *F = &t->faces[f];
        if (vxt__rd32(q) != (uint32_t)f)
            return FAIL(VXT_ERR_CORRUPT, "FACE[%d].face_id = %u: expected %d", f, vxt__rd32(q), f);
        F->grid[0] = vxt__rd32(q + 4);
        F->grid[1] = vxt__rd32(q + 8);
        for (int e = 0; e < 2; e++) {
            uint32_t least = t->layout == VXT_LAYOUT_NODES ? 2 : 1;
            if (F->grid[e] < least)
                return FAIL(VXT_ERR_CORRUPT, "FACE[%d].grid[%d] = %u: expected at least %u", f, e, F->grid[e],
                            least);
            if (F->grid[e] > R->opt.max_cells_per_axis)
                return FAIL(VXT_ERR_LIMIT, "FACE[%d].grid[%d] = %u exceeds max_cells_per_axis %u", f, e,
                            F->grid[e], R->opt.max_cells_per_axis);
        }
        double v[38];
        rdf64s(q + 16, v, 38);
        const double *c = (const double *)&canon[f];
        /* S, Up, N, origin, extent, T, Tinv are laid out as in vxt_face_info */
        static const char *names[] = {"S", "Up", "N", "origin", "extent", "T", "Tinv"};
        static const int counts[] = {3, 3, 3, 3, 2, 12, 12};
        int at = 0;
        for (int n = 0; n < 7; n++)
            for (int i = 0; i < counts[n]; i++, at++)
                if (!isfinite(v[at]) || !near(v[at], c[at], 1 + scale))
                    return FAIL(VXT_ERR_CORRUPT,
                                "FACE[%d].%s[%d] = %g: expected %g (the canonical frame of the box)", f,
                                names[n], i, v[at], c[at]);
        memcpy(F->S, v, 3 * sizeof(double));
        memcpy(F->Up, v + 3, 3 * sizeof(double));
        memcpy(F->N, v + 6, 3 * sizeof(double));
        memcpy(F->origin, v + 9, 3 * sizeof(double));
        memcpy(F->extent, v + 12, 2 * sizeof(double));
        memcpy(F->T, v + 14, 12 * sizeof(double));
        memcpy(F->Tinv, v + 26, 12 * sizeof(double));
        if (!(F->extent[0] > 0) || !(F->extent[1] > 0))
            return FAIL(VXT_ERR_CORRUPT, "FACE[%d].extent: not positive", f);
    }
    return VXT_OK;
}

static vxt_result parse_chan(reader *R, vxt_texture *t, const uint8_t *p, uint64_t len) {
    if (len < 4 || vxt__rd32(p) != 1)
        return FAIL(VXT_ERR_UNSUPPORTED, "CHAN.count = %u: v1 reads exactly 1 channel (tau)",
                    len >= 4 ? vxt__rd32(p) : 0);
    if (len != 4 + VXT__CHAN_REC)
        return FAIL(VXT_ERR_CORRUPT, "CHAN block: length %llu, expected %d", (unsigned long long)len,
                    4 + VXT__CHAN_REC);
    if (!memchr(p + 4, 0, 16)) return FAIL(VXT_ERR_CORRUPT, "CHAN[0].name: not NUL-terminated");
    uint32_t sem = vxt__rd32(p + 20), ty = vxt__rd32(p + 24);
    if (sem != 1) return FAIL(VXT_ERR_UNSUPPORTED, "CHAN[0].semantic = %u: expected 1 (optical depth)", sem);
    if (ty != VXT_SAMPLE_F32 && ty != VXT_SAMPLE_F16)
        return FAIL(VXT_ERR_UNSUPPORTED, "CHAN[0].sample_type = %u: expected 1 (f32) or 2 (f16)", ty);
    t->type = (vxt_sample_type)ty;
    return VXT_OK;
}

static int valid_utf8(const uint8_t *s, size_t n) {
    for (size_t i = 0; i < n;) {
        uint8_t c = s[i];
        size_t k = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : 9;
        if (k == 9 || k > n - i - 1) return 0;
        for (size_t j = 1; j <= k; j++)
            if ((s[i + j] & 0xC0) != 0x80) return 0;
        i += k + 1;
    }
    return 1;
}

static vxt_result parse_meta(reader *R, vxt_texture *t, const uint8_t *p, uint64_t len) {
    if (len < 4) return FAIL(VXT_ERR_CORRUPT, "meta block: length %llu < 4", (unsigned long long)len);
    uint32_t count = vxt__rd32(p);
    uint64_t at = 4;
    const char *prev = NULL;
    for (uint32_t i = 0; i < count; i++) {
        const char *kv[2];
        for (int w = 0; w < 2; w++) {
            if (len - at < 4) return FAIL(VXT_ERR_CORRUPT, "meta[%u]: entry runs past the block", i);
            uint32_t n = vxt__rd32(p + at);
            at += 4;
            if (n < 1 || n > len - at)
                return FAIL(VXT_ERR_CORRUPT, "meta[%u].%s length %u: runs past the block", i,
                            w ? "value" : "key", n);
            const uint8_t *s = p + at;
            if (s[n - 1] != 0 || memchr(s, 0, n - 1) || !valid_utf8(s, n - 1))
                return FAIL(VXT_ERR_CORRUPT, "meta[%u].%s: not NUL-terminated UTF-8", i, w ? "value" : "key");
            kv[w] = (const char *)s;
            at += n;
        }
        if (!kv[0][0]) return FAIL(VXT_ERR_CORRUPT, "meta[%u].key: empty", i);
        if (prev && strcmp(prev, kv[0]) >= 0)
            return FAIL(VXT_ERR_CORRUPT, "meta[%u].key '%s': keys must be sorted and unique", i, kv[0]);
        prev = kv[0];
        if (vxt_texture_set_meta(t, kv[0], kv[1]) != VXT_OK)
            return FAIL(VXT_ERR_NOMEM, "out of memory for metadata");
    }
    if (at != len)
        return FAIL(VXT_ERR_CORRUPT, "meta block: %llu bytes after the last entry",
                    (unsigned long long)(len - at));
    return VXT_OK;
}

static vxt_result inflate_exact(reader *R, const uint8_t *in, size_t n, uint8_t *out, size_t want,
                                size_t ci) {
    z_stream z;
    memset(&z, 0, sizeof z);
    if (inflateInit(&z) != Z_OK) return FAIL(VXT_ERR_NOMEM, "chunk %zu: inflateInit failed", ci);
    z.next_in = (Bytef *)in;
    z.avail_in = (uInt)n;
    z.next_out = out;
    z.avail_out = (uInt)want;
    int rc = inflate(&z, Z_FINISH);
    size_t got = z.total_out;
    int trailing = z.avail_in != 0;
    inflateEnd(&z);
    if (rc == Z_STREAM_END && got == want && !trailing) return VXT_OK;
    if (rc == Z_BUF_ERROR && got == want)
        return FAIL(VXT_ERR_INFLATE, "chunk %zu: inflates to more than raw_size %zu", ci, want);
    if (rc == Z_STREAM_END && trailing)
        return FAIL(VXT_ERR_INFLATE, "chunk %zu: bytes after the end of the zlib stream", ci);
    if (rc == Z_STREAM_END || rc == Z_BUF_ERROR)
        return FAIL(VXT_ERR_INFLATE, "chunk %zu: inflates to %zu bytes, raw_size says %zu", ci, got, want);
    return FAIL(VXT_ERR_INFLATE, "chunk %zu: zlib error %d", ci, rc);
}

/* Codec 2 payload: quantum, budget and metric, then one quadtree per cell. */
static vxt_result decode_quadtree_chunk(reader *R, vxt_texture *t, const uint8_t *raw, size_t n, int f,
                                        uint32_t j0, uint32_t k0, uint32_t nj, uint32_t nk, uint32_t ci,
                                        vxt_qt_scratch *sc) {
    double quantum = vxt__rdf64(raw), tol = vxt__rdf64(raw + 8);
    uint32_t metric = vxt__rd32(raw + 16);
    if (!(quantum > 0) || quantum > 1e30 || !(tol >= 0) || !isfinite(tol) || metric > VXT_ERROR_TAU)
        return FAIL(VXT_ERR_CORRUPT,
                    "chunk %u: quadtree header (quantum %g, max_error %g, metric %u) invalid", ci, quantum,
                    tol, metric);
    if (t->max_error == 0) {
        t->max_error = tol;
        t->error_metric = (vxt_error_metric)metric;
    } else if (t->max_error != tol || t->error_metric != (vxt_error_metric)metric) {
        return FAIL(VXT_ERR_CORRUPT, "chunk %u: quadtree budget differs from the first chunk's", ci);
    }
    const vxt_face_info *F = &t->faces[f];
    size_t per_cell = (size_t)t->na * t->nb;
    const uint8_t *p = raw + 24, *end = raw + n;
    vxt__qt_chunk_begin(sc);
    for (uint32_t k = k0; k < k0 + nk; k++)
        for (uint32_t j = j0; j < j0 + nj; j++) {
            float *dst = t->tab[f] + ((size_t)k * F->grid[0] + j) * per_cell;
            vxt_result r = vxt__qt_decode_cell(&p, end, t->na, quantum, sc, dst);
            if (r != VXT_OK)
                return FAIL(r, "chunk %u (face %d) cell (%u,%u): quadtree stream %s", ci, f, j, k,
                            r == VXT_ERR_TRUNCATED ? "ends early" : "holds an invalid split flag or value");
            for (size_t s = 0; s < per_cell; s++)
                if (!isfinite(dst[s]))
                    return FAIL(VXT_ERR_CORRUPT, "chunk %u (face %d) cell (%u,%u): value not finite", ci, f,
                                j, k);
        }
    if (p != end)
        return FAIL(VXT_ERR_CORRUPT, "chunk %u: %zu bytes after the last quadtree", ci, (size_t)(end - p));
    return VXT_OK;
}

static vxt_result read_chunks(reader *R, vxt_texture *t, const uint8_t *idx, uint32_t count,
                              uint64_t data_off, uint64_t data_end) {
    size_t w = vxt__sample_size(t->type), per_cell = (size_t)t->na * t->nb;
    uint32_t tc = t->tile_cells;
    uint64_t tile_raw_max;
    if (!vxt__mul_u64((uint64_t)tc * tc, (uint64_t)per_cell * w, &tile_raw_max)) tile_raw_max = UINT64_MAX;
    uint64_t off = data_off;
    uint8_t *cbuf = NULL, *raw = NULL, *filt = NULL;
    size_t cbuf_cap = 0, raw_cap = 0;
    vxt_result r = VXT_OK;
    uint32_t ci = 0;
    vxt_qt_scratch sc;
    memset(&sc, 0, sizeof sc);
    /* the entries are read in tile order below: there must be exactly one per tile */
    uint64_t expected = 0;
    for (int f = 0; f < VXT_FACES; f++)
        expected +=
            (uint64_t)vxt__tiles_along(t->faces[f].grid[0], tc) * vxt__tiles_along(t->faces[f].grid[1], tc);
    if (expected != count)
        return FAIL(VXT_ERR_CORRUPT, "INDX.count = %u: the sample grids and tile size need %llu chunks",
                    count, (unsigned long long)expected);
    /* count <= max_chunks, and the INDX block that holds the entries was read whole */
    t->chunks = vxt__calloc(R->a, count ? count : 1, sizeof *t->chunks);
    if (!t->chunks) return FAIL(VXT_ERR_NOMEM, "out of memory for the chunk index");
    t->chunk_count = count;
    for (int f = 0; f < VXT_FACES && r == VXT_OK; f++) {
        const vxt_face_info *F = &t->faces[f];
        for (uint32_t k0 = 0; k0 < F->grid[1] && r == VXT_OK; k0 += tc)
            for (uint32_t j0 = 0; j0 < F->grid[0] && r == VXT_OK; j0 += tc, ci++) {
                const uint8_t *e = idx + (size_t)ci * VXT__INDEX_ENTRY;
                uint32_t nj = F->grid[0] - j0 < tc ? F->grid[0] - j0 : tc;
                uint32_t nk = F->grid[1] - k0 < tc ? F->grid[1] - k0 : tc;
                uint32_t want[6] = {0, (uint32_t)f, j0, k0, nj, nk};
                static const char *fn[6] = {"level", "face", "cell_j", "cell_k", "cells_j", "cells_k"};
                for (int i = 0; i < 6 && r == VXT_OK; i++)
                    if (vxt__rd32(e + 4 * i) != want[i])
                        r = FAIL(VXT_ERR_CORRUPT, "INDX[%u].%s = %u: expected %u (tiles in canonical order)",
                                 ci, fn[i], vxt__rd32(e + 4 * i), want[i]);
                if (r != VXT_OK) break;
                uint32_t codec = vxt__rd32(e + 24), filter = vxt__rd32(e + 28);
                uint64_t at = vxt__rd64(e + 32), csize = vxt__rd64(e + 40), rsize = vxt__rd64(e + 48);
                uint32_t crc = vxt__rd32(e + 56);
                uint64_t expect_raw = (uint64_t)nj * nk * per_cell * w;
                /* a quadtree stream's size varies; bound it by the most a tree can hold */
                uint64_t qt_max = 24 + (uint64_t)nj * nk * (40 + 11 * (uint64_t)per_cell);
                int qt = codec == VXT__CODEC_QUADTREE;
                if (codec > VXT__CODEC_QUADTREE)
                    r = FAIL(VXT_ERR_UNSUPPORTED,
                             "INDX[%u].codec = %u: expected 0 (none), 1 (zlib) or 2 (quadtree)", ci, codec);
                else if (filter > VXT__FILTER_CELL_DELTA || (qt && filter != VXT__FILTER_NONE))
                    r = FAIL(VXT_ERR_UNSUPPORTED, "INDX[%u].filter = %u: expected 0 or 1 (0 with codec 2)",
                             ci, filter);
                else if (qt && t->type != VXT_SAMPLE_F32)
                    r = FAIL(VXT_ERR_CORRUPT, "INDX[%u].codec = 2 needs CHAN[0].sample_type 1 (f32)", ci);
                else if (qt && vxt__qt_levels(t->na) < 0)
                    r = FAIL(VXT_ERR_CORRUPT,
                             "INDX[%u].codec = 2: quadtree tables need 2^L + 1 angles, not %u", ci, t->na);
                else if (at != off)
                    r = FAIL(VXT_ERR_CORRUPT, "INDX[%u].offset = %llu: expected %llu (chunks are contiguous)",
                             ci, (unsigned long long)at, (unsigned long long)off);
                else if (qt ? (rsize < 24 || rsize > qt_max) : (rsize != expect_raw || rsize > tile_raw_max))
                    r = FAIL(VXT_ERR_CORRUPT, "INDX[%u].raw_size = %llu: expected %s%llu", ci,
                             (unsigned long long)rsize, qt ? "24 .. " : "",
                             (unsigned long long)(qt ? qt_max : expect_raw));
                else if (csize > R->opt.max_chunk_bytes || rsize > R->opt.max_chunk_bytes)
                    r = FAIL(VXT_ERR_LIMIT, "INDX[%u]: chunk of %llu / %llu bytes exceeds max_chunk_bytes",
                             ci, (unsigned long long)csize, (unsigned long long)rsize);
                else if (codec == VXT__CODEC_NONE && csize != rsize)
                    r = FAIL(VXT_ERR_CORRUPT, "INDX[%u].stored_size = %llu: uncompressed needs raw_size", ci,
                             (unsigned long long)csize);
                else if (data_end - off < VXT__CHUNK_LEADER || csize > data_end - off - VXT__CHUNK_LEADER)
                    r = FAIL(VXT_ERR_CORRUPT, "INDX[%u].stored_size = %llu: runs past the data region", ci,
                             (unsigned long long)csize);
                if (r != VXT_OK) break;
                uint8_t lead[VXT__CHUNK_LEADER];
                if ((r = rd(R, off, lead, sizeof lead, "chunk leader")) != VXT_OK) break;
                if (vxt__rd32(lead) != VXT__FOURCC('C', 'H', 'N', 'K') || vxt__rd32(lead + 4) != 0 ||
                    vxt__rd32(lead + 8) != (uint32_t)f || vxt__rd32(lead + 12) != j0 ||
                    vxt__rd32(lead + 16) != k0 || vxt__rd32(lead + 20) != 0 ||
                    vxt__rd64(lead + 24) != csize) {
                    r = FAIL(VXT_ERR_CORRUPT,
                             "chunk %u at offset %llu: leader does not match its index entry", ci,
                             (unsigned long long)off);
                    break;
                }
                t->chunks[ci] =
                    (vxt_chunk_info){0, (uint32_t)f, j0, k0, nj, nk, codec, filter, off, csize, rsize, crc};
                if (csize > cbuf_cap) {
                    uint8_t *n = vxt__realloc(R->a, cbuf, (size_t)csize);
                    if (!n) {
                        r = FAIL(VXT_ERR_NOMEM, "out of memory for chunk %u", ci);
                        break;
                    }
                    cbuf = n;
                    cbuf_cap = (size_t)csize;
                }
                if (rsize > raw_cap) {
                    uint8_t *n1 = vxt__realloc(R->a, raw, (size_t)rsize);
                    if (n1) raw = n1;
                    uint8_t *n2 = n1 ? vxt__realloc(R->a, filt, (size_t)rsize) : NULL;
                    if (n2) filt = n2;
                    if (!n1 || !n2) {
                        r = FAIL(VXT_ERR_NOMEM, "out of memory for chunk %u", ci);
                        break;
                    }
                    raw_cap = (size_t)rsize;
                }
                if ((r = rd(R, off + VXT__CHUNK_LEADER, cbuf, (size_t)csize, "chunk payload")) != VXT_OK)
                    break;
                uint32_t got = (uint32_t)crc32(0L, cbuf, (uInt)csize);
                if (CRC_BAD(got, crc)) {
                    r = FAIL(VXT_ERR_CRC, "chunk %u (face %d, cells %u,%u): CRC-32 %08x, index says %08x", ci,
                             f, j0, k0, got, crc);
                    break;
                }
                uint8_t *stage = filter ? filt : raw;
                if (codec != VXT__CODEC_NONE)
                    r = inflate_exact(R, cbuf, (size_t)csize, stage, (size_t)rsize, ci);
                else
                    memcpy(stage, cbuf, (size_t)rsize);
                if (r != VXT_OK) break;
                if (qt) {
                    if (!sc.split && vxt__qt_scratch_init(&sc, t->na, R->a) != VXT_OK) {
                        r = FAIL(VXT_ERR_NOMEM, "out of memory for quadtree decoding");
                        break;
                    }
                    r = decode_quadtree_chunk(R, t, raw, (size_t)rsize, f, j0, k0, nj, nk, ci, &sc);
                    off += VXT__CHUNK_LEADER + csize;
                    continue;
                }
                if (filter) vxt__filter_decode(filt, raw, (size_t)nj * nk, per_cell, w);
                const uint8_t *q = raw;
                for (uint32_t k = k0; k < k0 + nk && r == VXT_OK; k++)
                    for (uint32_t j = j0; j < j0 + nj && r == VXT_OK; j++) {
                        float *dst = t->tab[f] + ((size_t)k * F->grid[0] + j) * per_cell;
                        for (size_t s = 0; s < per_cell; s++, q += w) {
                            float v;
                            if (w == 2) {
                                v = vxt__f16_to_f32(vxt__rd16(q));
                            } else {
                                uint32_t u = vxt__rd32(q);
                                memcpy(&v, &u, 4);
                            }
                            if (!(v >= 0) || !isfinite(v)) {
                                r = FAIL(VXT_ERR_CORRUPT,
                                         "face %d cell (%u,%u) sample (%zu,%zu): %g is not a finite "
                                         "optical depth >= 0",
                                         f, j, k, s % t->na, s / t->na, (double)v);
                                break;
                            }
                            dst[s] = v;
                        }
                    }
                off += VXT__CHUNK_LEADER + csize;
            }
    }
    if (r == VXT_OK && ci != count)
        r = FAIL(VXT_ERR_CORRUPT, "INDX.count = %u: the cell grids need %u chunks", count, ci);
    if (r == VXT_OK && off != data_end)
        r = FAIL(VXT_ERR_CORRUPT, "data region: %llu bytes after the last chunk",
                 (unsigned long long)(data_end - off));
    vxt__free(R->a, cbuf);
    vxt__free(R->a, raw);
    vxt__free(R->a, filt);
    vxt__qt_scratch_free(&sc);
    return r;
}

static vxt_result open_reader(reader *R, vxt_texture **out) {
    uint8_t h[VXT__MAGIC_LEN + VXT__HEADER_SIZE];
    vxt_result r;
    if (R->size < VXT__MAGIC_LEN)
        return FAIL(VXT_ERR_TRUNCATED, "magic: input has %llu bytes, a .vxt file starts with 12",
                    (unsigned long long)R->size);
    if ((r = rd(R, 0, h, VXT__MAGIC_LEN, "magic")) != VXT_OK) return r;
    if (memcmp(h, vxt__magic, VXT__MAGIC_LEN)) {
        if (!memcmp(h, vxt__magic, 5) && h[5] != '1' && h[6] == 0xBB)
            return FAIL(VXT_ERR_VERSION, "magic: container major version '%c', this library reads 1", h[5]);
        if (!memcmp(h, vxt__magic, 7))
            return FAIL(VXT_ERR_MAGIC, "magic: line-ending bytes changed (damaged by a text-mode transfer?)");
        return FAIL(VXT_ERR_MAGIC, "magic: bytes 0-11 are not \\xABVXT 1\\xBB\\r\\n\\x1A\\n\\0");
    }
    if ((r = rd(R, VXT__MAGIC_LEN, h + VXT__MAGIC_LEN, VXT__HEADER_SIZE, "header")) != VXT_OK) return r;
    const uint8_t *H = h + VXT__MAGIC_LEN;
    uint32_t hsize = vxt__rd32(H + 4);
    if (hsize != VXT__HEADER_SIZE)
        return FAIL(VXT_ERR_CORRUPT, "header.header_size = %u: expected %d", hsize, VXT__HEADER_SIZE);
    uint32_t hcrc = (uint32_t)crc32(0L, h, VXT__MAGIC_LEN + VXT__HEADER_SIZE - 4);
    if (CRC_BAD(hcrc, vxt__rd32(H + 60)))
        return FAIL(VXT_ERR_CRC, "header: CRC-32 %08x, stored %08x", hcrc, vxt__rd32(H + 60));
    if (vxt__rd16(H) != VXT_FORMAT_MAJOR)
        return FAIL(VXT_ERR_VERSION, "header.version_major = %u: this library reads 1", vxt__rd16(H));
    uint64_t req = vxt__rd64(H + 8);
    if (req)
        return FAIL(VXT_ERR_UNSUPPORTED, "header.required_features = 0x%llx: none known",
                    (unsigned long long)req);
    uint64_t boff = vxt__rd64(H + 24), bsize = vxt__rd64(H + 32), doff = vxt__rd64(H + 40),
             dsize = vxt__rd64(H + 48), dend;
    if (boff != VXT__MAGIC_LEN + VXT__HEADER_SIZE)
        return FAIL(VXT_ERR_CORRUPT, "header.blocks_offset = %llu: expected %d", (unsigned long long)boff,
                    VXT__MAGIC_LEN + VXT__HEADER_SIZE);
    if (!vxt__add_u64(boff, bsize, &dend) || doff != dend)
        return FAIL(VXT_ERR_CORRUPT, "header.data_offset = %llu: expected blocks_offset + blocks_size",
                    (unsigned long long)doff);
    if (!vxt__add_u64(doff, dsize, &dend))
        return FAIL(VXT_ERR_CORRUPT, "header.data_size = %llu: overflows", (unsigned long long)dsize);
    if (dend > R->size)
        return FAIL(VXT_ERR_TRUNCATED, "header: file should have %llu bytes, input has %llu",
                    (unsigned long long)dend, (unsigned long long)R->size);
    if (dend < R->size)
        return FAIL(VXT_ERR_CORRUPT, "header: %llu bytes after the end of the data region",
                    (unsigned long long)(R->size - dend));

    vxt_texture *t;
    if (vxt__texture_new(R->opt.alloc, &t) != VXT_OK) return FAIL(VXT_ERR_NOMEM, "out of memory");
    t->format_major = vxt__rd16(H);
    t->format_minor = vxt__rd16(H + 2);
    uint8_t *idx = NULL, *payload = NULL;
    uint32_t nchunks = 0;
    int seen_texr = 0, seen_face = 0, seen_chan = 0, seen_meta = 0, seen_indx = 0, seen_end = 0;
    uint64_t at = boff;
    int bi = 0;
    while (r == VXT_OK && !seen_end) {
        uint8_t bh[VXT__BLOCK_HEAD];
        if (doff - at < VXT__BLOCK_HEAD + 4) {
            r = FAIL(VXT_ERR_CORRUPT, "blocks: no END block before data_offset %llu",
                     (unsigned long long)doff);
            break;
        }
        if ((r = rd(R, at, bh, sizeof bh, "block header")) != VXT_OK) break;
        uint32_t type = vxt__rd32(bh);
        uint64_t len = vxt__rd64(bh + 8);
        char tn[5];
        for (int i = 0; i < 4; i++)
            tn[i] = (bh[i] >= 32 && bh[i] < 127) ? (char)bh[i] : '?';
        tn[4] = 0;
        if (len > doff - at - VXT__BLOCK_HEAD - 4) {
            r = FAIL(VXT_ERR_CORRUPT, "block %d '%s' at offset %llu: length %llu runs past data_offset", bi,
                     tn, (unsigned long long)at, (unsigned long long)len);
            break;
        }
        int known = type == VXT__FOURCC('T', 'E', 'X', 'R') || type == VXT__FOURCC('F', 'A', 'C', 'E') ||
                    type == VXT__FOURCC('C', 'H', 'A', 'N') || type == VXT__FOURCC('m', 'e', 't', 'a') ||
                    type == VXT__FOURCC('I', 'N', 'D', 'X') || type == VXT__FOURCC('E', 'N', 'D', ' ');
        if (!known) {
            if (bh[0] >= 'A' && bh[0] <= 'Z') {
                r = FAIL(VXT_ERR_UNSUPPORTED, "block %d '%s': unknown critical block", bi, tn);
                break;
            }
            /* Unknown ancillary block: skip it, but only once its CRC shows the
             * type itself was not damaged into something unknown. */
            uint8_t piece[4096];
            uint32_t crc = (uint32_t)crc32(0L, bh, VXT__BLOCK_HEAD);
            uint64_t left = len, pos = at + VXT__BLOCK_HEAD;
            while (r == VXT_OK && left) {
                size_t step = left < sizeof piece ? (size_t)left : sizeof piece;
                r = rd(R, pos, piece, step, "ancillary block");
                crc = (uint32_t)crc32(crc, piece, (uInt)step);
                pos += step;
                left -= step;
            }
            if (r == VXT_OK) r = rd(R, pos, piece, 4, "ancillary block CRC");
            if (r == VXT_OK && CRC_BAD(crc, vxt__rd32(piece)))
                r = FAIL(VXT_ERR_CRC, "block %d '%s' at offset %llu: CRC-32 %08x, stored %08x", bi, tn,
                         (unsigned long long)at, crc, vxt__rd32(piece));
            at += VXT__BLOCK_HEAD + len + 4;
            bi++;
            continue;
        }
        int is_meta = type == VXT__FOURCC('m', 'e', 't', 'a'),
            is_indx = type == VXT__FOURCC('I', 'N', 'D', 'X');
        uint64_t cap = is_meta   ? R->opt.max_meta_bytes
                       : is_indx ? 8 + (uint64_t)R->opt.max_chunks * VXT__INDEX_ENTRY
                                 : 4096;
        if (len > cap) {
            r = FAIL(VXT_ERR_LIMIT, "block '%s': length %llu exceeds the limit %llu (%s)", tn,
                     (unsigned long long)len, (unsigned long long)cap,
                     is_meta   ? "max_meta_bytes"
                     : is_indx ? "max_chunks"
                               : "fixed-size block");
            break;
        }
        payload = vxt__malloc(R->a, VXT__BLOCK_HEAD + (size_t)len + 4);
        if (!payload) {
            r = FAIL(VXT_ERR_NOMEM, "out of memory for block '%s'", tn);
            break;
        }
        if ((r = rd(R, at, payload, VXT__BLOCK_HEAD + (size_t)len + 4, "block")) != VXT_OK) break;
        uint32_t crc = (uint32_t)crc32(0L, payload, (uInt)(VXT__BLOCK_HEAD + len));
        if (CRC_BAD(crc, vxt__rd32(payload + VXT__BLOCK_HEAD + len))) {
            r = FAIL(VXT_ERR_CRC, "block '%s' at offset %llu: CRC-32 %08x, stored %08x", tn,
                     (unsigned long long)at, crc, vxt__rd32(payload + VXT__BLOCK_HEAD + len));
            break;
        }
        const uint8_t *p = payload + VXT__BLOCK_HEAD;
        if (type != VXT__FOURCC('T', 'E', 'X', 'R') && !seen_texr) {
            r = FAIL(VXT_ERR_CORRUPT, "block '%s': TEXR must come first", tn);
        } else if (type == VXT__FOURCC('T', 'E', 'X', 'R')) {
            r = seen_texr++ ? FAIL(VXT_ERR_CORRUPT, "block TEXR: appears twice") : parse_texr(R, t, p, len);
        } else if (type == VXT__FOURCC('F', 'A', 'C', 'E')) {
            r = seen_face++ ? FAIL(VXT_ERR_CORRUPT, "block FACE: appears twice") : parse_face(R, t, p, len);
        } else if (type == VXT__FOURCC('C', 'H', 'A', 'N')) {
            r = seen_chan++ ? FAIL(VXT_ERR_CORRUPT, "block CHAN: appears twice") : parse_chan(R, t, p, len);
        } else if (type == VXT__FOURCC('m', 'e', 't', 'a')) {
            r = seen_meta++ ? FAIL(VXT_ERR_CORRUPT, "block meta: appears twice") : parse_meta(R, t, p, len);
        } else if (type == VXT__FOURCC('I', 'N', 'D', 'X')) {
            if (seen_indx++ || !seen_face || !seen_chan) {
                r = FAIL(VXT_ERR_CORRUPT, "block INDX: must follow FACE and CHAN, once");
            } else if (len < 8 || vxt__rd32(p + 4) != VXT__INDEX_ENTRY ||
                       (len - 8) / VXT__INDEX_ENTRY != vxt__rd32(p) || (len - 8) % VXT__INDEX_ENTRY) {
                r = FAIL(VXT_ERR_CORRUPT, "INDX: count/entry_size do not match its length %llu",
                         (unsigned long long)len);
            } else if (vxt__rd32(p) > R->opt.max_chunks) {
                r = FAIL(VXT_ERR_LIMIT, "INDX.count = %u exceeds max_chunks %u", vxt__rd32(p),
                         R->opt.max_chunks);
            } else {
                nchunks = vxt__rd32(p);
                idx = payload; /* keep it */
                payload = NULL;
            }
        } else { /* END */
            if (len != 0)
                r = FAIL(VXT_ERR_CORRUPT, "block END: length %llu, expected 0", (unsigned long long)len);
            else if (!seen_indx)
                r = FAIL(VXT_ERR_CORRUPT, "block END: no INDX block before it");
            else if (at + VXT__BLOCK_HEAD + 4 != doff)
                r = FAIL(VXT_ERR_CORRUPT, "block END: ends at %llu, data_offset is %llu",
                         (unsigned long long)(at + VXT__BLOCK_HEAD + 4), (unsigned long long)doff);
            seen_end = 1;
        }
        vxt__free(R->a, payload);
        payload = NULL;
        at += VXT__BLOCK_HEAD + len + 4;
        bi++;
    }
    vxt__free(R->a, payload);
    if (r == VXT_OK) {
        /* Every size is known now: bound the tables before allocating them. */
        uint64_t total = 0;
        for (int f = 0; f < VXT_FACES && r == VXT_OK; f++) {
            uint64_t n;
            if (!vxt__mul_u64((uint64_t)t->faces[f].grid[0] * t->faces[f].grid[1],
                              (uint64_t)t->na * t->nb * sizeof(float), &n) ||
                !vxt__add_u64(total, n, &total) || total > R->opt.max_decoded_bytes)
                r = FAIL(VXT_ERR_LIMIT, "tables: face %d brings the decoded size past max_decoded_bytes %llu",
                         f, (unsigned long long)R->opt.max_decoded_bytes);
        }
    }
    if (r == VXT_OK && (!seen_face || !seen_chan || !seen_indx))
        r = FAIL(VXT_ERR_CORRUPT, "blocks: FACE, CHAN and INDX are required");
    if (r == VXT_OK) {
        vxt__texture_prepare(t);
        r = vxt__texture_alloc_tables(t, R->diag);
    }
    if (r == VXT_OK) r = read_chunks(R, t, idx + VXT__BLOCK_HEAD + 8, nchunks, doff, dend);
    vxt__free(R->a, idx);
    if (r != VXT_OK) {
        vxt_texture_free(t);
        return r;
    }
    *out = t;
    return VXT_OK;
}

static vxt_result open_common(vxt_read_fn read, void *user, uint64_t size, const vxt_open_options *opt,
                              vxt_texture **out, vxt_diag *diag) {
    if (!out) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "out is NULL");
    *out = NULL;
    reader R;
    memset(&R, 0, sizeof R);
    vxt_open_options_init(&R.opt);
    if (opt) {
        if (opt->struct_size < sizeof(size_t))
            return vxt__fail(diag, VXT_ERR_INVALID_ARG, "open options: struct_size not set");
        memcpy(&R.opt, opt, opt->struct_size < sizeof R.opt ? opt->struct_size : sizeof R.opt);
    }
    R.read = read;
    R.user = user;
    R.size = size;
    R.a = R.opt.alloc;
    R.diag = diag;
    if (diag) {
        diag->code = VXT_OK;
        diag->message[0] = 0;
    }
    return open_reader(&R, out);
}

typedef struct mem_src {
    const uint8_t *p;
    size_t n;
} mem_src;

static size_t mem_read(void *user, uint64_t off, void *dst, size_t size) {
    mem_src *m = user;
    if (off > m->n) return 0;
    size_t avail = m->n - (size_t)off;
    if (size > avail) size = avail;
    memcpy(dst, m->p + off, size);
    return size;
}

vxt_result vxt_open_memory(const void *data, size_t size, const vxt_open_options *opt, vxt_texture **out,
                           vxt_diag *diag) {
    if (!data && size) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "data is NULL");
    mem_src m = {data, size};
    return open_common(mem_read, &m, size, opt, out, diag);
}

vxt_result vxt_open_callbacks(vxt_read_fn read, void *user, uint64_t size, const vxt_open_options *opt,
                              vxt_texture **out, vxt_diag *diag) {
    if (!read) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "read callback is NULL");
    return open_common(read, user, size, opt, out, diag);
}

static size_t file_read(void *user, uint64_t off, void *dst, size_t size) {
    FILE *f = user;
    if (off > (uint64_t)INT64_MAX || fseeko(f, (off_t)off, SEEK_SET) != 0) return 0;
    return fread(dst, 1, size, f);
}

vxt_result vxt_open_file(const char *path, const vxt_open_options *opt, vxt_texture **out, vxt_diag *diag) {
    if (!path) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "path is NULL");
    if (out) *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) return vxt__fail(diag, VXT_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return vxt__fail(diag, VXT_ERR_IO, "%s: not a regular file", path);
    }
    vxt_diag local;
    vxt_result r = open_common(file_read, f, (uint64_t)st.st_size, opt, out, &local);
    fclose(f);
    if (r != VXT_OK && diag) {
        diag->code = r;
        int n = snprintf(diag->message, sizeof diag->message, "%.120s: ", path);
        size_t used = n > 0 ? (size_t)n : 0, ml = strlen(local.message);
        if (ml > sizeof diag->message - 1 - used) ml = sizeof diag->message - 1 - used;
        memcpy(diag->message + used, local.message, ml);
        diag->message[used + ml] = 0;
    }
    return r;
}
