#include "stats.h"

#include <math.h>
#include <stdlib.h>

double tool_rng_uniform(tool_rng *r) {
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

static int clip(const double lo[3], const double hi[3], const double o[3], const double d[3]) {
    double a = -INFINITY, b = INFINITY;
    for (int i = 0; i < 3; i++) {
        if (d[i] == 0) {
            if (o[i] < lo[i] || o[i] > hi[i]) return 0;
            continue;
        }
        double ta = (lo[i] - o[i]) / d[i], tb = (hi[i] - o[i]) / d[i];
        if (ta > tb) {
            double s = ta;
            ta = tb;
            tb = s;
        }
        if (ta > a) a = ta;
        if (tb < b) b = tb;
    }
    return b > a && a > 0;
}

int tool_random_ray(tool_rng *r, const double lo[3], const double hi[3], double o[3], double d[3]) {
    double c[3], rad = 0;
    for (int i = 0; i < 3; i++) {
        c[i] = 0.5 * (lo[i] + hi[i]);
        rad += 0.25 * (hi[i] - lo[i]) * (hi[i] - lo[i]);
    }
    rad = sqrt(rad);
    for (int tries = 1;; tries++) {
        double z = 2 * tool_rng_uniform(r) - 1, phi = 6.283185307179586 * tool_rng_uniform(r);
        double s = sqrt(1 - z * z);
        d[0] = s * cos(phi);
        d[1] = s * sin(phi);
        d[2] = z;
        /* orthonormal basis of the plane perpendicular to d */
        double a[3] = {fabs(d[0]) < 0.9 ? 1 : 0, fabs(d[0]) < 0.9 ? 0 : 1, 0};
        double e1[3] = {a[1] * d[2] - a[2] * d[1], a[2] * d[0] - a[0] * d[2], a[0] * d[1] - a[1] * d[0]};
        double l = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
        for (int i = 0; i < 3; i++)
            e1[i] /= l;
        double e2[3] = {d[1] * e1[2] - d[2] * e1[1], d[2] * e1[0] - d[0] * e1[2],
                        d[0] * e1[1] - d[1] * e1[0]};
        double rr = rad * sqrt(tool_rng_uniform(r)), th = 6.283185307179586 * tool_rng_uniform(r);
        double u = rr * cos(th), v = rr * sin(th);
        for (int i = 0; i < 3; i++)
            o[i] = c[i] + u * e1[i] + v * e2[i] - 2 * rad * d[i];
        if (clip(lo, hi, o, d) || tries > 1000) return tries;
    }
}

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
