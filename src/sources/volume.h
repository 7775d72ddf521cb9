/* Internal declarations of the voxel-grid source (volume.c, volume_io.c). */
#ifndef VXT_VOLUME_H
#define VXT_VOLUME_H

#include "internal.h"

struct vxt_volume {
    vxt_allocator alloc;
    const vxt_allocator *ap;
    uint32_t dims[3];
    double sp[3], org[3];
    vxt_filter filter;
    float *val;   /* density, x fastest */
    float *brick; /* max density of each brick of cells */
    uint32_t nb[3];
    uint32_t nz_lo[3], nz_hi[3]; /* index range of non-zero voxels */
    float vmax;
    double o2w[12]; /* object to world: the identity unless the file gave rotated axes */
    int has_o2w;
};
/* Give a volume the object-to-world map its file described (volume.c). */
void vxt__volume_set_transform(vxt_volume *v, const double m[12]);

size_t vxt__voxel_size(vxt_voxel_type ty);
/* Resolve options (defaults for what the caller left out) and check them. */
vxt_result vxt__volume_options(const vxt_volume_options *in, vxt_volume_options *o, vxt_diag *diag);
/* Check dims against the limits; *bytes is the voxel data size. */
vxt_result vxt__volume_check_dims(const uint32_t dims[3], vxt_voxel_type type, const vxt_volume_options *o,
                                  uint64_t *bytes, vxt_diag *diag);
/* Where a volume's samples are: a data file (or the file after an attached
 * header) from byte `offset`, raw or gzip, with NRRD's skips applied to the
 * (inflated) data; byte_skip -1 (raw): the data end the file. */
typedef struct vxt__data_part {
    const char *path, *header; /* the data file; the header that named it, or NULL (for messages) */
    uint64_t offset;
    int gz;
    long line_skip, byte_skip;
    int whole; /* nothing may follow the data */
} vxt__data_part;
/* Read exactly `want` bytes of a data part into dst (volume_io.c). */
vxt_result vxt__read_data(const vxt__data_part *p, uint8_t *dst, uint64_t want, vxt_diag *diag);
/* Build the brick grid and bounds once the voxels are in. */
vxt_result vxt__volume_finish(vxt_volume *v, vxt_diag *diag);

#endif
