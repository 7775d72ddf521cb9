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
};

size_t vxt__voxel_size(vxt_voxel_type ty);
/* Resolve options (defaults for what the caller left out) and check them. */
vxt_result vxt__volume_options(const vxt_volume_options *in, vxt_volume_options *o, vxt_diag *diag);
/* Check dims against the limits; *bytes is the voxel data size. */
vxt_result vxt__volume_check_dims(const uint32_t dims[3], vxt_voxel_type type, const vxt_volume_options *o,
                                  uint64_t *bytes, vxt_diag *diag);
/* Build the brick grid and bounds once the voxels are in. */
vxt_result vxt__volume_finish(vxt_volume *v, vxt_diag *diag);

#endif
