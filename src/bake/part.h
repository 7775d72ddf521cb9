/* A part of a bake (part.c: split, write, read; part_bake.c: bake; part_merge.c: merge). */
#ifndef VXT_PART_H
#define VXT_PART_H

#include "internal.h"
#include "profile.h"

struct vxt_part {
    vxt_allocator alloc;
    const vxt_allocator *ap;
    uint64_t fingerprint;
    uint32_t index, count;
    uint64_t cell_begin, cell_end, cell_count, value_count;
    vxt_bake_options opt; /* the fields a part records (part_options) */
    double box_min[3], box_max[3];
    int exact;
    int has_transform;
    double transform[12];
    size_t meta_count, meta_cap;
    char **meta_key, **meta_val;
    float *values;
    vxt__profile *profiles; /* one per value, or NULL: a bake without profiles */
    double profile_error;
    /* a light volume (opt.light_cells > 0; version 3): its lite-block bytes, the
     * same in every part of a bake, and with opt.radiance the part's lines' S
     * toward the pair's face f (rad[0]) and toward g (rad[1]), in the values' order */
    uint8_t *light_bytes;
    size_t light_len;
    float *rad[2];
    /* with emission (format-spec 12, version 3, radiance 1): the part's lines'
     * emission toward f and g, and what the texture records of it */
    int emission; /* 0 none, 1 white, 2 coloured (emis_color recorded) */
    float *emis[2];
    double emis_scale;
    char emis_name[64];
    double emis_color[3];
};

/* Copy between a part's per-value array (elem bytes a value, in the values'
 * order) and level-0 tables laid out as t's (to_tables: into the tables):
 * within a face the part's cells are one run (part_cells.c). */
void vxt__part_runs(const vxt_texture *t, const vxt_part *P, void *const tab[VXT_FACES], void *vals,
                    size_t elem, int to_tables);

/* `count` arrays of the part's value count, one after another, as f32 in a
 * zlib stream after its u64 length and before its CRC-32, appended to b. */
vxt_result vxt__part_put_floats(const vxt_part *P, const float *const *arrays, int count, vxt__buf *b);

/* The inverse: `count` arrays of the part's value count into out[] (owned by
 * the part) from the zn zlib bytes at z, whose length and CRC the caller
 * checked; every value finite in [0, hi].  VXT_ERR_CORRUPT for a count the
 * bytes cannot hold (before allocating) or a value out of range,
 * VXT_ERR_INFLATE, VXT_ERR_NOMEM. */
vxt_result vxt__part_get_floats(vxt_part *P, const uint8_t *z, uint64_t zn, int count, float hi, float **out);

/* ---- a part's light volume and radiance (part_lit.c; format-spec 12, version 3) ---- */
#define VXT__PART_LIT_BYTES  96u /* the light and radiance options a part records */
#define VXT__PART_EMIS_BYTES 76u /* with emission: its scale, name (64 bytes) and their CRC */
#define VXT__PART_EMIS_COLOR 24u /* coloured emission: its colour too, before the CRC */
void vxt__part_put_lit(uint8_t *p, const vxt_part *P);
/* The light volume of the part's geometry texture t and its cells' radiance, into P. */
vxt_result vxt__part_bake_lit(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt, vxt_part *P,
                              vxt_diag *diag);
/* The section after the values, appended to b. */
vxt_result vxt__part_lit_bytes(const vxt_part *P, vxt__buf *b);
/* The section: n bytes at p to the end of the file, every field checked. */
vxt_result vxt__part_lit_read(const uint8_t *p, size_t n, vxt_part *P, const char *path, vxt_diag *diag);
/* What differs between two parts' light and radiance, or NULL. */
const char *vxt__part_lit_differs(const vxt_part *a, const vxt_part *b);
/* The merged texture's light volume and radiance tables from a checked set. */
vxt_result vxt__part_lit_place(vxt_texture *t, const vxt_part *const *parts, size_t n, vxt_diag *diag);

#define VXT__PART_MAX_COUNT 65536u
/* A zeroed part using allocator a (NULL: the C library's), or NULL. */
vxt_part *vxt__part_new(const vxt_allocator *a);
/* The first level-0 cell of part `index` of `count` (count past the last: the cell count). */
uint64_t vxt__part_split_point(const vxt_texture *t, uint32_t index, uint32_t count);

/* The bake options a part records, in file order (format-spec 12). */
#define VXT__PART_OPTION_BYTES 100u
void vxt__part_put_options(uint8_t *p, const vxt_part *P);
/* A texture of the part's geometry, no tables: what the split, the bake and
 * the merge are computed from. */
vxt_result vxt__part_geometry(const vxt_part *P, vxt_texture **out, vxt_diag *diag);

#endif
