/* The light volume (format-spec 15): for one direction toward a light, the
 * transmittance from every node of a grid over the box to where a ray that
 * way leaves it.  A shadow ray from a point inside toward that light is then
 * one trilinear lookup: on the Disney cloud more accurate than a 4-voxel march
 * of its grid at a fraction of the cost (docs/benchmarks.md) -- the deep
 * shadow map's idea (Lokovic & Veach 2000) on a grid instead of per pixel. */
#ifndef VXT_LIGHT_H
#define VXT_LIGHT_H

#include "grid3.h"

#define VXT__LIGHT_HEAD     40 /* the lite payload before its zlib stream */
#define VXT__LIGHT_CODE_U16 1  /* encoding 1: T = code / 65535, rows delta-coded */
/* Directions this close (1 - cos) to the light's are the light's. */
#define VXT__LIGHT_PARALLEL 1e-9
/* T below this reads as this: tau at most about 11.8. */
#define VXT__LIGHT_T_MIN (0.5 / 65535)

typedef struct vxt__light {
    vxt__grid3 g;   /* the decoded transmittance */
    double dir[3];  /* unit, object space: the way shadow rays travel */
    uint16_t *code; /* a code a node, x fastest: what the file stores */
} vxt__light;

/* A light volume of n nodes over [lo, hi], its values and codes unset. */
vxt__light *vxt__light_new(const uint32_t n[3], const double lo[3], const double hi[3],
                           const vxt_allocator *a);
/* Its values from its codes. */
void vxt__light_decode(vxt__light *L);
/* The bake's light volume (opt->light_cells, light_dir, threads) onto t (bake/light_bake.c). */
vxt_result vxt__bake_light(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                           vxt_diag *diag);
/* tau toward the light from object point p (inside the box), from the
 * trilinear transmittance (format-spec 15.3). */
double vxt__light_tau(const vxt__light *L, const double p[3]);
/* The lite block's payload (format-spec 15.2) appended to b. */
void vxt__light_put(const vxt__light *L, vxt__buf *b);
/* A lite payload checked and decoded for the box [lo, hi]. */
vxt_result vxt__light_parse(const uint8_t *p, uint64_t len, const double lo[3], const double hi[3],
                            uint64_t max_bytes, const vxt_allocator *a, vxt__light **out, vxt_diag *diag);
void vxt__light_free(vxt__light *L, const vxt_allocator *a);

#endif
