/* Depth profiles: fitting knots to a line's cumulative tau and their chunk
 * bytes (profile.h; format-spec 13).  The bake runs on bake.c's threads and
 * the face-pair kind's lines (kind_pairs.c). */
#include "profile.h"
#include "kind.h"
#include "store.h"

#include <math.h>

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

static uint16_t quantize(double F, double tau) {
    double g = F / tau * VXT__PROFILE_ONE + 0.5;
    return (uint16_t)(g < 0 ? 0 : g > VXT__PROFILE_ONE ? VXT__PROFILE_ONE : g);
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
static void refine(const double *F, double tau, int *kp, uint16_t *kv, int n) {
    for (int sweep = 0; sweep < 3; sweep++) {
        int moved = 0;
        for (int m = 0; m < n; m++) {
            int a = m ? kp[m - 1] : 0, b = m + 1 < n ? kp[m + 1] : VXT__PROFILE_GRID;
            double ga = m ? kv[m - 1] : 0, gb = m + 1 < n ? kv[m + 1] : VXT__PROFILE_ONE;
            int best = kp[m];
            double best_e = INFINITY;
            for (int x = a + 1; x < b; x++) {
                double gx = quantize(F[x], tau);
                double e1 = span_error(F, tau, a, ga, x, gx), e2 = span_error(F, tau, x, gx, b, gb);
                double e = e1 > e2 ? e1 : e2;
                if (e < best_e) {
                    best_e = e;
                    best = x;
                }
            }
            moved += best != kp[m];
            kp[m] = best;
            kv[m] = quantize(F[best], tau);
        }
        if (!moved) break;
    }
}

void vxt__profile_fit(const double *F, double eps, vxt__profile *p) {
    int kp[VXT__PROFILE_KNOTS], n = 0;
    uint16_t kv[VXT__PROFILE_KNOTS];
    double tau = F[VXT__PROFILE_GRID];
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
        kv[at] = quantize(F[worst], tau);
        n++;
    }
    if (n == VXT__PROFILE_KNOTS && tau > 0) refine(F, tau, kp, kv, n);
    for (int m = 0; m < VXT__PROFILE_KNOTS; m++) {
        p->pos[m] = (uint8_t)(m < n ? kp[m] : VXT__PROFILE_GRID);
        p->val[m] = m < n ? kv[m] : (uint16_t)VXT__PROFILE_ONE;
    }
    /* F is monotone, so are its rounded knots; keep it so whatever the input did */
    for (int m = 1; m < n; m++)
        if (p->val[m] < p->val[m - 1]) p->val[m] = p->val[m - 1];
}

/* Knots in use. */
static int used_knots(const vxt__profile *p) {
    int m = 0;
    while (m < VXT__PROFILE_KNOTS && p->pos[m] < VXT__PROFILE_GRID)
        m++;
    return m;
}

/* The prediction of a knot's value at position x from the line before
 * (format-spec 13.2): its G there, in integers so every reader rounds alike. */
static unsigned predict_value(const vxt__profile *prev, unsigned x) {
    unsigned x0 = 0, g0 = 0, x1 = VXT__PROFILE_GRID, g1 = VXT__PROFILE_ONE;
    for (int i = 0; i < VXT__PROFILE_KNOTS; i++) {
        if (prev->pos[i] <= x) {
            x0 = prev->pos[i];
            g0 = prev->val[i];
        } else {
            x1 = prev->pos[i];
            g1 = prev->val[i];
            break;
        }
    }
    if (x1 <= x0) return g1;
    return g0 + ((g1 - g0) * (x - x0) + (x1 - x0) / 2) / (x1 - x0);
}

/* A knot's position predicted from the line before (its knot of the same
 * index) or, past that line's knots, the knot before it. */
static unsigned predict_pos(const vxt__profile *prev, int prev_used, const vxt__profile *cur, int k) {
    return k < prev_used ? prev->pos[k] : k ? cur->pos[k - 1] : 0;
}

static const vxt__profile EMPTY = {{VXT__PROFILE_GRID, VXT__PROFILE_GRID, VXT__PROFILE_GRID,
                                    VXT__PROFILE_GRID, VXT__PROFILE_GRID, VXT__PROFILE_GRID,
                                    VXT__PROFILE_GRID, VXT__PROFILE_GRID},
                                   {VXT__PROFILE_ONE, VXT__PROFILE_ONE, VXT__PROFILE_ONE, VXT__PROFILE_ONE,
                                    VXT__PROFILE_ONE, VXT__PROFILE_ONE, VXT__PROFILE_ONE, VXT__PROFILE_ONE}};

size_t vxt__profile_knots(const vxt__profile *p, size_t lines) {
    size_t n = 0;
    for (size_t i = 0; i < lines; i++)
        n += (size_t)used_knots(&p[i]);
    return n;
}

void vxt__profile_encode(const vxt__profile *const *cells, size_t ncells, size_t per, uint8_t *out) {
    size_t lines = ncells * per, knots = 0;
    for (size_t c = 0; c < ncells; c++)
        knots += vxt__profile_knots(cells[c], per);
    uint8_t *cnt = out, *pos = out + lines, *hi = pos + knots, *lo = hi + knots;
    for (size_t c = 0; c < ncells; c++) {
        const vxt__profile *prev = &EMPTY;
        int pm = 0;
        for (size_t i = 0; i < per; i++) {
            const vxt__profile *p = &cells[c][i];
            int m = used_knots(p);
            *cnt++ = (uint8_t)(m - pm);
            for (int k = 0; k < m; k++) {
                *pos++ = (uint8_t)(p->pos[k] - predict_pos(prev, pm, p, k));
                unsigned d = (p->val[k] - predict_value(prev, p->pos[k])) & 0xffffu;
                *hi++ = (uint8_t)(d >> 8);
                *lo++ = (uint8_t)d;
            }
            prev = p;
            pm = m;
        }
    }
}

vxt_result vxt__profile_decode(const uint8_t *in, size_t raw, vxt__profile *const *cells, size_t ncells,
                               size_t per, vxt_diag *diag, const char *where) {
    size_t lines = ncells * per, knots = 0;
    VXT__FAIL_IF(raw < lines, diag, VXT_ERR_CORRUPT, "%s: raw_size %zu is less than its %zu lines", where,
                 raw, lines);
    /* the counts first: they size the other three planes */
    for (size_t c = 0, li = 0; c < ncells; c++) {
        int m = 0;
        for (size_t i = 0; i < per; i++, li++) {
            m = (m + in[li]) & 0xff;
            VXT__FAIL_IF(m > VXT__PROFILE_KNOTS, diag, VXT_ERR_CORRUPT,
                         "%s, cell %zu, line %zu: %d knots (at most %d)", where, c, i, m, VXT__PROFILE_KNOTS);
            knots += (size_t)m;
        }
    }
    VXT__FAIL_IF(raw != lines + 3 * knots, diag, VXT_ERR_CORRUPT,
                 "%s: raw_size %zu, but %zu lines of %zu knots need %zu", where, raw, lines, knots,
                 lines + 3 * knots);
    const uint8_t *cnt = in, *pos = in + lines, *hi = pos + knots, *lo = hi + knots;
    for (size_t c = 0; c < ncells; c++) {
        const vxt__profile *prev = &EMPTY;
        int pm = 0;
        for (size_t i = 0; i < per; i++) {
            vxt__profile *p = &cells[c][i];
            int m = (pm + *cnt++) & 0xff;
            *p = EMPTY;
            unsigned last_pos = 0, last_val = 0;
            for (int k = 0; k < m; k++) {
                unsigned x = (predict_pos(prev, pm, p, k) + *pos++) & 0xffu;
                VXT__FAIL_IF(!(x > last_pos && x < VXT__PROFILE_GRID), diag, VXT_ERR_CORRUPT,
                             "%s, cell %zu, line %zu, knot %d: position %u (expected %u .. %d, rising)",
                             where, c, i, k, x, last_pos + 1, VXT__PROFILE_GRID - 1);
                p->pos[k] = (uint8_t)x;
                unsigned v = (predict_value(prev, x) + ((unsigned)*hi++ << 8 | *lo++)) & 0xffffu;
                VXT__FAIL_IF(v < last_val, diag, VXT_ERR_CORRUPT,
                             "%s, cell %zu, line %zu, knot %d: value %u below the knot before (%u)", where, c,
                             i, k, v, last_val);
                p->val[k] = (uint16_t)v;
                last_pos = x;
                last_val = v;
            }
            prev = p;
            pm = m;
        }
    }
    return VXT_OK;
}

int vxt__profiles_ready(const vxt_texture *t) {
    if (!t->profiles) return 0;
    if (t->prof_lazy) return 1; /* fetched with their tiles */
    if (!t->prof_resident) return 0;
    return !t->store || !t->store->ready || atomic_load_explicit(&t->store->prof_done, memory_order_acquire);
}
