/* Depth profiles: fitting knots to a line's cumulative tau and their chunk
 * bytes (profile.h; format-spec 13).  The bake runs on bake.c's threads and
 * the face-pair kind's lines (kind_pairs.c). */
#include "profile.h"

#include <math.h>
#include <string.h>

/* The quantized interpolant through knots kp/kv (n of them, increasing) at
 * sample i, in tau. */
static double interp_at(const int *kp, const uint16_t *kv, int n, int i, double tau) {
    int a = 0, b = VXT__PROFILE_GRID;
    double ga = 0, gb = VXT__PROFILE_ONE;
    for (int m = 0; m < n; m++) {
        if (kp[m] <= i) {
            a = kp[m];
            ga = kv[m];
        } else {
            b = kp[m];
            gb = kv[m];
            break;
        }
    }
    double g = b > a ? ga + (gb - ga) * (double)(i - a) / (double)(b - a) : gb;
    return g / VXT__PROFILE_ONE * tau;
}

/* A line's values are multiples of 2^shift (format-spec 13.2): the largest
 * step within the budget eps in tau.  The fit measures its error after
 * rounding, so the budget still holds.  Measured on the demo cloud at 16
 * cells, segments p99 |dT| / profile bytes: full 16-bit values 0.0107 / 9.95
 * MB, steps within eps / 2 0.0107 / 4.63 MB, within eps 0.0105 / 4.19 MB,
 * within 2 eps 0.0103 / 4.05 MB. */
static int fit_shift(double tau, double eps) {
    double step = eps > 0 && tau > 0 ? eps / tau * VXT__PROFILE_ONE : 0;
    int s = 0;
    while (s < VXT__PROFILE_SHIFT_MAX && (double)(2u << s) <= step)
        s++;
    return s;
}

static uint16_t quantize(double F, double tau, int shift) {
    double g = F / tau * VXT__PROFILE_ONE / (double)(1u << shift) + 0.5, top = VXT__PROFILE_ONE >> shift;
    return (uint16_t)((unsigned)(g < 0 ? 0 : g > top ? top : g) << shift);
}

/* Worst error of the chord from knot (a, ga) to knot (b, gb) over the samples between. */
static double span_error(const double *F, double tau, int a, double ga, int b, double gb) {
    double w = 0;
    for (int i = a + 1; i < b; i++) {
        double g = ga + (gb - ga) * (double)(i - a) / (double)(b - a);
        double e = fabs(F[i] - g / VXT__PROFILE_ONE * tau);
        if (e > w) w = e;
    }
    return w;
}

/* When the knots run out, greedy insertion leaves them where they were worst
 * one at a time, not where they serve best: move each knot, one at a time, to
 * where the worse of its two spans is least, a few sweeps (measured: a
 * 12-Gaussian line of tau 1.6 from 0.019 to 0.017 in tau; segments of the
 * demo cloud at 16 cells p99 |dT| 0.0097 to 0.0088, at the same bake time). */
static void refine(const double *F, double tau, int shift, int *kp, uint16_t *kv, int n) {
    for (int sweep = 0; sweep < 3; sweep++) {
        int moved = 0;
        for (int m = 0; m < n; m++) {
            int a = m ? kp[m - 1] : 0, b = m + 1 < n ? kp[m + 1] : VXT__PROFILE_GRID;
            double ga = m ? kv[m - 1] : 0, gb = m + 1 < n ? kv[m + 1] : VXT__PROFILE_ONE;
            int best = kp[m];
            double best_e = INFINITY;
            for (int x = a + 1; x < b; x++) {
                double gx = quantize(F[x], tau, shift);
                double e1 = span_error(F, tau, a, ga, x, gx), e2 = span_error(F, tau, x, gx, b, gb);
                double e = e1 > e2 ? e1 : e2;
                if (e < best_e) {
                    best_e = e;
                    best = x;
                }
            }
            moved += best != kp[m];
            kp[m] = best;
            kv[m] = quantize(F[best], tau, shift);
        }
        if (!moved) break;
    }
}

/* Worst error of knots kp/kv (n of them) over the samples, in tau. */
static double fit_error(const double *F, double tau, const int *kp, const uint16_t *kv, int n) {
    double w = 0;
    for (int i = 1; i < VXT__PROFILE_GRID; i++)
        w = fmax(w, fabs(F[i] - interp_at(kp, kv, n, i, tau)));
    return w;
}

/* F is monotone, so are its rounded knots; keep them so whatever the input did. */
static void make_monotone(uint16_t *kv, int n) {
    for (int m = 1; m < n; m++)
        if (kv[m] < kv[m - 1]) kv[m] = kv[m - 1];
}

/* Knots at near's positions, if they fit within eps (or as well as the
 * line's own n knots, where those missed it) with at most one knot more: the
 * coder then predicts the positions exactly (format-spec 13.2).  Measured on
 * the demo cloud at 16 cells: profile bytes 4.18 MB without, 3.98 MB with no
 * knot more, 3.91 MB with one, 3.87 MB with two; segment errors unchanged
 * (p99 0.0105 / 0.0106); the Disney cloud's bytes do not move. */
static int reuse_positions(const double *F, double tau, int shift, double eps, const vxt__profile *near,
                           int *kp, uint16_t *kv, int n) {
    int m = vxt__profile_used(near), np[VXT__PROFILE_KNOTS];
    uint16_t nv[VXT__PROFILE_KNOTS];
    if (m == 0 || m > n + 1) return n;
    for (int k = 0; k < m; k++) {
        np[k] = near->pos[k];
        nv[k] = quantize(F[np[k]], tau, shift);
    }
    make_monotone(nv, m);
    if (fit_error(F, tau, np, nv, m) > fmax(eps, fit_error(F, tau, kp, kv, n))) return n;
    memcpy(kp, np, (size_t)m * sizeof *np);
    memcpy(kv, nv, (size_t)m * sizeof *nv);
    return m;
}

void vxt__profile_fit(const double *F, double eps, const vxt__profile *near, vxt__profile *p) {
    int kp[VXT__PROFILE_KNOTS], n = 0;
    uint16_t kv[VXT__PROFILE_KNOTS];
    double tau = F[VXT__PROFILE_GRID];
    int shift = fit_shift(tau, eps);
    while (tau > 0 && n < VXT__PROFILE_KNOTS) {
        int worst = -1;
        double we = eps;
        for (int i = 1; i < VXT__PROFILE_GRID; i++) {
            double e = fabs(F[i] - interp_at(kp, kv, n, i, tau));
            if (e > we) {
                we = e;
                worst = i;
            }
        }
        if (worst < 0) break;
        int at = n;
        while (at > 0 && kp[at - 1] > worst)
            at--;
        for (int m = n; m > at; m--) {
            kp[m] = kp[m - 1];
            kv[m] = kv[m - 1];
        }
        kp[at] = worst;
        kv[at] = quantize(F[worst], tau, shift);
        n++;
    }
    if (n == VXT__PROFILE_KNOTS && tau > 0) refine(F, tau, shift, kp, kv, n);
    make_monotone(kv, n);
    if (near && n > 0) n = reuse_positions(F, tau, shift, eps, near, kp, kv, n);
    for (int m = 0; m < VXT__PROFILE_KNOTS; m++) {
        p->pos[m] = (uint8_t)(m < n ? kp[m] : VXT__PROFILE_GRID);
        p->val[m] = m < n ? kv[m] : (uint16_t)VXT__PROFILE_ONE;
    }
}
