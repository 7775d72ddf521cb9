/* Marches written as a renderer would write them, for the peer benchmark
 * (bench/peer.c): no callback per sample, the trilinear sampler inlined,
 * positions advanced incrementally, empty space skipped where the peer would.
 * Both march the field vxt_volume_density gives (trilinear between voxel
 * centres, zero outside), at midpoint samples ceil(len / step) to a chord. */
#ifndef VXT_BENCH_MARCH_H
#define VXT_BENCH_MARCH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A dense float32 grid and its 8^3-cell brick occupancy (a brick is empty
 * when its 9^3 corner voxels are all zero: no sample inside it is nonzero). */
typedef struct march_dense {
    uint32_t n[3], nb[3];
    double org[3], sp[3]; /* voxel i at org + i * sp */
    float *v;             /* n[0] * n[1] * n[2], x fastest */
    uint8_t *empty;       /* nb[0] * nb[1] * nb[2] */
} march_dense;

/* Takes the values (n[0] n[1] n[2] floats, x fastest) and builds the bricks;
 * 0 when out of memory or the grid is under 2 voxels an axis. */
int march_dense_init(march_dense *g, const uint32_t n[3], const double org[3], const double sp[3], float *v);
void march_dense_free(march_dense *g);
size_t march_dense_bytes(const march_dense *g);
/* The step lattice both marches sample: the chord of o + t d inside the
 * voxel-centre box from t0, `steps` midpoint samples h apart (`step` voxels
 * of the smallest spacing, rounded so they fill the chord); 0 if it misses. */
int march_dense_lattice(const march_dense *g, const double o[3], const double d[3], double step, double *t0,
                        double *h, long *steps);
/* Samples left in the 8^3 brick holding index point (x, y, z) going (dx, dy, dz)
 * a sample: at least 1. */
long march_dense_brick_exit(float x, float y, float z, float dx, float dy, float dz);
/* Optical depth along o + t d (d unit) through the grid, midpoint samples
 * `step` voxels apart (of the smallest spacing); skip: jump empty bricks. */
double march_dense_tau(const march_dense *g, const double o[3], const double d[3], double step, int skip);

/* NanoVDB (bench/march_nanovdb.cc, built when libnanovdb-dev is found): the
 * same voxels in a FloatGrid, active where nonzero; the march walks the
 * active leaves with nanovdb::TreeMarcher (its HDDA) and samples with its
 * cached trilinear sampler, on the same step lattice as the dense march. */
typedef struct march_nano march_nano;
int march_nano_available(void);
march_nano *march_nano_create(const march_dense *g);
void march_nano_free(march_nano *m);
size_t march_nano_bytes(const march_nano *m);
double march_nano_tau(const march_nano *m, const double o[3], const double d[3], double step);

#ifdef __cplusplus
}
#endif
#endif
