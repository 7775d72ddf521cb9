/* The .vxt decoder's front: magic, header, blocks and the chunk index
 * (format-spec sections 2-5), checked before anything they declare is trusted. */
#include "kind.h"
#include "light.h"
#include "profile.h"
#include "radiance.h"
#include "reader.h"
#include "sketch.h"

#include <math.h>
#include <stdio.h>
#include <zlib.h>

#define rd vxt__reader_read

/* What the walk over the blocks found (the index blocks are kept until checked). */
typedef struct block_walk {
    int texr, face, chan, meta, indx, end, dens, lite;
    uint8_t *radi; /* the radi block (format-spec 16), parsed once the level geometry is known */
    uint64_t radi_len;
    uint8_t *emis; /* the emis block (format-spec 16.4), parsed after radi */
    uint64_t emis_len;
    uint8_t *idx; /* the INDX block, kept for vxt__check_index */
    uint32_t nchunks;
    uint8_t *prof; /* the prof block (format-spec 13), kept for vxt__check_profiles */
    uint32_t nprof;
    double prof_error;
} block_walk;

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
    FAIL_IF(len < VXT__TEXR_SIZE, VXT_ERR_CORRUPT, "TEXR block: length %llu, expected at least %d",
            (unsigned long long)len, VXT__TEXR_SIZE);
    uint32_t param = vxt__rd32(p), na = vxt__rd32(p + 4), nb = vxt__rd32(p + 8);
    uint32_t faces = vxt__rd32(p + 12), levels = vxt__rd32(p + 16), tc = vxt__rd32(p + 20);
    uint32_t interp = vxt__rd32(p + 24), layout = vxt__rd32(p + 28), hasx = vxt__rd32(p + 80);
    FAIL_IF(!vxt__param_known(param), VXT_ERR_UNSUPPORTED,
            "TEXR.param = %u: expected 0 (hemi-oct), 1 (paper) or 2 (face pairs)", param);
    char why[160];
    FAIL_IF(vxt__kind_for((vxt_param)param)->rules->check_texr(na, nb, layout, why, sizeof why),
            VXT_ERR_CORRUPT, "%s", why);
    FAIL_IF(na > R->opt.max_angles || nb > R->opt.max_angles, VXT_ERR_LIMIT,
            "TEXR.angles = %u x %u exceeds max_angles %u", na, nb, R->opt.max_angles);
    FAIL_IF(na != nb, VXT_ERR_UNSUPPORTED, "TEXR.angles = %u x %u: v1 needs a square grid", na, nb);
    FAIL_IF(faces != 6, VXT_ERR_CORRUPT, "TEXR.face_count = %u: expected 6", faces);
    FAIL_IF(levels < 1 || levels > VXT__MAX_LEVELS, VXT_ERR_UNSUPPORTED,
            "TEXR.level_count = %u: expected 1 .. %d", levels, VXT__MAX_LEVELS);
    FAIL_IF(tc < 1 || tc > 65536, VXT_ERR_CORRUPT, "TEXR.tile_cells = %u: expected 1 .. 65536", tc);
    FAIL_IF(interp > 1, VXT_ERR_UNSUPPORTED,
            "TEXR.interpolation = %u: expected 0 (bilinear) or 1 (Catmull-Rom)", interp);
    FAIL_IF(layout > 1, VXT_ERR_UNSUPPORTED, "TEXR.layout = %u: expected 0 (nodes) or 1 (centres)", layout);
    FAIL_IF(hasx > 1, VXT_ERR_CORRUPT, "TEXR.has_transform = %u: expected 0 or 1", hasx);
    rdf64s(p + 32, t->lo, 3);
    rdf64s(p + 56, t->hi, 3);
    FAIL_IF(!finite_all(t->lo, 3) || !finite_all(t->hi, 3), VXT_ERR_CORRUPT, "TEXR.box: not finite");
    for (int i = 0; i < 3; i++)
        FAIL_IF(!(t->lo[i] < t->hi[i]), VXT_ERR_CORRUPT, "TEXR.box: min %g >= max %g on axis %d", t->lo[i],
                t->hi[i], i);
    rdf64s(p + 88, t->o2w, 12);
    rdf64s(p + 184, t->w2o, 12);
    FAIL_IF(!finite_all(t->o2w, 12) || !finite_all(t->w2o, 12), VXT_ERR_CORRUPT,
            "TEXR.object_to_world / world_to_object: not finite");
    double inv[12];
    FAIL_IF(!vxt__affine_invert(t->o2w, inv), VXT_ERR_CORRUPT, "TEXR.object_to_world: not invertible");
    for (int i = 0; i < 12; i++)
        FAIL_IF(!near(inv[i], t->w2o[i], 1 + fabs(inv[i])), VXT_ERR_CORRUPT,
                "TEXR.world_to_object[%d] = %g: not the inverse (%g)", i, t->w2o[i], inv[i]);
    static const double id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    FAIL_IF(!hasx && (memcmp(t->o2w, id, sizeof id) || memcmp(t->w2o, id, sizeof id)), VXT_ERR_CORRUPT,
            "TEXR.has_transform = 0 but the matrices are not identity");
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
    FAIL_IF(len != (uint64_t)VXT_FACES * VXT__FACE_REC, VXT_ERR_CORRUPT,
            "FACE block: length %llu, expected %d", (unsigned long long)len, VXT_FACES * VXT__FACE_REC);
    vxt_face_info canon[VXT_FACES];
    vxt__face_frames(t->lo, t->hi, canon);
    double scale = 0;
    for (int i = 0; i < 3; i++)
        scale += fabs(t->lo[i]) + fabs(t->hi[i]);
    for (int f = 0; f < VXT_FACES; f++) {
        const uint8_t *q = p + (size_t)f * VXT__FACE_REC;
        vxt_face_info *F = &t->faces[f];
        FAIL_IF(vxt__rd32(q) != (uint32_t)f, VXT_ERR_CORRUPT, "FACE[%d].face_id = %u: expected %d", f,
                vxt__rd32(q), f);
        F->grid[0] = vxt__rd32(q + 4);
        F->grid[1] = vxt__rd32(q + 8);
        for (int e = 0; e < 2; e++) {
            uint32_t least = t->layout == VXT_LAYOUT_NODES ? 2 : 1;
            FAIL_IF(F->grid[e] < least, VXT_ERR_CORRUPT, "FACE[%d].grid[%d] = %u: expected at least %u", f, e,
                    F->grid[e], least);
            FAIL_IF(F->grid[e] > R->opt.max_cells_per_axis, VXT_ERR_LIMIT,
                    "FACE[%d].grid[%d] = %u exceeds max_cells_per_axis %u", f, e, F->grid[e],
                    R->opt.max_cells_per_axis);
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
                FAIL_IF(!isfinite(v[at]) || !near(v[at], c[at], 1 + scale), VXT_ERR_CORRUPT,
                        "FACE[%d].%s[%d] = %g: expected %g (the canonical frame of the box)", f, names[n], i,
                        v[at], c[at]);
        memcpy(F->S, v, 3 * sizeof(double));
        memcpy(F->Up, v + 3, 3 * sizeof(double));
        memcpy(F->N, v + 6, 3 * sizeof(double));
        memcpy(F->origin, v + 9, 3 * sizeof(double));
        memcpy(F->extent, v + 12, 2 * sizeof(double));
        memcpy(F->T, v + 14, 12 * sizeof(double));
        memcpy(F->Tinv, v + 26, 12 * sizeof(double));
        FAIL_IF(!(F->extent[0] > 0) || !(F->extent[1] > 0), VXT_ERR_CORRUPT, "FACE[%d].extent: not positive",
                f);
    }
    const vxt__kind_rules *K = vxt__kind_of(t)->rules;
    char why[160];
    FAIL_IF(K->check_faces && K->check_faces(t, why, sizeof why), VXT_ERR_CORRUPT, "%s", why);
    return VXT_OK;
}

static vxt_result parse_chan(reader *R, vxt_texture *t, const uint8_t *p, uint64_t len) {
    FAIL_IF(len < 4 || vxt__rd32(p) != 1, VXT_ERR_UNSUPPORTED,
            "CHAN.count = %u: v1 reads exactly 1 channel (tau)", len >= 4 ? vxt__rd32(p) : 0);
    FAIL_IF(len != 4 + VXT__CHAN_REC, VXT_ERR_CORRUPT, "CHAN block: length %llu, expected %d",
            (unsigned long long)len, 4 + VXT__CHAN_REC);
    FAIL_IF(!memchr(p + 4, 0, 16), VXT_ERR_CORRUPT, "CHAN[0].name: not NUL-terminated");
    uint32_t sem = vxt__rd32(p + 20), ty = vxt__rd32(p + 24);
    FAIL_IF(sem != 1, VXT_ERR_UNSUPPORTED, "CHAN[0].semantic = %u: expected 1 (optical depth)", sem);
    FAIL_IF(ty != VXT_SAMPLE_F32 && ty != VXT_SAMPLE_F16, VXT_ERR_UNSUPPORTED,
            "CHAN[0].sample_type = %u: expected 1 (f32) or 2 (f16)", ty);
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
    FAIL_IF(len < 4, VXT_ERR_CORRUPT, "meta block: length %llu < 4", (unsigned long long)len);
    uint32_t count = vxt__rd32(p);
    uint64_t at = 4;
    const char *prev = NULL;
    for (uint32_t i = 0; i < count; i++) {
        const char *kv[2];
        for (int w = 0; w < 2; w++) {
            FAIL_IF(len - at < 4, VXT_ERR_CORRUPT, "meta[%u]: entry runs past the block", i);
            uint32_t n = vxt__rd32(p + at);
            at += 4;
            FAIL_IF(n < 1 || n > len - at, VXT_ERR_CORRUPT, "meta[%u].%s length %u: runs past the block", i,
                    w ? "value" : "key", n);
            const uint8_t *s = p + at;
            FAIL_IF(s[n - 1] != 0 || memchr(s, 0, n - 1) || !valid_utf8(s, n - 1), VXT_ERR_CORRUPT,
                    "meta[%u].%s: not NUL-terminated UTF-8", i, w ? "value" : "key");
            kv[w] = (const char *)s;
            at += n;
        }
        FAIL_IF(!kv[0][0], VXT_ERR_CORRUPT, "meta[%u].key: empty", i);
        FAIL_IF(prev && strcmp(prev, kv[0]) >= 0, VXT_ERR_CORRUPT,
                "meta[%u].key '%s': keys must be sorted and unique", i, kv[0]);
        prev = kv[0];
        FAIL_IF(vxt_texture_set_meta(t, kv[0], kv[1]) != VXT_OK, VXT_ERR_NOMEM, "out of memory for metadata");
    }
    FAIL_IF(at != len, VXT_ERR_CORRUPT, "meta block: %llu bytes after the last entry",
            (unsigned long long)(len - at));
    return VXT_OK;
}

/* After the table chunks: the data region ends, or the depth profiles follow
 * (optional feature bit 1 and a prof block, both or neither). */
static vxt_result check_data_tail(reader *R, vxt_texture *t, const vxt__head *hd, const block_walk *w,
                                  uint64_t off) {
    int bit = (hd->optional & VXT__FEATURE_PROFILES) != 0;
    FAIL_IF(bit != (w->prof != NULL), VXT_ERR_CORRUPT,
            "header.optional_features bit 1 (depth profiles) is %s but the file has %s prof block",
            bit ? "set" : "clear", w->prof ? "a" : "no");
    if (!w->prof) {
        FAIL_IF(off != hd->file_end, VXT_ERR_CORRUPT, "data region: %llu bytes after the last chunk",
                (unsigned long long)(hd->file_end - off));
        return VXT_OK;
    }
    FAIL_IF(!vxt__kind_of(t)->partial, VXT_ERR_CORRUPT,
            "prof: depth profiles belong to face-pair tables (param 2), not param %d", (int)t->param);
    VXT__FORWARD(vxt__check_profiles(R, t, w->prof + VXT__BLOCK_HEAD + 24, w->nprof, off, hd->file_end));
    t->profiles = 1;
    t->profile_error = w->prof_error;
    return VXT_OK;
}

vxt_result vxt__read_head(reader *R, vxt__head *hd) {
    uint8_t h[VXT__MAGIC_LEN + VXT__HEADER_SIZE];
    FAIL_IF(R->size < VXT__MAGIC_LEN, VXT_ERR_TRUNCATED,
            "magic: input has %llu bytes, a .vxt file starts with 12", (unsigned long long)R->size);
    VXT__FORWARD(rd(R, 0, h, VXT__MAGIC_LEN, "magic"));
    if (memcmp(h, vxt__magic, VXT__MAGIC_LEN)) {
        FAIL_IF(!memcmp(h, vxt__magic, 5) && h[5] != '1' && h[6] == 0xBB, VXT_ERR_VERSION,
                "magic: container major version '%c', this library reads 1", h[5]);
        FAIL_IF(!memcmp(h, vxt__magic, 7), VXT_ERR_MAGIC,
                "magic: line-ending bytes changed (damaged by a text-mode transfer?)");
        return FAIL(VXT_ERR_MAGIC, "magic: bytes 0-11 are not \\xABVXT 1\\xBB\\r\\n\\x1A\\n\\0");
    }
    VXT__FORWARD(rd(R, VXT__MAGIC_LEN, h + VXT__MAGIC_LEN, VXT__HEADER_SIZE, "header"));
    const uint8_t *H = h + VXT__MAGIC_LEN;
    uint32_t hsize = vxt__rd32(H + 4);
    FAIL_IF(hsize != VXT__HEADER_SIZE, VXT_ERR_CORRUPT, "header.header_size = %u: expected %d", hsize,
            VXT__HEADER_SIZE);
    uint32_t hcrc = (uint32_t)crc32(0L, h, VXT__MAGIC_LEN + VXT__HEADER_SIZE - 4);
    FAIL_IF(CRC_BAD(hcrc, vxt__rd32(H + 60)), VXT_ERR_CRC, "header: CRC-32 %08x, stored %08x", hcrc,
            vxt__rd32(H + 60));
    FAIL_IF(vxt__rd16(H) != VXT_FORMAT_MAJOR, VXT_ERR_VERSION,
            "header.version_major = %u: this library reads 1", vxt__rd16(H));
    uint64_t req = vxt__rd64(H + 8);
    FAIL_IF(req & ~(uint64_t)VXT__FEATURE_LINES_ONCE, VXT_ERR_UNSUPPORTED,
            "header.required_features = 0x%llx: this library knows only bit 0 (lines stored once)",
            (unsigned long long)req);
    uint64_t boff = vxt__rd64(H + 24), bsize = vxt__rd64(H + 32), doff = vxt__rd64(H + 40),
             dsize = vxt__rd64(H + 48), dend;
    FAIL_IF(boff != VXT__MAGIC_LEN + VXT__HEADER_SIZE, VXT_ERR_CORRUPT,
            "header.blocks_offset = %llu: expected %d", (unsigned long long)boff,
            VXT__MAGIC_LEN + VXT__HEADER_SIZE);
    FAIL_IF(!vxt__add_u64(boff, bsize, &dend) || doff != dend, VXT_ERR_CORRUPT,
            "header.data_offset = %llu: expected blocks_offset + blocks_size", (unsigned long long)doff);
    FAIL_IF(!vxt__add_u64(doff, dsize, &dend), VXT_ERR_CORRUPT, "header.data_size = %llu: overflows",
            (unsigned long long)dsize);
    /* the blocks are read whole: bound them by what their limits allow */
    uint64_t most = 64 * 4096 + R->opt.max_meta_bytes + 32 +
                    2 * (uint64_t)R->opt.max_chunks * VXT__INDEX_ENTRY + 2 * R->opt.max_chunk_bytes;
    FAIL_IF(bsize > most, VXT_ERR_LIMIT,
            "header.blocks_size = %llu exceeds what the block limits allow (%llu)", (unsigned long long)bsize,
            (unsigned long long)most);
    hd->major = vxt__rd16(H);
    hd->minor = vxt__rd16(H + 2);
    hd->required = req;
    hd->optional = vxt__rd64(H + 16); /* unknown bits are ignored (format-spec 2.2) */
    hd->data_offset = doff;
    hd->file_end = dend;
    return VXT_OK;
}

/* What the walk over the blocks has seen so far. */

static int known_block(uint32_t type) {
    return type == VXT__FOURCC('T', 'E', 'X', 'R') || type == VXT__FOURCC('F', 'A', 'C', 'E') ||
           type == VXT__FOURCC('C', 'H', 'A', 'N') || type == VXT__FOURCC('m', 'e', 't', 'a') ||
           type == VXT__FOURCC('I', 'N', 'D', 'X') || type == VXT__FOURCC('E', 'N', 'D', ' ') ||
           type == VXT__FOURCC('p', 'r', 'o', 'f') || type == VXT__FOURCC('d', 'e', 'n', 's') ||
           type == VXT__FOURCC('l', 'i', 't', 'e') || type == VXT__FOURCC('r', 'a', 'd', 'i') ||
           type == VXT__FOURCC('e', 'm', 'i', 's');
}

/* An unknown ancillary block: skipped, but only once its CRC shows the type
 * itself was not damaged into something unknown. */
static vxt_result skip_ancillary(reader *R, uint64_t at, const uint8_t *bh, uint64_t len, int bi,
                                 const char *tn) {
    uint8_t piece[4096];
    uint32_t crc = (uint32_t)crc32(0L, bh, VXT__BLOCK_HEAD);
    uint64_t left = len, pos = at + VXT__BLOCK_HEAD;
    vxt_result r = VXT_OK;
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
    return r;
}

/* A known block whole, within its limit and with its CRC checked. */
static vxt_result read_known(reader *R, uint64_t at, uint32_t type, uint64_t len, const char *tn,
                             uint8_t **out) {
    int is_meta = type == VXT__FOURCC('m', 'e', 't', 'a'),
        is_indx = type == VXT__FOURCC('I', 'N', 'D', 'X') || type == VXT__FOURCC('p', 'r', 'o', 'f'),
        is_grid = type == VXT__FOURCC('d', 'e', 'n', 's') || type == VXT__FOURCC('l', 'i', 't', 'e'),
        is_radi = type == VXT__FOURCC('r', 'a', 'd', 'i') || type == VXT__FOURCC('e', 'm', 'i', 's');
    uint64_t cap = is_meta   ? R->opt.max_meta_bytes
                   : is_indx ? 24 + (uint64_t)R->opt.max_chunks * VXT__INDEX_ENTRY
                   : is_grid ? R->opt.max_chunk_bytes
                   : is_radi ? R->opt.max_decoded_bytes
                             : 4096;
    FAIL_IF(len > cap, VXT_ERR_LIMIT, "block '%s': length %llu exceeds the limit %llu (%s)", tn,
            (unsigned long long)len, (unsigned long long)cap,
            is_meta   ? "max_meta_bytes"
            : is_indx ? "max_chunks"
            : is_grid ? "max_chunk_bytes"
            : is_radi ? "max_decoded_bytes"
                      : "fixed-size block");
    uint8_t *payload = vxt__malloc(R->a, VXT__BLOCK_HEAD + (size_t)len + 4);
    *out = payload;
    FAIL_IF(!payload, VXT_ERR_NOMEM, "out of memory for block '%s'", tn);
    VXT__FORWARD(rd(R, at, payload, VXT__BLOCK_HEAD + (size_t)len + 4, "block"));
    uint32_t crc = (uint32_t)crc32(0L, payload, (uInt)(VXT__BLOCK_HEAD + len));
    FAIL_IF(CRC_BAD(crc, vxt__rd32(payload + VXT__BLOCK_HEAD + len)), VXT_ERR_CRC,
            "block '%s' at offset %llu: CRC-32 %08x, stored %08x", tn, (unsigned long long)at, crc,
            vxt__rd32(payload + VXT__BLOCK_HEAD + len));
    return VXT_OK;
}

/* INDX: its count and entry size against its length and the limit; keeps it. */
static vxt_result take_index(reader *R, block_walk *w, uint8_t **payload, uint64_t len) {
    const uint8_t *p = *payload + VXT__BLOCK_HEAD;
    FAIL_IF(w->indx++ || !w->face || !w->chan, VXT_ERR_CORRUPT,
            "block INDX: must follow FACE and CHAN, once");
    FAIL_IF(len < 8 || vxt__rd32(p + 4) != VXT__INDEX_ENTRY || (len - 8) / VXT__INDEX_ENTRY != vxt__rd32(p) ||
                (len - 8) % VXT__INDEX_ENTRY,
            VXT_ERR_CORRUPT, "INDX: count/entry_size do not match its length %llu", (unsigned long long)len);
    FAIL_IF(vxt__rd32(p) > R->opt.max_chunks, VXT_ERR_LIMIT, "INDX.count = %u exceeds max_chunks %u",
            vxt__rd32(p), R->opt.max_chunks);
    w->nchunks = vxt__rd32(p);
    w->idx = *payload;
    *payload = NULL;
    return VXT_OK;
}

/* prof: after INDX, once; its count and entry size against its length, and
 * the knot layout this reader decodes. */
static vxt_result take_profiles(reader *R, block_walk *w, uint8_t **payload, uint64_t len) {
    const uint8_t *p = *payload + VXT__BLOCK_HEAD;
    FAIL_IF(w->prof || !w->indx, VXT_ERR_CORRUPT, "block prof: must follow INDX, once");
    FAIL_IF(len < 24 || vxt__rd32(p + 4) != VXT__INDEX_ENTRY ||
                (len - 24) / VXT__INDEX_ENTRY != vxt__rd32(p) || (len - 24) % VXT__INDEX_ENTRY,
            VXT_ERR_CORRUPT, "prof: count/entry_size do not match its length %llu", (unsigned long long)len);
    FAIL_IF(vxt__rd32(p + 8) != VXT__PROFILE_KNOTS || vxt__rd32(p + 12) != VXT__PROFILE_GRID,
            VXT_ERR_UNSUPPORTED, "prof: %u knots on a grid of %u: this reader decodes %d on %d",
            vxt__rd32(p + 8), vxt__rd32(p + 12), VXT__PROFILE_KNOTS, VXT__PROFILE_GRID);
    double eps = vxt__rdf64(p + 16);
    FAIL_IF(!(eps >= 0) || !isfinite(eps), VXT_ERR_CORRUPT, "prof.error = %g: expected a finite tau >= 0",
            eps);
    w->prof_error = eps;
    w->nprof = vxt__rd32(p);
    w->prof = *payload;
    *payload = NULL;
    return VXT_OK;
}

/* One known block's payload, in the order section 2.3 requires. */
static vxt_result parse_known(reader *R, vxt_texture *t, block_walk *w, uint32_t type, uint8_t **payload,
                              uint64_t len, uint64_t end_at, uint64_t doff, const char *tn) {
    const uint8_t *p = *payload + VXT__BLOCK_HEAD;
    FAIL_IF(type != VXT__FOURCC('T', 'E', 'X', 'R') && !w->texr, VXT_ERR_CORRUPT,
            "block '%s': TEXR must come first", tn);
    switch (type) {
    case VXT__FOURCC('T', 'E', 'X', 'R'):
        return w->texr++ ? FAIL(VXT_ERR_CORRUPT, "block TEXR: appears twice") : parse_texr(R, t, p, len);
    case VXT__FOURCC('F', 'A', 'C', 'E'):
        return w->face++ ? FAIL(VXT_ERR_CORRUPT, "block FACE: appears twice") : parse_face(R, t, p, len);
    case VXT__FOURCC('C', 'H', 'A', 'N'):
        return w->chan++ ? FAIL(VXT_ERR_CORRUPT, "block CHAN: appears twice") : parse_chan(R, t, p, len);
    case VXT__FOURCC('m', 'e', 't', 'a'):
        return w->meta++ ? FAIL(VXT_ERR_CORRUPT, "block meta: appears twice") : parse_meta(R, t, p, len);
    case VXT__FOURCC('I', 'N', 'D', 'X'): return take_index(R, w, payload, len);
    case VXT__FOURCC('p', 'r', 'o', 'f'): return take_profiles(R, w, payload, len);
    case VXT__FOURCC('d', 'e', 'n', 's'):
        FAIL_IF(w->dens++ || !w->indx, VXT_ERR_CORRUPT, "block dens: must follow INDX, once");
        return vxt__sketch_parse(p, len, t->lo, t->hi, R->opt.max_decoded_bytes, R->a, &t->sketch, R->diag);
    case VXT__FOURCC('l', 'i', 't', 'e'):
        FAIL_IF(w->lite++ || !w->indx, VXT_ERR_CORRUPT, "block lite: must follow INDX, once");
        return vxt__light_parse(p, len, t->lo, t->hi, R->opt.max_decoded_bytes, R->a, &t->light, R->diag);
    case VXT__FOURCC('r', 'a', 'd', 'i'):
        FAIL_IF(w->radi || !w->lite, VXT_ERR_CORRUPT, "block radi: must follow lite (its light), once");
        w->radi = *payload;
        w->radi_len = len;
        *payload = NULL;
        return VXT_OK;
    case VXT__FOURCC('e', 'm', 'i', 's'):
        FAIL_IF(w->emis || !w->radi, VXT_ERR_CORRUPT, "block emis: must follow radi (its radiance), once");
        w->emis = *payload;
        w->emis_len = len;
        *payload = NULL;
        return VXT_OK;
    default: /* END */
        w->end = 1;
        FAIL_IF(len != 0, VXT_ERR_CORRUPT, "block END: length %llu, expected 0", (unsigned long long)len);
        FAIL_IF(!w->indx, VXT_ERR_CORRUPT, "block END: no INDX block before it");
        FAIL_IF(end_at != doff, VXT_ERR_CORRUPT, "block END: ends at %llu, data_offset is %llu",
                (unsigned long long)end_at, (unsigned long long)doff);
        return VXT_OK;
    }
}

/* Walk the blocks from offset 76 to END. */
static vxt_result walk_blocks(reader *R, vxt_texture *t, uint64_t doff, block_walk *w) {
    uint64_t at = VXT__MAGIC_LEN + VXT__HEADER_SIZE;
    vxt_result r = VXT_OK;
    for (int bi = 0; r == VXT_OK && !w->end; bi++) {
        uint8_t bh[VXT__BLOCK_HEAD];
        FAIL_IF(doff - at < VXT__BLOCK_HEAD + 4, VXT_ERR_CORRUPT,
                "blocks: no END block before data_offset %llu", (unsigned long long)doff);
        VXT__FORWARD(rd(R, at, bh, sizeof bh, "block header"));
        uint32_t type = vxt__rd32(bh);
        uint64_t len = vxt__rd64(bh + 8);
        char tn[5];
        for (int i = 0; i < 4; i++)
            tn[i] = (bh[i] >= 32 && bh[i] < 127) ? (char)bh[i] : '?';
        tn[4] = 0;
        FAIL_IF(len > doff - at - VXT__BLOCK_HEAD - 4, VXT_ERR_CORRUPT,
                "block %d '%s' at offset %llu: length %llu runs past data_offset", bi, tn,
                (unsigned long long)at, (unsigned long long)len);
        if (!known_block(type)) {
            FAIL_IF(bh[0] >= 'A' && bh[0] <= 'Z', VXT_ERR_UNSUPPORTED,
                    "block %d '%s': unknown critical block", bi, tn);
            r = skip_ancillary(R, at, bh, len, bi, tn);
        } else {
            uint8_t *payload = NULL;
            r = read_known(R, at, type, len, tn, &payload);
            if (r == VXT_OK)
                r = parse_known(R, t, w, type, &payload, len, at + VXT__BLOCK_HEAD + len + 4, doff, tn);
            vxt__free(R->a, payload);
        }
        at += VXT__BLOCK_HEAD + len + 4;
    }
    if (r == VXT_OK && (!w->face || !w->chan || !w->indx))
        r = FAIL(VXT_ERR_CORRUPT, "blocks: FACE, CHAN and INDX are required");
    return r;
}

/* Every size is known now: bound the tables before allocating them. */
static vxt_result bound_tables(reader *R, const vxt_texture *t) {
    uint64_t total = 0;
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            uint64_t n;
            FAIL_IF(!vxt__mul_u64((uint64_t)t->lv[l].grid[f][0] * t->lv[l].grid[f][1],
                                  (uint64_t)t->lv[l].per_cell[f] * sizeof(float), &n) ||
                        !vxt__add_u64(total, n, &total) || total > R->opt.max_decoded_bytes,
                    VXT_ERR_LIMIT,
                    "tables: level %d face %d brings the decoded size past max_decoded_bytes %llu", l, f,
                    (unsigned long long)R->opt.max_decoded_bytes);
        }
    return VXT_OK;
}

vxt_result vxt__read_blocks(reader *R, const vxt__head *hd, int lazy, vxt_texture **out) {
    *out = NULL;
    vxt_texture *t;
    FAIL_IF(vxt__texture_new(R->opt.alloc, &t) != VXT_OK, VXT_ERR_NOMEM, "out of memory");
    t->format_major = hd->major;
    t->format_minor = hd->minor;
    t->lines_once = t->dont_care_held = (hd->required & VXT__FEATURE_LINES_ONCE) != 0;
    t->oblique_exits = (hd->optional & VXT__FEATURE_OBLIQUE_EXITS) != 0;
    block_walk w;
    memset(&w, 0, sizeof w);
    vxt_result r = walk_blocks(R, t, hd->data_offset, &w);
    if (r == VXT_OK && ((hd->optional & VXT__FEATURE_SKETCH) != 0) != (t->sketch != NULL))
        r = FAIL(VXT_ERR_CORRUPT,
                 "header.optional_features bit 2 (density sketch) is %s but the file has %s dens block",
                 t->sketch ? "clear" : "set", t->sketch ? "a" : "no");
    if (r == VXT_OK && ((hd->optional & VXT__FEATURE_LIGHT) != 0) != (t->light != NULL))
        r = FAIL(VXT_ERR_CORRUPT,
                 "header.optional_features bit 3 (light volume) is %s but the file has %s lite block",
                 t->light ? "clear" : "set", t->light ? "a" : "no");
    if (r == VXT_OK && ((hd->optional & VXT__FEATURE_RADIANCE) != 0) != (w.radi != NULL))
        r = FAIL(VXT_ERR_CORRUPT,
                 "header.optional_features bit 4 (radiance tables) is %s but the file has %s radi block",
                 w.radi ? "clear" : "set", w.radi ? "a" : "no");
    if (r == VXT_OK && ((hd->optional & VXT__FEATURE_EMISSION) != 0) != (w.emis != NULL))
        r = FAIL(VXT_ERR_CORRUPT,
                 "header.optional_features bit 5 (emission tables) is %s but the file has %s emis block",
                 w.emis ? "clear" : "set", w.emis ? "an" : "no");
    if (r == VXT_OK && !vxt__texture_prepare(t)) r = FAIL(VXT_ERR_CORRUPT, "TEXR: invalid level geometry");
    if (r == VXT_OK && w.radi)
        r = vxt__radiance_parse(t, w.radi + VXT__BLOCK_HEAD, w.radi_len, R->opt.max_decoded_bytes, R->diag);
    if (r == VXT_OK && w.emis)
        r = vxt__emission_parse(t, w.emis + VXT__BLOCK_HEAD, w.emis_len, R->opt.max_decoded_bytes, R->diag);
    if (r == VXT_OK && !lazy) r = bound_tables(R, t);
    uint64_t end = 0;
    if (r == VXT_OK)
        r = vxt__check_index(R, t, w.idx + VXT__BLOCK_HEAD + 8, w.nchunks, hd->data_offset, hd->file_end,
                             &end);
    if (r == VXT_OK) r = check_data_tail(R, t, hd, &w, end);
    if (r == VXT_OK && !lazy) r = vxt__texture_alloc_tables(t, R->diag);
    if (r == VXT_OK && t->profiles && !lazy && !R->opt.skip_profiles) r = vxt__profiles_alloc(t, R->diag);
    if (r == VXT_OK && t->profiles && lazy && !R->opt.skip_profiles) t->prof_lazy = 1;
    vxt__free(R->a, w.idx);
    vxt__free(R->a, w.prof);
    vxt__free(R->a, w.radi);
    vxt__free(R->a, w.emis);
    if (r != VXT_OK) {
        vxt_texture_free(t);
        return r;
    }
    *out = t;
    return VXT_OK;
}
