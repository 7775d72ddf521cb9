/* Internal: procedural clouds, fBm of gradient noise in an ellipsoid (noise.c). */
#ifndef VXT_NOISE_H
#define VXT_NOISE_H

#include "internal.h"

typedef struct vxt__noise_cloud {
    double c[3], r[3], density;
    int octaves;
    uint8_t perm[512];
} vxt__noise_cloud;

void vxt__noise_init(vxt__noise_cloud *n, const double c[3], const double r[3], double density, int octaves,
                     uint64_t seed);
double vxt__noise_density(const vxt__noise_cloud *n, const double p[3]);
/* Its line integral over [t0, t1] (|d| = 1), converged numerically. */
double vxt__noise_integrate(const vxt__noise_cloud *n, const double o[3], const double d[3], double t0,
                            double t1);

#endif
