/* Shared by the peer benchmarks (bench/peer.c: transmittance; bench/lit_peer.c:
 * lit): ray sets, loading, the dense grid, timing, equal-error costs. */
#ifndef VXT_BENCH_PEER_COMMON_H
#define VXT_BENCH_PEER_COMMON_H

#include "march.h"
#include "vxt.h"

#include <stddef.h>

#define MAX_ROWS 64
#define CAMERAS  8

typedef struct rays {
    const char *name;
    size_t n;
    double *o, *d, *tau; /* tau: the exact integral */
} rays;

typedef struct row {
    char what[160];
    int family; /* 0 dense march (with and without the brick skip), 1 NanoVDB, 2 vxt_trace, 5 its batch */
    double step, p99, max, ns;
} row;

/* CAMERAS pinhole cameras 2 box diagonals from the centre, aimed at it, each a
 * square image holding the box's bounding sphere, rays in scanline order;
 * R->n is rounded down to CAMERAS w^2. */
void peer_camera_rays(const double lo[3], const double hi[3], rays *R);
/* Seconds since t0, kept in *best when smaller. */
double peer_now_best(double *best, double t0);
/* The cost of a march family at p99 `p`, log-log between the steps that
 * bracket it; *bound -1: no step that accurate (the finest's cost), +1: every
 * step is (the coarsest's). */
double peer_cost_at(const row *rows, int nr, int family, double p, int *bound);
/* A .nhdr, .vdb (grid, scale) or a .scene voxelized at `voxels` along its
 * longest edge; NULL with the message printed. */
vxt_volume *peer_load(const char *path, double scale, const char *grid, int voxels);
/* The volume's voxels as a dense grid; 0 when out of memory. */
int peer_dense_of(const vxt_volume *v, march_dense *g);

#endif
