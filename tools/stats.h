/* Error statistics and random rays shared by the tool, tests and benchmarks. */
#ifndef VXT_TOOL_STATS_H
#define VXT_TOOL_STATS_H

#include <stddef.h>
#include <stdint.h>

typedef struct tool_rng {
    uint64_t s;
} tool_rng;

/* Uniform double in [0, 1) (splitmix64: tiny, deterministic across platforms). */
double tool_rng_uniform(tool_rng *r);

/* A random line meeting the box, isotropic and uniform ("IUR" lines): direction
 * uniform on the sphere, origin uniform on the disc of the bounding sphere
 * perpendicular to it, placed outside the box.  Returns the number of tries. */
int tool_random_ray(tool_rng *r, const double lo[3], const double hi[3], double o[3], double d[3]);

typedef struct tool_errstats {
    size_t n;
    double max, p99, p50, rms, mean;
} tool_errstats;

/* Statistics of |err[i]| (the array is sorted in place). */
void tool_errstats_compute(double *err, size_t n, tool_errstats *out);

#endif
