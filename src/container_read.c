/* The .vxt decoder: every size, offset, checksum, enum and float is checked
 * before it is used, and every limit before anything is allocated. */
#include "codec.h"
#include "kind.h"
#include "reader.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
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

typedef vxt__reader reader;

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
    R->bytes_read += n;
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
    if (param > 2)
        return FAIL(VXT_ERR_UNSUPPORTED,
                    "TEXR.param = %u: expected 0 (hemi-oct), 1 (paper) or 2 (face pairs)", param);
    if (param == VXT_PARAM_PAIRS) {
        if (na != 0 || nb != 0)
            return FAIL(VXT_ERR_CORRUPT, "TEXR.angles = %u x %u: face-pair tables (param 2) need 0 x 0", na,
                        nb);
        if (layout != 0)
            return FAIL(VXT_ERR_CORRUPT, "TEXR.layout = %u: face-pair tables (param 2) need 0 (nodes)",
                        layout);
    } else if (na < 2 || nb < 2)
        return FAIL(VXT_ERR_CORRUPT, "TEXR.angles = %u x %u: expected at least 2", na, nb);
    if (na > R->opt.max_angles || nb > R->opt.max_angles)
        return FAIL(VXT_ERR_LIMIT, "TEXR.angles = %u x %u exceeds max_angles %u", na, nb, R->opt.max_angles);
    if (na != nb) return FAIL(VXT_ERR_UNSUPPORTED, "TEXR.angles = %u x %u: v1 needs a square grid", na, nb);
    if (faces != 6) return FAIL(VXT_ERR_CORRUPT, "TEXR.face_count = %u: expected 6", faces);
    if (levels < 1 || levels > VXT__MAX_LEVELS)
        return FAIL(VXT_ERR_UNSUPPORTED, "TEXR.level_count = %u: expected 1 .. %d", levels, VXT__MAX_LEVELS);
    if (tc < 1 || tc > 65536) return FAIL(VXT_ERR_CORRUPT, "TEXR.tile_cells = %u: expected 1 .. 65536", tc);
    if (interp > 1)
        return FAIL(VXT_ERR_UNSUPPORTED, "TEXR.interpolation = %u: expected 0 (bilinear) or 1 (Catmull-Rom)",
                    interp);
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
    t->lv[0].na = na;
    t->lv[0].nb = nb;
    t->tile_cells = tc;
    t->level_count = (int)levels;
    t->interp = (vxt_interp)interp;
    t->layout = (vxt_layout)layout;
    t->has_transform = (int)hasx;
    vxt__texture_set_scale(t);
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
    uint32_t cells[3];
    if (t->param == VXT_PARAM_PAIRS && !vxt__pairs_axis_counts(t, cells))
        return FAIL(VXT_ERR_CORRUPT, "FACE[].J/K: face-pair tables need faces that meet at an edge to have "
                                     "the same node count along it (at least 2)");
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
static vxt_result decode_quadtree_chunk(reader *R, vxt_texture *t, const uint8_t *raw, size_t n,
                                        const vxt_chunk_info *c, size_t ci, float *dst, size_t row_cells,
                                        vxt_qt_scratch *sc) {
    double quantum = vxt__rdf64(raw), tol = vxt__rdf64(raw + 8);
    uint32_t metric = vxt__rd32(raw + 16);
    int opacity = c->codec == VXT__CODEC_QT_OPACITY;
    if (!(quantum > 0) || quantum > 1e30 || !(tol >= 0) || !isfinite(tol) || metric > VXT_ERROR_TAU)
        return FAIL(VXT_ERR_CORRUPT,
                    "chunk %zu: quadtree header (quantum %g, max_error %g, metric %u) invalid", ci, quantum,
                    tol, metric);
    if (opacity && metric != VXT_ERROR_TRANSMITTANCE)
        return FAIL(VXT_ERR_CORRUPT,
                    "chunk %zu: codec 3 (opacity) with metric %u: expected 0 (transmittance)", ci, metric);
    if (t->max_error == 0) {
        t->max_error = tol;
        t->error_metric = (vxt_error_metric)metric;
    } else if (t->max_error != tol || t->error_metric != (vxt_error_metric)metric) {
        return FAIL(VXT_ERR_CORRUPT, "chunk %zu: quadtree budget differs from the first chunk's", ci);
    }
    const vxt__level *L = &t->lv[c->level];
    size_t per_cell = L->per_cell[c->face];
    const uint8_t *p = raw + 24, *end = raw + n;
    vxt__qt_chunk_begin(sc);
    for (uint32_t k = 0; k < c->nk; k++)
        for (uint32_t j = 0; j < c->nj; j++) {
            float *out = dst + ((size_t)k * row_cells + j) * per_cell;
            vxt_result r = vxt__qt_decode_cell(&p, end, L->na, quantum, opacity, sc, out);
            if (r != VXT_OK)
                return FAIL(r, "chunk %zu (level %u face %u) cell (%u,%u): quadtree stream %s", ci, c->level,
                            c->face, c->j0 + j, c->k0 + k,
                            r == VXT_ERR_TRUNCATED ? "ends early" : "holds an invalid split flag or value");
            for (size_t s = 0; s < per_cell; s++)
                if (!isfinite(out[s]))
                    return FAIL(VXT_ERR_CORRUPT,
                                "chunk %zu (level %u face %u) cell (%u,%u): value not finite", ci, c->level,
                                c->face, c->j0 + j, c->k0 + k);
        }
    if (p != end)
        return FAIL(VXT_ERR_CORRUPT, "chunk %zu: %zu bytes after the last quadtree", ci, (size_t)(end - p));
    return VXT_OK;
}

static vxt_result decode_quant_chunk(reader *R, vxt_texture *t, const vxt_chunk_info *c, size_t ci,
                                     vxt__chunk_scratch *cs, float *dst, size_t row_cells, size_t per_cell,
                                     size_t rsize) {
    vxt__quant_head h;
    vxt_result r = vxt__quant_header(cs->raw, rsize, (size_t)c->nj * c->nk * per_cell, &h);
    if (r != VXT_OK)
        return FAIL(VXT_ERR_CORRUPT,
                    "chunk %zu (level %u face %u): codec 4 header (quantum, max_error, metric, word size, "
                    "predictor) invalid or raw_size %zu does not fit it",
                    ci, c->level, c->face, rsize);
    if (t->max_error == 0) {
        t->max_error = h.max_error;
        t->error_metric = (vxt_error_metric)h.metric;
    } else if (t->max_error != h.max_error || t->error_metric != (vxt_error_metric)h.metric) {
        return FAIL(VXT_ERR_CORRUPT, "chunk %zu: codec 4 budget differs from the first chunk's", ci);
    }
    size_t need = ((size_t)c->nj + 2) * per_cell;
    if (need > cs->quant_cap) {
        uint32_t *n = vxt__realloc(R->a, cs->quant, need * sizeof *n);
        if (!n) return FAIL(VXT_ERR_NOMEM, "out of memory for chunk %zu", ci);
        cs->quant = n;
        cs->quant_cap = need;
    }
    vxt__tile_out o = {dst, row_cells, per_cell, c->nj, c->nk};
    vxt__run_layout lay;
    vxt__run_layout_of(t, (int)c->level, (int)c->face, &lay);
    if (vxt__quant_decode(cs->raw, &h, &o, &lay, cs->quant, R->a) != VXT_OK)
        return FAIL(VXT_ERR_NOMEM, "out of memory decoding chunk %zu", ci);
    return VXT_OK;
}

void vxt__chunk_scratch_free(const vxt_allocator *a, vxt__chunk_scratch *cs) {
    vxt__free(a, cs->raw);
    vxt__free(a, cs->filt);
    vxt__free(a, cs->quant);
    vxt__qt_scratch_free(&cs->qt);
    memset(cs, 0, sizeof *cs);
}

float *vxt__chunk_dst(const vxt_texture *t, size_t ci, size_t *row_cells) {
    const vxt_chunk_info *c = &t->chunks[ci];
    const vxt__level *L = &t->lv[c->level];
    *row_cells = L->grid[c->face][0];
    return L->tab[c->face] + ((size_t)c->k0 * L->grid[c->face][0] + c->j0) * L->per_cell[c->face];
}

vxt_result vxt__decode_chunk(reader *R, vxt_texture *t, size_t ci, const uint8_t *bytes, float *dst,
                             size_t row_cells, vxt__chunk_scratch *cs) {
    const vxt_chunk_info *c = &t->chunks[ci];
    const vxt__level *L = &t->lv[c->level];
    size_t w = vxt__sample_size(t->type), per_cell = L->per_cell[c->face];
    const uint8_t *lead = bytes, *payload = bytes + VXT__CHUNK_LEADER;
    size_t csize = (size_t)c->stored_size, rsize = (size_t)c->raw_size;
    vxt_result r = VXT_OK;
    if (vxt__rd32(lead) != VXT__FOURCC('C', 'H', 'N', 'K') || vxt__rd32(lead + 4) != c->level ||
        vxt__rd32(lead + 8) != c->face || vxt__rd32(lead + 12) != c->j0 || vxt__rd32(lead + 16) != c->k0 ||
        vxt__rd32(lead + 20) != 0 || vxt__rd64(lead + 24) != c->stored_size)
        return FAIL(VXT_ERR_CORRUPT, "chunk %zu at offset %llu: leader does not match its index entry", ci,
                    (unsigned long long)c->offset);
    uint32_t got = (uint32_t)crc32(0L, payload, (uInt)csize);
    if (CRC_BAD(got, c->crc))
        return FAIL(VXT_ERR_CRC, "chunk %zu (level %u, face %u, cells %u,%u): CRC-32 %08x, index says %08x",
                    ci, c->level, c->face, c->j0, c->k0, got, c->crc);
    if (rsize > cs->cap) {
        uint8_t *n1 = vxt__realloc(R->a, cs->raw, rsize);
        if (n1) cs->raw = n1;
        uint8_t *n2 = n1 ? vxt__realloc(R->a, cs->filt, rsize) : NULL;
        if (n2) cs->filt = n2;
        if (!n1 || !n2) return FAIL(VXT_ERR_NOMEM, "out of memory for chunk %zu", ci);
        cs->cap = rsize;
    }
    uint8_t *stage = c->filter ? cs->filt : cs->raw;
    if (c->codec != VXT__CODEC_NONE)
        r = inflate_exact(R, payload, csize, stage, rsize, ci);
    else
        memcpy(stage, payload, rsize);
    if (r != VXT_OK) return r;
    if (c->codec == VXT__CODEC_QUADTREE || c->codec == VXT__CODEC_QT_OPACITY) {
        if (cs->qt_n != L->na) {
            vxt__qt_scratch_free(&cs->qt);
            memset(&cs->qt, 0, sizeof cs->qt);
            cs->qt_n = 0;
            if (vxt__qt_scratch_init(&cs->qt, L->na, R->a) != VXT_OK)
                return FAIL(VXT_ERR_NOMEM, "out of memory for quadtree decoding");
            cs->qt_n = L->na;
        }
        return decode_quadtree_chunk(R, t, cs->raw, rsize, c, ci, dst, row_cells, &cs->qt);
    }
    if (c->codec == VXT__CODEC_QUANT)
        return decode_quant_chunk(R, t, c, ci, cs, dst, row_cells, per_cell, rsize);
    if (c->filter) vxt__filter_decode(cs->filt, cs->raw, (size_t)c->nj * c->nk, per_cell, w);
    const uint8_t *q = cs->raw;
    for (uint32_t k = 0; k < c->nk; k++)
        for (uint32_t j = 0; j < c->nj; j++) {
            float *out = dst + ((size_t)k * row_cells + j) * per_cell;
            for (size_t s = 0; s < per_cell; s++, q += w) {
                float v;
                if (w == 2) {
                    v = vxt__f16_to_f32(vxt__rd16(q));
                } else {
                    uint32_t u = vxt__rd32(q);
                    memcpy(&v, &u, 4);
                }
                if (!(v >= 0) || !isfinite(v))
                    return FAIL(VXT_ERR_CORRUPT,
                                "level %u face %u cell (%u,%u) sample (%zu,%zu): %g is not a finite optical "
                                "depth >= 0",
                                c->level, c->face, c->j0 + j, c->k0 + k, s % L->na, s / L->na, (double)v);
                out[s] = v;
            }
        }
    return VXT_OK;
}

/* An index entry's codec, filter and raw size against its tile of `cells`
 * spatial samples. */
static vxt_result check_entry_codec(reader *R, const vxt_texture *t, const vxt__level *L, uint32_t ci,
                                    uint32_t codec, uint32_t filter, uint64_t rsize, uint64_t cells,
                                    size_t per_cell, uint64_t tile_raw_max) {
    size_t w = vxt__sample_size(t->type);
    uint64_t values = cells * per_cell, expect_raw = values * w;
    /* a quadtree stream's size varies; bound it by the most a tree can hold */
    uint64_t qt_max = 24 + cells * (40 + 11 * (uint64_t)per_cell);
    int qt = codec == VXT__CODEC_QUADTREE || codec == VXT__CODEC_QT_OPACITY,
        quant = codec == VXT__CODEC_QUANT;
    if (codec > VXT__CODEC_QUANT)
        return FAIL(
            VXT_ERR_UNSUPPORTED,
            "INDX[%u].codec = %u: expected 0 (none), 1 (zlib), 2 (quadtree), 3 (quadtree, opacity) or "
            "4 (quantized)",
            ci, codec);
    if (filter > VXT__FILTER_CELL_DELTA || ((qt || quant) && filter != VXT__FILTER_NONE))
        return FAIL(VXT_ERR_UNSUPPORTED, "INDX[%u].filter = %u: expected 0 or 1 (0 with codecs 2, 3 and 4)",
                    ci, filter);
    if ((qt || quant) && t->type != VXT_SAMPLE_F32)
        return FAIL(VXT_ERR_CORRUPT, "INDX[%u].codec = %u needs CHAN[0].sample_type 1 (f32)", ci, codec);
    if (qt && (t->param == VXT_PARAM_PAIRS || vxt__qt_levels(L->na) < 0))
        return FAIL(VXT_ERR_CORRUPT, "INDX[%u].codec = %u: quadtree tables need 2^L + 1 angles, not %u", ci,
                    codec, L->na);
    if (quant) {
        if (rsize != 24 + 2 * values && rsize != 24 + 4 * values)
            return FAIL(VXT_ERR_CORRUPT, "INDX[%u].raw_size = %llu: codec 4 needs 24 + %llu x 2 or x 4", ci,
                        (unsigned long long)rsize, (unsigned long long)values);
        return VXT_OK;
    }
    if (qt ? (rsize < 24 || rsize > qt_max) : (rsize != expect_raw || rsize > tile_raw_max))
        return FAIL(VXT_ERR_CORRUPT, "INDX[%u].raw_size = %llu: expected %s%llu", ci,
                    (unsigned long long)rsize, qt ? "24 .. " : "",
                    (unsigned long long)(qt ? qt_max : expect_raw));
    return VXT_OK;
}

/* Check every index entry against the grids, in the progressive order, before
 * any offset is trusted; fill t->chunks. */
static vxt_result check_index(reader *R, vxt_texture *t, const uint8_t *idx, uint32_t count,
                              uint64_t data_off, uint64_t data_end) {
    size_t w = vxt__sample_size(t->type);
    uint32_t tc = t->tile_cells;
    uint64_t expected = 0;
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++)
            expected += (uint64_t)t->lv[l].tiles[f][0] * t->lv[l].tiles[f][1];
    if (expected != count)
        return FAIL(VXT_ERR_CORRUPT,
                    "INDX.count = %u: the levels' sample grids and tile size need %llu chunks", count,
                    (unsigned long long)expected);
    /* count <= max_chunks, and the INDX block that holds the entries was read whole */
    t->chunks = vxt__calloc(R->a, count ? count : 1, sizeof *t->chunks);
    if (!t->chunks) return FAIL(VXT_ERR_NOMEM, "out of memory for the chunk index");
    t->chunk_count = count;
    uint64_t off = data_off;
    uint32_t ci = 0;
    for (int l = t->level_count - 1; l >= 0; l--) {
        const vxt__level *L = &t->lv[l];
        for (int f = 0; f < VXT_FACES; f++) {
            size_t per_cell = L->per_cell[f];
            uint64_t tile_raw_max;
            if (!vxt__mul_u64((uint64_t)tc * tc, (uint64_t)per_cell * w, &tile_raw_max))
                tile_raw_max = UINT64_MAX;
            uint32_t J = L->grid[f][0], K = L->grid[f][1];
            for (uint32_t k0 = 0; k0 < K; k0 += tc)
                for (uint32_t j0 = 0; j0 < J; j0 += tc, ci++) {
                    const uint8_t *e = idx + (size_t)ci * VXT__INDEX_ENTRY;
                    uint32_t nj = J - j0 < tc ? J - j0 : tc;
                    uint32_t nk = K - k0 < tc ? K - k0 : tc;
                    uint32_t want[6] = {(uint32_t)l, (uint32_t)f, j0, k0, nj, nk};
                    static const char *fn[6] = {"level", "face", "cell_j", "cell_k", "cells_j", "cells_k"};
                    for (int i = 0; i < 6; i++)
                        if (vxt__rd32(e + 4 * i) != want[i])
                            return FAIL(VXT_ERR_CORRUPT,
                                        "INDX[%u].%s = %u: expected %u (coarsest level first, then faces, "
                                        "then tiles)",
                                        ci, fn[i], vxt__rd32(e + 4 * i), want[i]);
                    uint32_t codec = vxt__rd32(e + 24), filter = vxt__rd32(e + 28);
                    uint64_t at = vxt__rd64(e + 32), csize = vxt__rd64(e + 40), rsize = vxt__rd64(e + 48);
                    uint32_t crc = vxt__rd32(e + 56);
                    vxt_result cr = check_entry_codec(R, t, L, ci, codec, filter, rsize, (uint64_t)nj * nk,
                                                      per_cell, tile_raw_max);
                    if (cr != VXT_OK) return cr;
                    if (at != off)
                        return FAIL(VXT_ERR_CORRUPT,
                                    "INDX[%u].offset = %llu: expected %llu (chunks are contiguous)", ci,
                                    (unsigned long long)at, (unsigned long long)off);
                    if (csize > R->opt.max_chunk_bytes || rsize > R->opt.max_chunk_bytes)
                        return FAIL(VXT_ERR_LIMIT,
                                    "INDX[%u]: chunk of %llu / %llu bytes exceeds max_chunk_bytes", ci,
                                    (unsigned long long)csize, (unsigned long long)rsize);
                    uint64_t decoded; /* what a lazy cache allocates for it */
                    if (!vxt__mul_u64((uint64_t)nj * nk, (uint64_t)per_cell * sizeof(float), &decoded) ||
                        decoded > R->opt.max_decoded_bytes)
                        return FAIL(VXT_ERR_LIMIT,
                                    "INDX[%u]: tile decodes to more than max_decoded_bytes %llu", ci,
                                    (unsigned long long)R->opt.max_decoded_bytes);
                    if (codec == VXT__CODEC_NONE && csize != rsize)
                        return FAIL(VXT_ERR_CORRUPT,
                                    "INDX[%u].stored_size = %llu: uncompressed needs raw_size", ci,
                                    (unsigned long long)csize);
                    if (data_end - off < VXT__CHUNK_LEADER || csize > data_end - off - VXT__CHUNK_LEADER)
                        return FAIL(VXT_ERR_CORRUPT, "INDX[%u].stored_size = %llu: runs past the data region",
                                    ci, (unsigned long long)csize);
                    t->chunks[ci] = (vxt_chunk_info){(uint32_t)l, (uint32_t)f, j0,  k0,    nj,    nk,
                                                     codec,       filter,      off, csize, rsize, crc};
                    off += VXT__CHUNK_LEADER + csize;
                }
        }
    }
    if (off != data_end)
        return FAIL(VXT_ERR_CORRUPT, "data region: %llu bytes after the last chunk",
                    (unsigned long long)(data_end - off));
    return VXT_OK;
}

vxt_result vxt__read_head(reader *R, vxt__head *hd) {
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
    if (req & ~(uint64_t)VXT__FEATURE_LINES_ONCE)
        return FAIL(VXT_ERR_UNSUPPORTED,
                    "header.required_features = 0x%llx: this library knows only bit 0 (lines stored once)",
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
    /* the blocks are read whole: bound them by what their limits allow */
    uint64_t most = 64 * 4096 + R->opt.max_meta_bytes + 8 + (uint64_t)R->opt.max_chunks * VXT__INDEX_ENTRY;
    if (bsize > most)
        return FAIL(VXT_ERR_LIMIT, "header.blocks_size = %llu exceeds what the block limits allow (%llu)",
                    (unsigned long long)bsize, (unsigned long long)most);
    hd->major = vxt__rd16(H);
    hd->minor = vxt__rd16(H + 2);
    hd->required = req;
    hd->data_offset = doff;
    hd->file_end = dend;
    return VXT_OK;
}

vxt_result vxt__read_blocks(reader *R, const vxt__head *hd, int lazy, vxt_texture **out) {
    *out = NULL;
    vxt_result r = VXT_OK;
    uint64_t boff = VXT__MAGIC_LEN + VXT__HEADER_SIZE, doff = hd->data_offset, dend = hd->file_end;
    vxt_texture *t;
    if (vxt__texture_new(R->opt.alloc, &t) != VXT_OK) return FAIL(VXT_ERR_NOMEM, "out of memory");
    t->format_major = hd->major;
    t->format_minor = hd->minor;
    t->lines_once = t->dont_care_held = (hd->required & VXT__FEATURE_LINES_ONCE) != 0;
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
    if (r == VXT_OK && (!seen_face || !seen_chan || !seen_indx))
        r = FAIL(VXT_ERR_CORRUPT, "blocks: FACE, CHAN and INDX are required");
    if (r == VXT_OK && !vxt__texture_prepare(t)) r = FAIL(VXT_ERR_CORRUPT, "TEXR: invalid level geometry");
    if (r == VXT_OK && !lazy) {
        /* Every size is known now: bound the tables before allocating them. */
        uint64_t total = 0;
        for (int l = 0; l < t->level_count && r == VXT_OK; l++)
            for (int f = 0; f < VXT_FACES && r == VXT_OK; f++) {
                uint64_t n;
                if (!vxt__mul_u64((uint64_t)t->lv[l].grid[f][0] * t->lv[l].grid[f][1],
                                  (uint64_t)t->lv[l].per_cell[f] * sizeof(float), &n) ||
                    !vxt__add_u64(total, n, &total) || total > R->opt.max_decoded_bytes)
                    r = FAIL(VXT_ERR_LIMIT,
                             "tables: level %d face %d brings the decoded size past max_decoded_bytes %llu",
                             l, f, (unsigned long long)R->opt.max_decoded_bytes);
            }
    }
    if (r == VXT_OK) r = check_index(R, t, idx + VXT__BLOCK_HEAD + 8, nchunks, doff, dend);
    if (r == VXT_OK && !lazy) r = vxt__texture_alloc_tables(t, R->diag);
    vxt__free(R->a, idx);
    if (r != VXT_OK) {
        vxt_texture_free(t);
        return r;
    }
    *out = t;
    return VXT_OK;
}

static vxt_result open_reader(reader *R, vxt_texture **out) {
    vxt__head hd;
    vxt_result r = vxt__read_head(R, &hd);
    if (r != VXT_OK) return r;
    if (hd.file_end > R->size)
        return FAIL(VXT_ERR_TRUNCATED, "header: file should have %llu bytes, input has %llu",
                    (unsigned long long)hd.file_end, (unsigned long long)R->size);
    if (hd.file_end < R->size)
        return FAIL(VXT_ERR_CORRUPT, "header: %llu bytes after the end of the data region",
                    (unsigned long long)(R->size - hd.file_end));
    int lazy = R->opt.lazy != 0;
    vxt_texture *t;
    if ((r = vxt__read_blocks(R, &hd, lazy, &t)) != VXT_OK) return r;
    if (lazy) {
        *out = t;
        return VXT_OK;
    }
    vxt__chunk_scratch cs;
    memset(&cs, 0, sizeof cs);
    uint8_t *buf = NULL;
    size_t cap = 0;
    for (size_t ci = 0; ci < t->chunk_count && r == VXT_OK; ci++) {
        const vxt_chunk_info *c = &t->chunks[ci];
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
        if ((r = rd(R, c->offset, buf, n, "chunk")) != VXT_OK) break;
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

vxt_result vxt__reader_init(reader *R, const vxt_open_options *opt, vxt_diag *diag) {
    memset(R, 0, sizeof *R);
    vxt_open_options_init(&R->opt);
    if (opt) {
        if (opt->struct_size < sizeof(size_t))
            return vxt__fail(diag, VXT_ERR_INVALID_ARG, "open options: struct_size not set");
        memcpy(&R->opt, opt, opt->struct_size < sizeof R->opt ? opt->struct_size : sizeof R->opt);
    }
    if (!R->opt.cache_bytes) R->opt.cache_bytes = (uint64_t)64 << 20;
    R->a = R->opt.alloc;
    R->diag = diag;
    if (diag) {
        diag->code = VXT_OK;
        diag->message[0] = 0;
    }
    return VXT_OK;
}

static vxt_result open_common(vxt_read_fn read, void *user, uint64_t size, const vxt_open_options *opt,
                              vxt_texture **out, vxt_diag *diag) {
    if (!out) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "out is NULL");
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
        (*out)->bytes_read = R.bytes_read;
    }
    return r;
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

static void release_mem(void *p, const vxt_allocator *a) {
    vxt__free(a, p);
}

/* A mapping that outlives the call: the source of a lazy texture. */
typedef struct map_src {
    mem_src m;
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
    if (!data && size) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "data is NULL");
    mem_src m = {data, size};
    if (!opt || opt->struct_size <= offsetof(vxt_open_options, lazy) || !opt->lazy)
        return open_common(mem_read, &m, size, opt, out, diag);
    /* lazy: the caller's buffer stays; our view of it must too */
    mem_src *held = vxt__malloc(opt->alloc, sizeof *held);
    if (!held) return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory");
    *held = m;
    vxt_result r = open_common(mem_read, held, size, opt, out, diag);
    if (r != VXT_OK)
        vxt__free(opt->alloc, held);
    else
        vxt__lazy_own(*out, held, release_mem);
    return r;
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
    if (!ms) return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory");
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
    vxt_result r = open_common(mem_read, &ms->m, size, opt, out, diag);
    if (r != VXT_OK)
        release_map(ms, opt->alloc);
    else
        vxt__lazy_own(*out, ms, release_map);
    return r;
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
    vxt_result r;
    if (opt && opt->struct_size > offsetof(vxt_open_options, lazy) && opt->lazy)
        r = open_file_mapped(path, fileno(f), (uint64_t)st.st_size, opt, out, &local);
    else
        r = open_common(file_read, f, (uint64_t)st.st_size, opt, out, &local);
    fclose(f);
    if (r != VXT_OK) prefix_path(diag, path, &local, r);
    return r;
}
