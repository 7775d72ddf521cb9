/* Error statistics shared by the tool and the benchmarks (random lines come
 * from the library: vxt_random_line). */
#ifndef VXT_TOOL_STATS_H
#define VXT_TOOL_STATS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct tool_errstats {
    size_t n;
    double max, p99, p50, rms, mean;
} tool_errstats;

/* Statistics of |err[i]| (the array is sorted in place). */
void tool_errstats_compute(double *err, size_t n, tool_errstats *out);

/* Whether `path` can be written: its directory exists and is writable, and it
 * is not a directory.  0 if so, else -1 with the reason in err. */
int tool_check_output(const char *path, char *err, size_t errsz);
/* Point p and direction d through the 3x4 row-major affine map m (po, dout
 * may not alias p, d). */
void tool_xform(const double m[12], const double p[3], const double d[3], double po[3], double dout[3]);
/* s as a JSON string, quotes and escapes included. */
void tool_json_str(FILE *f, const char *s);
/* Seconds on the monotonic clock (for timing). */
double tool_now_s(void);

#endif
