/* The resolution search's held-out line sets (autores.c): IUR lines and view
 * rays for whole lines, segments and rays from inside for files that answer
 * them, each with its exact optical depth; the error the search measures on
 * them and the p99 its check passes. */
#include "heldout.h"

#include <math.h>
#include <stdlib.h>

/* A p99 from 30000 lines a set is known to AUTO_P99_SD (measured: the p99
 * |dT| of 30000 IUR lines varies by 2.1 %, one standard deviation over 12
 * seeds, the demo cloud's 1/512 file); AUTO_CHECK_SD of them keep a pass from
 * being luck that 100 000 fresh lines undo. */
#define AUTO_P99_SD   0.021
#define AUTO_CHECK_SD 2.5

/* The largest p99 a check of n lines a set passes for target E. */
double vxt__check_target(double E, int n) {
    double f = 1 - AUTO_CHECK_SD * AUTO_P99_SD * sqrt(30000.0 / n);
    return E * (f > 0.5 ? f : 0.5);
}

/* Held-out lines with their exact optical depth, the same for every run: n
 * IUR lines, then n view rays (random.c: the distributions vxt eval measures
 * on). */
void vxt__heldout_lines(const vxt_source *src, line *L, int n, uint64_t seed) {
    for (int i = 0; i < AUTO_SETS * n; i++) {
        double *d = L[i].d, *o = L[i].o, t0, t1;
        if (i < n)
            vxt_random_line(&seed, src->box_min, src->box_max, o, d);
        else
            vxt_random_view_ray(&seed, src->box_min, src->box_max, o, d);
        L[i].tau = vxt__clip_box(src->box_min, src->box_max, o, d, &t0, &t1) && t1 > t0
                       ? vxt_source_integrate(src, o, d, t0, t1)
                       : 0;
        if (!(L[i].tau >= 0)) L[i].tau = 0;
    }
}

/* Held-out segments with their exact optical depth: n between uniform
 * points of the box (o = a, d = b - a; bench/segments.c measures the same
 * distribution), then n rays from inside -- from a uniform point along a
 * uniform direction to where it leaves the box, as a segment: what a file with
 * depth profiles or a sketch answers besides whole lines. */
void vxt__heldout_segments(const vxt_source *src, line *L, int n, uint64_t seed) {
    for (int i = 0; i < AUTO_SETS * n; i++) {
        double len = 0, u[3] = {0, 0, 0}, t0, t1;
        for (int k = 0; k < 3; k++) {
            double w = src->box_max[k] - src->box_min[k];
            L[i].o[k] = src->box_min[k] + w * vxt_random_uniform(&seed);
            L[i].d[k] = src->box_min[k] + w * vxt_random_uniform(&seed) - L[i].o[k];
        }
        if (i >= n) { /* a ray from inside: the direction's chord to the exit */
            double z = 2 * vxt_random_uniform(&seed) - 1, phi = 6.283185307179586 * vxt_random_uniform(&seed);
            double r = sqrt(1 - z * z), dir[3] = {r * cos(phi), r * sin(phi), z};
            double out = vxt__clip_box(src->box_min, src->box_max, L[i].o, dir, &t0, &t1) ? t1 : 0;
            for (int k = 0; k < 3; k++)
                L[i].d[k] = out * dir[k];
        }
        for (int k = 0; k < 3; k++)
            len += L[i].d[k] * L[i].d[k];
        len = sqrt(len);
        for (int k = 0; k < 3 && len > 0; k++)
            u[k] = L[i].d[k] / len;
        L[i].tau = len > 0 ? vxt_source_integrate(src, L[i].o, u, 0, len) : 0;
        if (!(L[i].tau >= 0)) L[i].tau = 0;
    }
}

double vxt__line_error(vxt_error_metric m, double got, double want) {
    return m == VXT_ERROR_TAU ? fabs(got - want) : fabs(exp(-got) - exp(-want));
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double p99_of(double *e, int n) {
    qsort(e, (size_t)n, sizeof *e, cmp_double);
    int i = (int)ceil(0.99 * n) - 1;
    return e[i < 0 ? 0 : i];
}

/* The worse p99 of `sets` sets of n errors each (sorted in place); p[s]
 * gets each set's when p is not NULL. */
double vxt__worst_p99(double *e, int n, int sets, double *p) {
    double w = 0;
    for (int s = 0; s < sets; s++) {
        double x = p99_of(e + (size_t)s * n, n);
        if (p) p[s] = x;
        w = x > w ? x : w;
    }
    return w;
}
