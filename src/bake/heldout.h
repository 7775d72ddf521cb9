/* The resolution search's held-out line sets and their statistics (heldout.c). */
#ifndef VXT_HELDOUT_H
#define VXT_HELDOUT_H

#include "internal.h"

/* Line sets every estimate and check measures: IUR lines and view rays (or,
 * for segments, segments between points of the box and rays from inside). */
#define AUTO_SETS 2

/* A held-out line or segment: o + t d, and its exact optical depth. */
typedef struct line {
    double o[3], d[3], tau;
} line;

/* The largest p99 a check of n lines a set passes for target E:
 * E (1 - 2.5 x 0.021 x sqrt(30000 / n)), at least E / 2. */
double vxt__check_target(double E, int n);
/* AUTO_SETS x n lines from seed, the same for every run: n IUR lines, then n
 * view rays (random.c: the distributions vxt eval measures on). */
void vxt__heldout_lines(const vxt_source *src, line *L, int n, uint64_t seed);
/* AUTO_SETS x n segments: n between uniform points of the box, then n rays
 * from inside to where they leave it. */
void vxt__heldout_segments(const vxt_source *src, line *L, int n, uint64_t seed);
/* The search's error of an answer: |dtau| for VXT_ERROR_TAU, else |dT|. */
double vxt__line_error(vxt_error_metric m, double got, double want);
/* The worse p99 of `sets` sets of n errors each (sorted in place); p[s] gets
 * each set's when p is not NULL. */
double vxt__worst_p99(double *e, int n, int sets, double *p);

#endif
