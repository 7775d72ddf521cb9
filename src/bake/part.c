/* A part of a bake and its file (format-spec section 12): the split into
 * shares of level-0 cells, writing and reading; part_bake.c bakes a share,
 * part_merge.c rebuilds from the parts the texture vxt_bake would have made. */
#include "part.h"
#include "kind.h"
#include "profile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#define PART_VERSION      1u
#define PART_VERSION_PROF 2u   /* the same, and the depth profiles after the values */
#define PART_VERSION_LIT  3u   /* the same, and the light volume (and radiance) after the values */
#define PART_FIXED_BYTES  260u /* the header up to the metadata */
#define PART_MAX_HEADER   (1u << 20)
static const uint8_t PART_MAGIC[8] = {0x89, 'V', 'X', 'T', 'P', 0x0d, 0x0a, 0x1a};

/* ---- the options a part records, in file order ---- */
void vxt__part_put_options(uint8_t *p, const vxt_part *P) {
    const vxt_bake_options *o = &P->opt;
    int32_t v[11] = {o->cells,
                     o->angles,
                     (int32_t)o->param,
                     (int32_t)o->layout,
                     (int32_t)o->type,
                     (int32_t)o->interp,
                     o->tile_cells,
                     o->levels,
                     o->lines_once != 0,
                     (int32_t)o->error_metric,
                     P->exact};
    for (int i = 0; i < 11; i++)
        vxt__wr32(p + 4 * i, (uint32_t)v[i]);
    vxt__wrf64(p + 44, o->max_error);
    for (int i = 0; i < 3; i++) {
        vxt__wrf64(p + 52 + 8 * i, P->box_min[i]);
        vxt__wrf64(p + 76 + 8 * i, P->box_max[i]);
    }
}

static void get_options(const uint8_t *p, vxt_part *P) {
    vxt_bake_options *o = &P->opt;
    vxt_bake_options_init(o);
    int32_t v[11];
    for (int i = 0; i < 11; i++)
        v[i] = (int32_t)vxt__rd32(p + 4 * i);
    o->cells = v[0], o->angles = v[1], o->param = (vxt_param)v[2], o->layout = (vxt_layout)v[3];
    o->type = (vxt_sample_type)v[4], o->interp = (vxt_interp)v[5], o->tile_cells = v[6], o->levels = v[7];
    o->lines_once = v[8], o->error_metric = (vxt_error_metric)v[9];
    P->exact = v[10] != 0;
    o->max_error = vxt__rdf64(p + 44);
    for (int i = 0; i < 3; i++) {
        P->box_min[i] = vxt__rdf64(p + 52 + 8 * i);
        P->box_max[i] = vxt__rdf64(p + 76 + 8 * i);
    }
}

/* ---- the split ---- */
/* Cells [*begin, *end) of part `index`: the first cell at or past its share
 * of the values, so parts hold equal value counts up to one cell. */
uint64_t vxt__part_split_point(const vxt_texture *t, uint32_t index, uint32_t count) {
    uint64_t cells = vxt__cell_count(t), total = vxt__cell_values_before(t, cells);
    if (index >= count) return cells;
    uint64_t target = (total / count) * index + (total % count) * index / count;
    uint64_t lo = 0, hi = cells; /* the smallest c with values_before(c) >= target */
    while (lo < hi) {
        uint64_t mid = lo + (hi - lo) / 2;
        if (vxt__cell_values_before(t, mid) >= target)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* A texture of the part's geometry, no tables: what the split, the bake and
 * the merge are computed from. */
vxt_result vxt__part_geometry(const vxt_part *P, vxt_texture **out, vxt_diag *diag) {
    vxt_source box;
    memset(&box, 0, sizeof box);
    memcpy(box.box_min, P->box_min, sizeof box.box_min);
    memcpy(box.box_max, P->box_max, sizeof box.box_max);
    vxt_texture *t = NULL;
    VXT__FAIL_IF(vxt__texture_new(P->ap, &t) != VXT_OK, diag, VXT_ERR_NOMEM, "out of memory");
    vxt_result r = vxt__bake_geometry(t, &box, &P->opt, diag);
    if (r != VXT_OK) {
        vxt_texture_free(t);
        return r;
    }
    *out = t;
    return VXT_OK;
}

vxt_part *vxt__part_new(const vxt_allocator *a) {
    vxt_part *p = vxt__calloc(a, 1, sizeof *p);
    if (!p) return NULL;
    if (a) {
        p->alloc = *a;
        p->ap = &p->alloc;
    }
    return p;
}

void vxt_part_free(vxt_part *p) {
    if (!p) return;
    for (size_t i = 0; i < p->meta_count; i++) {
        vxt__free(p->ap, p->meta_key[i]);
        vxt__free(p->ap, p->meta_val[i]);
    }
    vxt__free(p->ap, p->meta_key);
    vxt__free(p->ap, p->meta_val);
    vxt__free(p->ap, p->values);
    vxt__free(p->ap, p->profiles);
    vxt__free(p->ap, p->light_bytes);
    vxt__free(p->ap, p->rad[0]);
    vxt__free(p->ap, p->rad[1]);
    vxt__free(p->ap, p->emis[0]);
    vxt__free(p->ap, p->emis[1]);
    vxt_allocator a = p->alloc;
    vxt__free(p->ap ? &a : NULL, p);
}

vxt_result vxt_part_set_meta(vxt_part *p, const char *key, const char *value) {
    if (!p || !key || !value || strlen(key) > 4096 || strlen(value) > 65536) return VXT_ERR_INVALID_ARG;
    if (p->meta_count == p->meta_cap) {
        size_t cap = p->meta_cap ? 2 * p->meta_cap : 8;
        char **k = vxt__realloc(p->ap, p->meta_key, cap * sizeof *k);
        if (!k) return VXT_ERR_NOMEM;
        p->meta_key = k;
        char **v = vxt__realloc(p->ap, p->meta_val, cap * sizeof *v);
        if (!v) return VXT_ERR_NOMEM;
        p->meta_val = v;
        p->meta_cap = cap;
    }
    char *k = vxt__strdup(p->ap, key), *v = vxt__strdup(p->ap, value);
    if (!k || !v) {
        vxt__free(p->ap, k);
        vxt__free(p->ap, v);
        return VXT_ERR_NOMEM;
    }
    p->meta_key[p->meta_count] = k;
    p->meta_val[p->meta_count++] = v;
    return VXT_OK;
}

vxt_result vxt_part_set_transform(vxt_part *p, const double m[12]) {
    double inv[12];
    if (!p || !m || !vxt__affine_invert(m, inv)) return VXT_ERR_INVALID_ARG;
    memcpy(p->transform, m, sizeof p->transform);
    p->has_transform = 1;
    return VXT_OK;
}

vxt_result vxt_part_get_info(const vxt_part *p, vxt_part_info *out) {
    if (!out) return VXT_ERR_INVALID_ARG;
    vxt_part_info o;
    memset(&o, 0, sizeof o);
    if (p) {
        o.index = p->index;
        o.count = p->count;
        o.fingerprint = p->fingerprint;
        o.cell_begin = p->cell_begin;
        o.cell_end = p->cell_end;
        o.cell_count = p->cell_count;
        o.value_count = p->value_count;
    }
    if (!vxt__put_sized(out, &o, sizeof o, VXT__SIZE_1_0(vxt_part_info, value_count)))
        return VXT_ERR_INVALID_ARG;
    return p ? VXT_OK : VXT_ERR_INVALID_ARG;
}

/* ---- the part file ---- */
static vxt_result header_bytes(const vxt_part *P, vxt__buf *b) {
    uint8_t *h = vxt__buf_grow(b, PART_FIXED_BYTES);
    if (!h) return VXT_ERR_NOMEM;
    memcpy(h, PART_MAGIC, 8);
    vxt__wr32(h + 8, P->light_bytes ? PART_VERSION_LIT : P->profiles ? PART_VERSION_PROF : PART_VERSION);
    vxt__wr64(h + 16, P->fingerprint);
    vxt__wr32(h + 24, P->index);
    vxt__wr32(h + 28, P->count);
    vxt__wr64(h + 32, P->cell_begin);
    vxt__wr64(h + 40, P->cell_end);
    vxt__wr64(h + 48, P->value_count);
    vxt__part_put_options(h + 56, P);
    vxt__wr32(h + 156, (uint32_t)P->has_transform);
    for (int i = 0; i < 12; i++)
        vxt__wrf64(h + 160 + 8 * i, P->transform[i]);
    vxt__wr32(h + 256, (uint32_t)P->meta_count);
    for (size_t i = 0; i < P->meta_count; i++) {
        const char *s[2] = {P->meta_key[i], P->meta_val[i]};
        for (int k = 0; k < 2; k++) {
            uint32_t n = (uint32_t)strlen(s[k]);
            uint8_t *q = vxt__buf_grow(b, 4 + (size_t)n);
            if (!q) return VXT_ERR_NOMEM;
            vxt__wr32(q, n);
            memcpy(q + 4, s[k], n);
        }
    }
    uint8_t *c = vxt__buf_grow(b, 4);
    if (!c) return VXT_ERR_NOMEM;
    vxt__wr32(b->p + 12, (uint32_t)b->len);
    vxt__wr32(b->p + b->len - 4, (uint32_t)crc32(0, b->p, (uInt)(b->len - 4)));
    return b->len > PART_MAX_HEADER ? VXT_ERR_LIMIT : VXT_OK;
}

/* The values as little-endian float32, zlib-compressed, after their length
 * and before their CRC-32. */
static vxt_result payload_bytes(const vxt_part *P, vxt__buf *b) {
    const float *one[1] = {P->values};
    return vxt__part_put_floats(P, one, 1, b);
}

static vxt_result write_buf(void *user, vxt_write_fn write, void *sink, vxt_diag *diag) {
    const vxt__buf *b = user;
    (void)diag;
    return write(sink, b->p, b->len) == 0 ? VXT_OK : VXT_ERR_IO;
}

vxt_result vxt_part_write_file(const vxt_part *p, const char *path, vxt_diag *diag) {
    VXT__FAIL_IF(!p || !path, diag, VXT_ERR_INVALID_ARG, "NULL argument");
    vxt__buf b = {NULL, 0, 0, p->ap, 0};
    vxt_result r = header_bytes(p, &b);
    if (r == VXT_OK) r = payload_bytes(p, &b);
    if (r == VXT_OK && p->profiles)
        r = vxt__part_profiles_bytes(p->profiles, p->value_count, p->profile_error, &b, p->ap);
    if (r == VXT_OK && p->light_bytes) r = vxt__part_lit_bytes(p, &b);
    if (r != VXT_OK) {
        vxt__free(p->ap, b.p);
        return vxt__fail(diag, r, "%s: %s", path,
                         r == VXT_ERR_LIMIT ? "metadata over 1 MiB" : "out of memory");
    }
    r = vxt__write_atomic(path, p->ap, write_buf, &b, diag);
    vxt__free(p->ap, b.p);
    return r;
}

/* ---- reading a part file: every field checked before it is used ---- */
typedef struct part_reader {
    const char *path;
    const uint8_t *p;
    size_t n, at;
    uint32_t version;
} part_reader;

static int take_string(part_reader *R, size_t end, const vxt_part *P, char **out) {
    *out = NULL;
    if (R->at + 4 > end) return 0;
    uint32_t len = vxt__rd32(R->p + R->at);
    if (len > end - R->at - 4 || len > 65536) return 0;
    *out = vxt__malloc(P->ap, (size_t)len + 1);
    if (!*out) return 0;
    memcpy(*out, R->p + R->at + 4, len);
    (*out)[len] = 0;
    R->at += 4 + (size_t)len;
    return memchr(R->p + R->at - len, 0, len) == NULL;
}

static vxt_result read_meta(part_reader *R, size_t end, vxt_part *P, uint32_t count, vxt_diag *diag) {
    for (uint32_t i = 0; i < count; i++) {
        char *k = NULL, *v = NULL;
        int ok = take_string(R, end, P, &k) && take_string(R, end, P, &v);
        vxt_result r = ok ? vxt_part_set_meta(P, k, v) : VXT_ERR_CORRUPT;
        vxt__free(P->ap, k);
        vxt__free(P->ap, v);
        VXT__FAIL_IF(r != VXT_OK, diag, r == VXT_ERR_NOMEM ? r : VXT_ERR_CORRUPT,
                     "%s: metadata entry %u of %u runs past the header or holds a NUL", R->path, i, count);
    }
    VXT__FAIL_IF(R->at != end, diag, VXT_ERR_CORRUPT, "%s: %zu bytes in the header past its metadata",
                 R->path, end - R->at);
    return VXT_OK;
}

static vxt_result read_header(part_reader *R, vxt_part *P, size_t *hb_out, vxt_diag *diag) {
    const uint8_t *h = R->p;
    VXT__FAIL_IF(R->n < PART_FIXED_BYTES + 16, diag, VXT_ERR_TRUNCATED,
                 "%s: %zu bytes, too short for a part file (at least %u)", R->path, R->n,
                 PART_FIXED_BYTES + 16);
    VXT__FAIL_IF(memcmp(h, PART_MAGIC, 8) != 0, diag, VXT_ERR_MAGIC, "%s: not a vxt part file (magic)",
                 R->path);
    R->version = vxt__rd32(h + 8);
    VXT__FAIL_IF(R->version < PART_VERSION || R->version > PART_VERSION_LIT, diag, VXT_ERR_VERSION,
                 "%s: part file version %u (this library reads 1, 2 and 3)", R->path, R->version);
    uint32_t hb = vxt__rd32(h + 12);
    VXT__FAIL_IF(hb < PART_FIXED_BYTES + 4 || hb > PART_MAX_HEADER || hb > R->n - 12, diag, VXT_ERR_CORRUPT,
                 "%s: header_bytes %u: expected %u .. %zu", R->path, hb, PART_FIXED_BYTES + 4,
                 R->n - 12 < PART_MAX_HEADER ? R->n - 12 : (size_t)PART_MAX_HEADER);
    uint32_t crc = (uint32_t)crc32(0, h, hb - 4), stored = vxt__rd32(h + hb - 4);
    VXT__FAIL_IF(VXT__CRC_BAD(crc, stored), diag, VXT_ERR_CRC, "%s: header CRC-32 %08x, stored %08x", R->path,
                 crc, stored);
    P->fingerprint = vxt__rd64(h + 16);
    P->index = vxt__rd32(h + 24);
    P->count = vxt__rd32(h + 28);
    P->cell_begin = vxt__rd64(h + 32);
    P->cell_end = vxt__rd64(h + 40);
    P->value_count = vxt__rd64(h + 48);
    get_options(h + 56, P);
    uint32_t has_t = vxt__rd32(h + 156), meta = vxt__rd32(h + 256);
    for (int i = 0; i < 12; i++)
        P->transform[i] = vxt__rdf64(h + 160 + 8 * i);
    VXT__FAIL_IF(P->count < 1 || P->count > VXT__PART_MAX_COUNT || P->index >= P->count, diag,
                 VXT_ERR_CORRUPT, "%s: part %u of %u: expected index < count <= %u", R->path, P->index,
                 P->count, VXT__PART_MAX_COUNT);
    double inv[12];
    VXT__FAIL_IF(has_t > 1 || (has_t && !vxt__affine_invert(P->transform, inv)), diag, VXT_ERR_CORRUPT,
                 "%s: transform flag %u (expected 0, or 1 with an invertible map)", R->path, has_t);
    P->has_transform = (int)has_t;
    R->at = PART_FIXED_BYTES;
    *hb_out = hb;
    return read_meta(R, hb - 4, P, meta, diag);
}

static double zero_density(void *user, const double p[3]) {
    (void)user, (void)p;
    return 0;
}

/* The options make a bake this library would run, of at most 2^44 values, and
 * the header's range is the split's for its index. */
static vxt_result check_geometry(const part_reader *R, vxt_part *P, vxt_diag *diag) {
    vxt_source box;
    memset(&box, 0, sizeof box);
    box.density = zero_density;
    memcpy(box.box_min, P->box_min, sizeof box.box_min);
    memcpy(box.box_max, P->box_max, sizeof box.box_max);
    vxt_bake_options o;
    vxt_diag d;
    VXT__FAIL_IF(vxt__bake_options_take(&box, &P->opt, &o, &d) != VXT_OK || P->opt.auto_resolution, diag,
                 VXT_ERR_CORRUPT, "%s: bake options: %s", R->path, d.message);
    double c[3] = {P->opt.cells, P->opt.cells, P->opt.cells}, values, cost;
    vxt__kind_for(P->opt.param)->rules->estimate(c, &P->opt, P->opt.angles, &values, &cost);
    VXT__FAIL_IF(values > 17592186044416.0, diag, VXT_ERR_LIMIT,
                 "%s: a bake of %d cells: more than 2^44 values", R->path, P->opt.cells);
    vxt_texture *t = NULL;
    VXT__FORWARD(vxt__part_geometry(P, &t, diag));
    uint64_t b = vxt__part_split_point(t, P->index, P->count),
             e = vxt__part_split_point(t, P->index + 1, P->count);
    uint64_t nv = vxt__cell_values_before(t, e) - vxt__cell_values_before(t, b);
    P->cell_count = vxt__cell_count(t);
    vxt_texture_free(t);
    VXT__FAIL_IF(
        b != P->cell_begin || e != P->cell_end || nv != P->value_count, diag, VXT_ERR_CORRUPT,
        "%s: part %u of %u holds cells %llu .. %llu (%llu values); the split gives %llu .. %llu (%llu)",
        R->path, P->index, P->count, (unsigned long long)P->cell_begin, (unsigned long long)P->cell_end,
        (unsigned long long)P->value_count, (unsigned long long)b, (unsigned long long)e,
        (unsigned long long)nv);
    return VXT_OK;
}

/* Version 2: the profile block after the values, to the end of the file. */
static vxt_result read_profiles(const part_reader *R, vxt_part *P, size_t at, vxt_diag *diag) {
    VXT__FAIL_IF(!vxt__kind_for(P->opt.param)->bake_profiles, diag, VXT_ERR_CORRUPT,
                 "%s: depth profiles in a part of %s tables (only face pairs store them)", R->path,
                 vxt_param_name(P->opt.param));
    VXT__FORWARD(vxt__part_profiles_read(R->p + at, R->n - at, P->value_count, P->ap, &P->profiles,
                                         &P->profile_error, R->path, diag));
    P->opt.profiles = 1;
    P->opt.profile_error = P->profile_error;
    return VXT_OK;
}

static vxt_result read_values(const part_reader *R, vxt_part *P, size_t hb, vxt_diag *diag) {
    uint64_t zn = vxt__rd64(R->p + hb), room = R->n - hb - 12; /* what the values may take */
    VXT__FAIL_IF(R->version == PART_VERSION ? zn != room : zn >= room, diag,
                 zn > room ? VXT_ERR_TRUNCATED : VXT_ERR_CORRUPT,
                 "%s: values: %llu compressed bytes declared, %llu in the file%s", R->path,
                 (unsigned long long)zn, (unsigned long long)room,
                 R->version == PART_VERSION ? "" : " before the profiles");
    const uint8_t *z = R->p + hb + 8;
    uint32_t crc = (uint32_t)crc32(0, z, (uInt)zn), stored = vxt__rd32(z + zn);
    VXT__FAIL_IF(VXT__CRC_BAD(crc, stored), diag, VXT_ERR_CRC, "%s: values CRC-32 %08x, stored %08x", R->path,
                 crc, stored);
    vxt_result r = vxt__part_get_floats(P, z, zn, 1, INFINITY, &P->values);
    VXT__FAIL_IF(r != VXT_OK, diag, r, "%s: values: %s (%llu values, %llu compressed bytes)", R->path,
                 r == VXT_ERR_INFLATE ? "the zlib stream is malformed or of the wrong length"
                 : r == VXT_ERR_NOMEM
                     ? "out of memory"
                     : "a value is negative or not finite, or more values than the bytes can hold",
                 (unsigned long long)P->value_count, (unsigned long long)zn);
    size_t after = hb + 12 + (size_t)zn;
    if (R->version == PART_VERSION_LIT)
        return vxt__part_lit_read(R->p + after, R->n - after, P, R->path, diag);
    return R->version == PART_VERSION ? VXT_OK : read_profiles(R, P, after, diag);
}

static vxt_result read_bytes(const char *name, const void *data, size_t size, const vxt_allocator *alloc,
                             vxt_part **out, vxt_diag *diag) {
    vxt_part *P = vxt__part_new(alloc);
    VXT__FAIL_IF(!P, diag, VXT_ERR_NOMEM, "%s: out of memory", name);
    part_reader R = {name, data, size, 0, 0};
    size_t hb = 0;
    vxt_result r = read_header(&R, P, &hb, diag);
    if (r == VXT_OK) r = check_geometry(&R, P, diag);
    if (r == VXT_OK) r = read_values(&R, P, hb, diag);
    if (r != VXT_OK) {
        vxt_part_free(P);
        return r;
    }
    *out = P;
    return VXT_OK;
}

vxt_result vxt_part_read_memory(const void *data, size_t size, const vxt_allocator *alloc, vxt_part **out,
                                vxt_diag *diag) {
    VXT__FAIL_IF(!out || (!data && size), diag, VXT_ERR_INVALID_ARG, "NULL argument");
    *out = NULL;
    return read_bytes("part", data, size, alloc, out, diag);
}

vxt_result vxt_part_read_file(const char *path, const vxt_allocator *alloc, vxt_part **out, vxt_diag *diag) {
    VXT__FAIL_IF(!path || !out, diag, VXT_ERR_INVALID_ARG, "NULL argument");
    *out = NULL;
    FILE *f = NULL;
    uint64_t size = 0;
    VXT__FORWARD(vxt__open_regular(path, &f, &size, diag));
    uint8_t *data = size < SIZE_MAX ? vxt__malloc(alloc, size ? (size_t)size : 1) : NULL;
    vxt_result r = data ? VXT_OK : vxt__fail(diag, VXT_ERR_NOMEM, "%s: out of memory", path);
    if (r == VXT_OK && fread(data, 1, (size_t)size, f) != size)
        r = vxt__fail(diag, VXT_ERR_IO, "%s: read failed", path);
    fclose(f);
    if (r == VXT_OK) r = read_bytes(path, data, (size_t)size, alloc, out, diag);
    vxt__free(alloc, data);
    return r;
}

/* ---- merge ---- */
