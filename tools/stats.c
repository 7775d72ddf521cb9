#include "stats.h"

#include <math.h>
#include <stdlib.h>
#include <time.h>

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

void tool_errstats_compute(double *err, size_t n, tool_errstats *out) {
    out->n = n;
    out->max = out->p99 = out->p50 = out->rms = out->mean = 0;
    if (!n) return;
    double s2 = 0, s1 = 0;
    for (size_t i = 0; i < n; i++) {
        err[i] = fabs(err[i]);
        s1 += err[i];
        s2 += err[i] * err[i];
    }
    qsort(err, n, sizeof *err, cmp);
    out->max = err[n - 1];
    out->p99 = err[(size_t)floor(0.99 * (double)(n - 1))];
    out->p50 = err[(n - 1) / 2];
    out->rms = sqrt(s2 / (double)n);
    out->mean = s1 / (double)n;
}

double tool_now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
