/* Automatic resolution: the cell grid and direction count whose written file
 * meets a p99 error target on held-out random lines, with the smallest file.
 *
 * Why it is cheap: the error of a lookup depends only on the 16 (bilinear) or
 * 64 (cubic) table samples it blends, so a configuration's resolution error is
 * estimated from those samples alone, integrated exactly, without baking its
 * table -- thousands of integrals instead of millions.  Only the few
 * configurations that pass the estimate are baked, quadtree-coded at a few
 * budgets, written, read back and measured on a second, independent set of
 * lines; the smallest file that meets the target wins. */
#include "kind.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* Largest table the search considers, in level-0 values (512 MiB of float32). */
#define AUTO_MAX_VALUES (1ull << 27)
/* Share of the target the resolution may use; the quadtree budget gets the rest. */
#define AUTO_RES_SHARE  0.7
#define AUTO_NEAR_SHARE 0.9
#define AUTO_MAX_TRIED  160
#define AUTO_BAKES      3

typedef struct line {
    double o[3], d[3], tau;
} line;

/* splitmix64 uniform in [0, 1): the lines are the same for every run. */
static double uniform(uint64_t *s) {
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* Random lines through the box from outside it (uniform direction, uniform
 * point in the box), with their exact optical depth. */
static void make_lines(const vxt_source *src, line *L, int n, uint64_t seed) {
    const double *lo = src->box_min, *hi = src->box_max;
    double ext = 0;
    for (int i = 0; i < 3; i++)
        ext += hi[i] - lo[i];
    for (int i = 0; i < n; i++) {
        double z = 2 * uniform(&seed) - 1, ph = 6.283185307179586 * uniform(&seed), r = sqrt(1 - z * z);
        double *d = L[i].d, *o = L[i].o, p[3];
        d[0] = r * cos(ph);
        d[1] = r * sin(ph);
        d[2] = z;
        for (int k = 0; k < 3; k++)
            p[k] = lo[k] + (hi[k] - lo[k]) * uniform(&seed);
        for (int k = 0; k < 3; k++)
            o[k] = p[k] - 2 * ext * d[k];
        double t0, t1;
        L[i].tau =
            vxt__clip_box(lo, hi, o, d, &t0, &t1) && t1 > t0 ? vxt_source_integrate(src, o, d, t0, t1) : 0;
        if (!(L[i].tau >= 0)) L[i].tau = 0;
    }
}

static double line_error(vxt_error_metric m, double got, double want) {
    return m == VXT_ERROR_TAU ? fabs(got - want) : fabs(exp(-got) - exp(-want));
}

/* ---- the estimate: a configuration's lookups from exactly integrated taps ---- */

typedef struct est_job {
    const vxt_texture *t; /* geometry only */
    const vxt_source *src;
    const double *dirs; /* na * nb face-local directions */
    const line *lines;
    double *err;
    vxt_error_metric metric;
    int lo, hi;
} est_job;

static void *estimate_range(void *arg) {
    est_job *J = arg;
    const vxt_texture *t = J->t;
    vxt__tap taps[64];
    for (int i = J->lo; i < J->hi; i++) {
        vxt__entry e;
        double tau = 0;
        if (vxt__ray_entry(t, J->lines[i].o, J->lines[i].d, &e)) {
            int n = vxt__lookup_taps(t, e.f, e.x[0], e.x[1], e.x[2], e.x[3], taps);
            for (int q = 0; q < n; q++) {
                if (taps[q].w == 0) continue;
                const double *dl = J->dirs + 3 * ((size_t)taps[q].b * t->lv[0].na + taps[q].a);
                tau += taps[q].w * (float)vxt__sample_tau(t, J->src, e.f, taps[q].j, taps[q].k, dl);
            }
            if (tau < 0) tau = 0; /* as the cubic lookup clamps */
        }
        J->err[i] = line_error(J->metric, tau, J->lines[i].tau);
    }
    return NULL;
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

static int threads_of(const vxt_bake_options *o) {
    long n = o->threads > 0 ? o->threads : sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 64 ? 64 : (int)n;
}

/* p99 error of configuration (cells, angles) on the lines; < 0 on failure. */
static double estimate(const vxt_source *src, const vxt_bake_options *base, int cells, int angles,
                       const line *lines, int n, double *err, vxt_diag *diag) {
    vxt_bake_options o = *base;
    o.cells = cells;
    o.angles = angles;
    vxt_texture *t = NULL;
    if (vxt__texture_new(o.alloc, &t) != VXT_OK) return -1;
    double *dirs = vxt__malloc(o.alloc, (size_t)angles * angles * 3 * sizeof(double));
    if (!dirs || vxt__bake_geometry(t, src, &o, diag) != VXT_OK) {
        vxt__free(o.alloc, dirs);
        vxt_texture_free(t);
        return -1;
    }
    for (int b = 0; b < angles; b++)
        for (int a = 0; a < angles; a++)
            vxt_param_to_dir(o.param, (uint32_t)angles, a, b, dirs + 3 * ((size_t)b * angles + a));
    int nt = threads_of(base);
    est_job jobs[64];
    pthread_t tid[64];
    int started = 0;
    for (int i = 0; i < nt; i++)
        jobs[i] = (est_job){t, src, dirs, lines, err, o.error_metric, n * i / nt, n * (i + 1) / nt};
    for (int i = 1; i < nt; i++)
        if (pthread_create(&tid[i], NULL, estimate_range, &jobs[i]) == 0)
            started = i;
        else
            break;
    for (int i = started + 1; i < nt; i++) /* workers that did not start: do their share here */
        estimate_range(&jobs[i]);
    estimate_range(&jobs[0]);
    for (int i = 1; i <= started; i++)
        pthread_join(tid[i], NULL);
    vxt__free(o.alloc, dirs);
    vxt_texture_free(t);
    return p99_of(err, n);
}

/* What a quadtree file of this resolution roughly costs: its direction tables
 * grow about linearly with the angle count (smooth regions stay coarse), not
 * with its square, so ranking by value count would favour too few angles. */
static uint64_t cost_proxy(const vxt_source *src, int cells, int angles, vxt_layout layout);

static uint64_t level0_values(const vxt_source *src, int cells, int angles, vxt_layout layout) {
    double longest = 0;
    for (int i = 0; i < 3; i++)
        longest = fmax(longest, src->box_max[i] - src->box_min[i]);
    uint64_t per_dir = 0;
    double e[3];
    for (int i = 0; i < 3; i++) {
        double c = floor((src->box_max[i] - src->box_min[i]) / (longest / cells) + 0.5);
        e[i] = (c < 1 ? 1 : c) + (layout == VXT_LAYOUT_NODES ? 1 : 0);
    }
    per_dir = (uint64_t)(2 * (e[0] * e[1] + e[1] * e[2] + e[0] * e[2]));
    return per_dir * (uint64_t)angles * (uint64_t)angles;
}

static uint64_t cost_proxy(const vxt_source *src, int cells, int angles, vxt_layout layout) {
    return level0_values(src, cells, angles, layout) / (uint64_t)angles;
}

/* ---- the check: what a reader of the written file answers ---- */

typedef struct written {
    size_t bytes;
    double p99, max, rms;
} written;

static vxt_result measure_written(vxt_texture *t, const line *lines, int n, double *err, written *w,
                                  vxt_diag *diag) {
    void *buf = NULL;
    size_t size = 0;
    vxt_result r = vxt_write_memory(t, &buf, &size, diag);
    if (r != VXT_OK) return r;
    vxt_texture *back = NULL;
    r = vxt_open_memory(buf, size, NULL, &back, diag);
    if (r == VXT_OK) {
        double sum = 0, mx = 0;
        for (int i = 0; i < n; i++) {
            err[i] = line_error(t->error_metric, vxt_trace(back, lines[i].o, lines[i].d, NULL), lines[i].tau);
            sum += err[i] * err[i];
            mx = fmax(mx, err[i]);
        }
        w->bytes = size;
        w->max = mx;
        w->rms = sqrt(sum / n);
        w->p99 = p99_of(err, n);
    }
    vxt_texture_free(back);
    vxt__free(t->ap, buf);
    return r;
}

typedef struct tried {
    int cells, angles;
    double p99;
} tried;

/* printf onto the end of s (capacity cap), truncating quietly: it is metadata */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void
append(char *s, size_t cap, const char *fmt, ...) {
    size_t len = strlen(s);
    if (len + 1 >= cap) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s + len, cap - len, fmt, ap);
    va_end(ap);
}

vxt_result vxt__bake_auto(const vxt_source *src, const vxt_bake_options *opt, vxt_texture **out,
                          vxt_diag *diag) {
    const double E = opt->max_error;
    int n = opt->auto_rays;
    if (n < 100 || n > 10000000)
        return vxt__fail(diag, VXT_ERR_INVALID_ARG, "auto_rays = %d: expected 100 .. 10000000", n);
    line *search = vxt__malloc(opt->alloc, sizeof(line) * (size_t)n);
    line *check = vxt__malloc(opt->alloc, sizeof(line) * (size_t)n);
    double *err = vxt__malloc(opt->alloc, sizeof(double) * (size_t)n);
    if (!search || !check || !err) {
        vxt__free(opt->alloc, search);
        vxt__free(opt->alloc, check);
        vxt__free(opt->alloc, err);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for %d held-out lines", n);
    }
    make_lines(src, search, n, 0x5eed0001u);
    make_lines(src, check, n, 0x5eed0002u);

    /* The search: for each direction count, the fewest cells whose estimate
     * is within the resolution's share; more cells stop paying once the error
     * is held up by the directions. */
    static const int angles_list[] = {5, 9, 17, 33, 65, 129};
    /* steps of about 1.2x: a coarser ladder overshoots (at E = 0.01 on the
     * cloud, 32 -> 48 cells doubled the file) */
    static const int cells_list[] = {2,  3,  4,  5,  6,  8,  10, 12,  14,  16,  20,  24,  28,
                                     32, 40, 48, 56, 64, 80, 96, 112, 128, 160, 192, 224, 256};
    tried all[AUTO_MAX_TRIED], ok[16];
    int nall = 0, nok = 0;
    vxt_result r = VXT_OK;
    double best_p99 = INFINITY;
    int best_c = 0, best_a = 0;
    for (size_t ai = 0; ai < sizeof angles_list / sizeof *angles_list && r == VXT_OK; ai++) {
        double prev = INFINITY;
        for (size_t ci = 0; ci < sizeof cells_list / sizeof *cells_list; ci++) {
            int c = cells_list[ci], a = angles_list[ai];
            if (level0_values(src, c, a, opt->layout) > AUTO_MAX_VALUES) break;
            double p = estimate(src, opt, c, a, search, n, err, diag);
            if (p < 0) {
                r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory estimating %d cells, %d angles", c, a);
                break;
            }
            if (nall < AUTO_MAX_TRIED) all[nall++] = (tried){c, a, p};
            if (p < best_p99) best_p99 = p, best_c = c, best_a = a;
            /* a near miss may still pass once written (the quadtree rarely
             * adds its whole budget): the check decides */
            if (p <= AUTO_NEAR_SHARE * E && nok < 16) ok[nok++] = (tried){c, a, p};
            if (p <= AUTO_RES_SHARE * E) break;
            /* held up by the directions: more cells no longer pay (real volumes
             * improve slowly but steadily, so only a near-stall stops the walk) */
            if (p > 0.97 * prev && c >= 16) break;
            prev = p;
        }
    }
    if (r == VXT_OK && nok == 0)
        r = vxt__fail(
            diag, VXT_ERR_LIMIT,
            "auto resolution: no grid up to %llu values meets p99 %s <= %g (best estimate %.3g at %d "
            "cells, %d angles); raise the target or give --cells and --angles",
            (unsigned long long)AUTO_MAX_VALUES, opt->error_metric == VXT_ERROR_TAU ? "|dtau|" : "|dT|", E,
            best_p99, best_c, best_a);

    /* The cheapest first: bake a few, code each at budgets from large to
     * small, keep the smallest file whose check passes. */
    for (int i = 1; i < nok; i++)
        for (int k = i; k > 0; k--) {
            uint64_t x = cost_proxy(src, ok[k].cells, ok[k].angles, opt->layout),
                     y = cost_proxy(src, ok[k - 1].cells, ok[k - 1].angles, opt->layout);
            if (x >= y) break;
            tried tmp = ok[k];
            ok[k] = ok[k - 1];
            ok[k - 1] = tmp;
        }
    vxt_texture *best = NULL;
    written bw = {0, 0, 0, 0};
    double best_budget = 0;
    int best_cells = 0, best_angles = 0;
    char log[2048] = "";
    uint64_t fewest = nok ? cost_proxy(src, ok[0].cells, ok[0].angles, opt->layout) : 0;
    for (int i = 0; i < nok && i < AUTO_BAKES && r == VXT_OK; i++) {
        /* three times the cheapest has not made the smaller file: not worth its bake */
        if (cost_proxy(src, ok[i].cells, ok[i].angles, opt->layout) > 3 * fewest) break;
        vxt_bake_options o = *opt;
        o.cells = ok[i].cells;
        o.angles = ok[i].angles;
        o.auto_resolution = 0;
        vxt_texture *t = NULL;
        r = vxt__bake_fixed(src, &o, &t, diag);
        if (r != VXT_OK) break;
        int kept = 0;
        static const double shares[] = {1.0, 0.5, 0.25, 0.125};
        for (size_t s = 0; s < sizeof shares / sizeof *shares && r == VXT_OK; s++) {
            double budget = shares[s] * E;
            written w;
            r = vxt_texture_set_error_budget(t, opt->error_metric, budget);
            if (r == VXT_OK) r = measure_written(t, check, n, err, &w, diag);
            if (r != VXT_OK) break;
            append(log, sizeof log, "%d/%d E=%.3g: %zu B p99 %.3g; ", o.cells, o.angles, budget, w.bytes,
                   w.p99);
            if (w.p99 > E) continue;
            if (!best || w.bytes < bw.bytes) {
                vxt_texture_free(best);
                best = t;
                bw = w;
                best_budget = budget;
                best_cells = o.cells;
                best_angles = o.angles;
                kept = 1;
            }
            break; /* a smaller budget only grows the file */
        }
        if (!kept) vxt_texture_free(t);
    }
    if (r == VXT_OK && !best)
        r = vxt__fail(diag, VXT_ERR_LIMIT,
                      "auto resolution: the estimate passed but no written file met p99 <= %g on the check "
                      "lines (%s)",
                      E, log);
    if (r == VXT_OK) {
        r = vxt_texture_set_error_budget(best, opt->error_metric, best_budget);
        char buf[4096];
        const char *what = opt->error_metric == VXT_ERROR_TAU ? "|dtau|" : "|dT|";
        snprintf(buf, sizeof buf, "p99 %s <= %g on %d held-out random lines through the box", what, E, n);
        if (r == VXT_OK) r = vxt_texture_set_meta(best, "vxt:auto.target", buf);
        snprintf(buf, sizeof buf, "%d cells, %d angles, quadtree budget %g (%zu bytes written)", best_cells,
                 best_angles, best_budget, bw.bytes);
        if (r == VXT_OK) r = vxt_texture_set_meta(best, "vxt:auto.choice", buf);
        snprintf(buf, sizeof buf, "p99 %.4g, max %.4g, rms %.4g %s on %d other lines, file as written",
                 bw.p99, bw.max, bw.rms, what, n);
        if (r == VXT_OK) r = vxt_texture_set_meta(best, "vxt:auto.measured", buf);
        buf[0] = 0;
        for (int i = 0; i < nall; i++)
            append(buf, sizeof buf, "%s%d/%d:%.3g", i ? " " : "", all[i].cells, all[i].angles, all[i].p99);
        if (r == VXT_OK) r = vxt_texture_set_meta(best, "vxt:auto.estimates", buf);
        if (r == VXT_OK) r = vxt_texture_set_meta(best, "vxt:auto.checks", log);
        if (r != VXT_OK) r = vxt__fail(diag, r, "out of memory for metadata");
    }
    vxt__free(opt->alloc, search);
    vxt__free(opt->alloc, check);
    vxt__free(opt->alloc, err);
    if (r != VXT_OK) {
        vxt_texture_free(best);
        return r;
    }
    *out = best;
    return VXT_OK;
}
