/* Internal declarations shared by the library's translation units. */
#ifndef VXT_INTERNAL_H
#define VXT_INTERNAL_H

#include "vxt.h"

#include <stdarg.h>
#include <stdint.h>
#include <string.h>

#define VXT_FACES 6

/* ---- allocation (alloc.c) ---- */
void *vxt__malloc(const vxt_allocator *a, size_t n);
void *vxt__calloc(const vxt_allocator *a, size_t count, size_t size);
void *vxt__realloc(const vxt_allocator *a, void *p, size_t n);
void vxt__free(const vxt_allocator *a, void *p);
char *vxt__strdup(const vxt_allocator *a, const char *s);

/* ---- growable byte buffer (alloc.c); `failed` sticks after an allocation failure ---- */
typedef struct vxt__buf {
    uint8_t *p;
    size_t len, cap;
    const vxt_allocator *a;
    int failed;
} vxt__buf;
/* Append n zero bytes; returns where they start, or NULL. */
uint8_t *vxt__buf_grow(vxt__buf *b, size_t n);
/* Append n bytes; 0 on success. */
int vxt__buf_put(vxt__buf *b, const void *p, size_t n);

/* ---- diagnostics (alloc.c) ---- */
vxt_result vxt__fail(vxt_diag *d, vxt_result code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* ---- checked arithmetic: return 0 on overflow ---- */
static inline int vxt__mul_u64(uint64_t a, uint64_t b, uint64_t *out) {
    if (a != 0 && b > UINT64_MAX / a) return 0;
    *out = a * b;
    return 1;
}
static inline int vxt__add_u64(uint64_t a, uint64_t b, uint64_t *out) {
    if (b > UINT64_MAX - a) return 0;
    *out = a + b;
    return 1;
}

/* ---- little-endian access ---- */
static inline uint16_t vxt__rd16(const uint8_t *p) {
    return (uint16_t)(p[0] | (p[1] << 8));
}
static inline uint32_t vxt__rd32(const uint8_t *p) {
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static inline uint64_t vxt__rd64(const uint8_t *p) {
    return (uint64_t)vxt__rd32(p) | ((uint64_t)vxt__rd32(p + 4) << 32);
}
static inline double vxt__rdf64(const uint8_t *p) {
    uint64_t u = vxt__rd64(p);
    double d;
    memcpy(&d, &u, 8);
    return d;
}
static inline void vxt__wr16(uint8_t *p, uint16_t v) {
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}
static inline void vxt__wr32(uint8_t *p, uint32_t v) {
    for (int i = 0; i < 4; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}
static inline void vxt__wr64(uint8_t *p, uint64_t v) {
    for (int i = 0; i < 8; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}
static inline void vxt__wrf64(uint8_t *p, double d) {
    uint64_t u;
    memcpy(&u, &d, 8);
    vxt__wr64(p, u);
}

/* ---- binary16 (half.c) ---- */
uint16_t vxt__f32_to_f16(float f);
float vxt__f16_to_f32(uint16_t h);

/* ---- geometry (faces.c) ---- */
/* Canonical frames of the six faces of box [lo, hi] (face 2a: min side of
 * axis a, N = +e_a; face 2a+1: max side, N = -e_a). */
void vxt__face_frames(const double lo[3], const double hi[3], vxt_face_info faces[6]);
/* Distance from p (inside or on the box) along d to the box exit. */
double vxt__exit_distance(const double lo[3], const double hi[3], const double p[3], const double d[3]);
/* Clip o + t d (any d) to the box: returns 0 if the line misses, else the
 * parameter interval [*t0, *t1]. */
int vxt__clip_box(const double lo[3], const double hi[3], const double o[3], const double d[3], double *t0,
                  double *t1);
/* Invert a 3x4 affine map; returns 0 if singular or not finite. */
int vxt__affine_invert(const double m[12], double out[12]);

/* ---- the texture ---- */
struct vxt_texture {
    vxt_allocator alloc;
    const vxt_allocator *ap; /* &alloc or NULL for the C library */
    vxt_param param;
    vxt_layout layout;
    vxt_sample_type type;
    uint32_t na, nb; /* direction samples along a (fastest) and b */
    /* fractional sample index along a face axis = u * pos_scale + pos_bias */
    double pos_scale[VXT_FACES][2], pos_bias;
    uint32_t tile_cells;
    double lo[3], hi[3];
    double o2w[12], w2o[12];
    int has_transform;
    int format_major, format_minor;
    vxt_face_info faces[VXT_FACES];
    float *tab[VXT_FACES]; /* [k][j][b][a] */
    double max_error;      /* > 0: the writer uses quadtree chunks within this bound */
    vxt_error_metric error_metric;
    vxt_chunk_info *chunks; /* the index of the file this texture was read from */
    size_t chunk_count;
    size_t meta_count, meta_cap;
    char **meta_key, **meta_val;
};

vxt_result vxt__texture_new(const vxt_allocator *a, vxt_texture **out);
/* Derive the lookup constants once the faces and layout are set. */
void vxt__texture_prepare(vxt_texture *t);
/* Allocate the tables for the faces' current sample grids. */
vxt_result vxt__texture_alloc_tables(vxt_texture *t, vxt_diag *diag);
static inline uint64_t vxt__face_values(const vxt_texture *t, int f) {
    return (uint64_t)t->faces[f].grid[0] * t->faces[f].grid[1] * t->na * t->nb;
}
static inline size_t vxt__sample_size(vxt_sample_type ty) {
    return ty == VXT_SAMPLE_F16 ? 2 : 4;
}

/* ---- container constants (container_read.c / container_write.c) ---- */
#define VXT__MAGIC_LEN 12
extern const uint8_t vxt__magic[VXT__MAGIC_LEN];
#define VXT__HEADER_SIZE       64
#define VXT__BLOCK_HEAD        16
#define VXT__TEXR_SIZE         280
#define VXT__FACE_REC          320
#define VXT__CHAN_REC          24
#define VXT__INDEX_ENTRY       64
#define VXT__CHUNK_LEADER      32
#define VXT__CODEC_NONE        0
#define VXT__CODEC_ZLIB        1
#define VXT__CODEC_QUADTREE    2
#define VXT__FILTER_NONE       0
#define VXT__FILTER_CELL_DELTA 1
#define VXT__FOURCC(a, b, c, d)                                                                              \
    ((uint32_t)(a) | ((uint32_t)(b) << 8) | ((uint32_t)(c) << 16) | ((uint32_t)(d) << 24))

/* Tile geometry: tiles of `tc` cells, k-major then j, per face. */
static inline uint32_t vxt__tiles_along(uint32_t cells, uint32_t tc) {
    return (cells + tc - 1) / tc;
}

/* The cell-delta filter on `count` words of `w` bytes arranged as `cells`
 * runs of `per_cell` words (filter.c). */
void vxt__filter_encode(const uint8_t *in, uint8_t *out, size_t cells, size_t per_cell, size_t w);
void vxt__filter_decode(const uint8_t *in, uint8_t *out, size_t cells, size_t per_cell, size_t w);

#endif
