/* A part of a bake (part.c: bake, write, read; part_merge.c: merge). */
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
};

/* The bake options a part records, in file order (format-spec 12). */
#define VXT__PART_OPTION_BYTES 100u
void vxt__part_put_options(uint8_t *p, const vxt_part *P);
/* A texture of the part's geometry, no tables: what the split, the bake and
 * the merge are computed from. */
vxt_result vxt__part_geometry(const vxt_part *P, vxt_texture **out, vxt_diag *diag);

#endif
