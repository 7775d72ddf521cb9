/* The library's one random-number generator and random-line generator: the
 * resolution search draws its held-out lines here, and the tool, the tests and
 * the benchmarks draw theirs through the same public calls, so an error quoted
 * anywhere is over the same distribution of lines. */
#include "internal.h"

#include <math.h>

double vxt_random_uniform(uint64_t *state) {
    return (double)(vxt__splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

/* Isotropic uniform random lines: the measure on lines that is invariant under
 * rotations and translations, so every part of the box and every direction
 * counts alike (a point uniform in the box would favour long chords). */
void vxt_random_line(uint64_t *state, const double lo[3], const double hi[3], double o[3], double d[3]) {
    double c[3], rad = 0;
    for (int i = 0; i < 3; i++) {
        c[i] = 0.5 * (lo[i] + hi[i]);
        rad += 0.25 * (hi[i] - lo[i]) * (hi[i] - lo[i]);
    }
    rad = sqrt(rad);
    for (int tries = 1;; tries++) {
        double z = 2 * vxt_random_uniform(state) - 1, phi = 6.283185307179586 * vxt_random_uniform(state);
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
        double rr = rad * sqrt(vxt_random_uniform(state)), th = 6.283185307179586 * vxt_random_uniform(state);
        double u = rr * cos(th), v = rr * sin(th);
        for (int i = 0; i < 3; i++)
            o[i] = c[i] + u * e1[i] + v * e2[i] - 2 * rad * d[i];
        double t0, t1;
        /* a degenerate box (no line meets it) still returns after 1000 tries */
        if ((vxt__clip_box(lo, hi, o, d, &t0, &t1) && t1 > t0 && t0 > 0) || tries > 1000) return;
    }
}

void vxt_random_view_ray(uint64_t *state, const double lo[3], const double hi[3], double o[3], double d[3]) {
    double diag = 0, len = 0;
    for (int i = 0; i < 3; i++)
        diag += (hi[i] - lo[i]) * (hi[i] - lo[i]);
    diag = sqrt(diag);
    double z = 2 * vxt_random_uniform(state) - 1, phi = 6.283185307179586 * vxt_random_uniform(state);
    double s = sqrt(1 - z * z), u[3] = {s * cos(phi), s * sin(phi), z};
    for (int i = 0; i < 3; i++) {
        o[i] = 0.5 * (lo[i] + hi[i]) + 2 * diag * u[i];
        d[i] = lo[i] + (hi[i] - lo[i]) * vxt_random_uniform(state) - o[i];
        len += d[i] * d[i];
    }
    len = sqrt(len);
    for (int i = 0; i < 3; i++)
        d[i] = len > 0 ? d[i] / len : (i == 2);
}
