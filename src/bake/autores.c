/* Automatic resolution: the cell grid and direction count whose written file
 * meets a p99 error target on held-out random lines, with the smallest file.
 *
 * Why it is cheap: the error of a lookup depends only on the 16 (bilinear) or
 * 64 (cubic) table samples it blends, so a configuration's resolution error is
 * estimated from those samples alone, integrated exactly, without baking its
 * table -- thousands of integrals instead of millions.  Only the few
 * configurations that pass the estimate are baked, quadtree-coded at a few
 * budgets, written, read back and measured on a second, independent set of
 * lines; the smallest file that meets the target wins.  Every measure is on two
 * sets, IUR lines and view rays (random.c), and takes the worse p99. */
#include "heldout.h"
#include "kind.h"
#include "light.h"
#include "profile.h"
#include "radiance.h"
#include "sketch.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* Largest table the search considers, in level-0 values (512 MiB of float32). */
#define AUTO_MAX_VALUES (1ull << 27)
/* Share of the target the resolution may use; the quadtree budget gets the rest. */
#define AUTO_RES_SHARE 0.7
#define AUTO_MAX_TRIED 160
#define AUTO_BAKES     3

/* ---- the estimate: a configuration's lookups from exactly integrated taps ---- */

typedef struct est_job {
    const vxt_texture *t; /* geometry only */
    const void *ctx;      /* the kind's bake context */
    const vxt_source *src;
    const line *lines;
    double *err;
    vxt_error_metric metric;
    int lo, hi;
} est_job;

static void *estimate_range(void *arg) {
    est_job *J = arg;
    const vxt_texture *t = J->t;
    const vxt__kind *K = vxt__kind_of(t);
    vxt__tap taps[VXT__MAX_TAPS];
    for (int i = J->lo; i < J->hi; i++) {
        vxt__entry e;
        double tau = 0;
        if (vxt__ray_entry(t, J->lines[i].o, J->lines[i].d, &e)) {
            int n = K->taps(t, &e, taps);
            for (int q = 0; q < n; q++)
                if (taps[q].w != 0) tau += taps[q].w * (float)K->tap_value(t, J->ctx, J->src, e.f, &taps[q]);
            if (tau < 0) tau = 0; /* as the cubic lookup clamps */
        }
        J->err[i] = vxt__line_error(J->metric, tau, J->lines[i].tau);
    }
    return NULL;
}

static int threads_of(const vxt_bake_options *o) {
    long n = o->threads > 0 ? o->threads : sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 64 ? 64 : (int)n;
}

/* The worse p99 error of configuration (cells, angles) on the two sets of n
 * lines; < 0 on failure. */
static double estimate(const vxt_source *src, const vxt_bake_options *base, int cells, int angles,
                       const line *lines, int n, double *err, vxt_diag *diag) {
    vxt_bake_options o = *base;
    o.cells = cells;
    o.angles = angles;
    vxt_texture *t = NULL;
    void *ctx = NULL;
    if (vxt__texture_new(o.alloc, &t) != VXT_OK) return -1;
    const vxt__kind *K = vxt__kind_for(o.param);
    if (vxt__bake_geometry(t, src, &o, diag) != VXT_OK || K->bake_begin(t, &ctx) != VXT_OK) {
        K->bake_end(t, ctx);
        vxt_texture_free(t);
        return -1;
    }
    int nt = threads_of(base);
    est_job jobs[64];
    pthread_t tid[64];
    int started = 0;
    int all = AUTO_SETS * n;
    for (int i = 0; i < nt; i++)
        jobs[i] = (est_job){t, ctx, src, lines, err, o.error_metric, all * i / nt, all * (i + 1) / nt};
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
    K->bake_end(t, ctx);
    vxt_texture_free(t);
    return vxt__worst_p99(err, n, AUTO_SETS, NULL);
}

/* Level-0 values of a grid (which = 0) or what a coded file of it roughly
 * costs (which = 1), from the kind: ranking by value count would favour too
 * few angles, since coded direction tables grow about linearly with them. */
static uint64_t grid_size(const vxt_source *src, const vxt_bake_options *o, int cells, int angles,
                          int which) {
    double longest = 0, c[3], v[2];
    for (int i = 0; i < 3; i++)
        longest = fmax(longest, src->box_max[i] - src->box_min[i]);
    for (int i = 0; i < 3; i++) {
        c[i] = floor((src->box_max[i] - src->box_min[i]) / (longest / cells) + 0.5);
        if (c[i] < 1) c[i] = 1;
    }
    vxt__kind_for(o->param)->rules->estimate(c, o, angles, &v[0], &v[1]);
    return (uint64_t)v[which];
}
static uint64_t level0_values(const vxt_source *src, const vxt_bake_options *o, int cells, int angles) {
    return grid_size(src, o, cells, angles, 0);
}
static uint64_t cost_proxy(const vxt_source *src, const vxt_bake_options *o, int cells, int angles) {
    return grid_size(src, o, cells, angles, 1);
}

/* ---- the check: what a reader of the written file answers ---- */

typedef struct written {
    size_t bytes;
    double p99, max, rms;
    double set_p99[AUTO_SETS]; /* IUR lines, view rays (or segments, rays from inside) */
} written;

/* Whole lines, or with segs the segments (o to o + d) of a texture with depth
 * profiles or a sketch, as the file written from t answers them: both sets of
 * n; w->p99 is the worse set's. */
static vxt_result measure_written(vxt_texture *t, const line *lines, int n, int segs, double *err, written *w,
                                  vxt_diag *diag) {
    void *buf = NULL;
    size_t size = 0;
    vxt_result r = vxt_write_memory(t, &buf, &size, diag);
    if (r != VXT_OK) return r;
    vxt_texture *back = NULL;
    r = vxt_open_memory(buf, size, NULL, &back, diag);
    int all = AUTO_SETS * n;
    if (r == VXT_OK) {
        double sum = 0, mx = 0;
        for (int i = 0; i < all; i++) {
            double b[3] = {lines[i].o[0] + lines[i].d[0], lines[i].o[1] + lines[i].d[1],
                           lines[i].o[2] + lines[i].d[2]};
            double got = segs ? vxt_trace_segment(back, lines[i].o, b, NULL)
                              : vxt_trace(back, lines[i].o, lines[i].d, NULL);
            err[i] = vxt__line_error(t->error_metric, got, lines[i].tau);
            sum += err[i] * err[i];
            mx = fmax(mx, err[i]);
        }
        w->bytes = size;
        w->max = mx;
        w->rms = sqrt(sum / all);
        w->p99 = vxt__worst_p99(err, n, AUTO_SETS, w->set_p99);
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

/* The estimates of the search and the configurations that passed. */
typedef struct search {
    tried all[AUTO_MAX_TRIED], ok[16];
    int nall, nok;
    double best_p99;
    int best_c, best_a;
} search;

/* For each direction count (face pairs: none), the fewest cells whose
 * estimate is within the resolution's share; more cells stop paying once the
 * error is held up by the directions. */
static vxt_result search_grids(const vxt_source *src, const vxt_bake_options *opt, const line *lines, int n,
                               double *err, search *S, vxt_diag *diag) {
    const vxt__kind_rules *K = vxt__kind_for(opt->param)->rules;
    const int *al = K->search_angles, *cl = K->search_cells;
    size_t na = K->search_angles_n, nc = K->search_cells_n;
    const double E = opt->max_error;
    S->best_p99 = INFINITY;
    for (size_t ai = 0; ai < na; ai++) {
        double prev = INFINITY;
        for (size_t ci = 0; ci < nc; ci++) {
            int c = cl[ci], a = al[ai];
            if (level0_values(src, opt, c, a) > AUTO_MAX_VALUES) break;
            double p = estimate(src, opt, c, a, lines, n, err, diag);
            VXT__FAIL_IF(p < 0, diag, VXT_ERR_NOMEM, "out of memory estimating %d cells, %d angles", c, a);
            if (S->nall < AUTO_MAX_TRIED) S->all[S->nall++] = (tried){c, a, p};
            if (p < S->best_p99) S->best_p99 = p, S->best_c = c, S->best_a = a;
            /* a near miss may still pass once written (coding rarely adds its
             * whole budget): the check decides */
            if (p <= K->search_near * E && S->nok < 16) S->ok[S->nok++] = (tried){c, a, p};
            if (p <= AUTO_RES_SHARE * E) break;
            /* held up by the directions: more cells no longer pay (real volumes
             * improve slowly but steadily, so only a near-stall stops the walk) */
            if (K->search_stalls && p > 0.97 * prev && c >= 16) break;
            prev = p;
        }
    }
    VXT__FAIL_IF(S->nok == 0, diag, VXT_ERR_LIMIT,
                 "auto resolution: no grid up to %llu values meets p99 %s <= %g (best estimate %.3g at %d "
                 "cells, %d angles); raise the target or choose cells and angles",
                 (unsigned long long)AUTO_MAX_VALUES, opt->error_metric == VXT_ERROR_TAU ? "|dtau|" : "|dT|",
                 E, S->best_p99, S->best_c, S->best_a);
    for (int i = 1; i < S->nok; i++) /* the cheapest first */
        for (int k = i; k > 0; k--) {
            uint64_t x = cost_proxy(src, opt, S->ok[k].cells, S->ok[k].angles),
                     y = cost_proxy(src, opt, S->ok[k - 1].cells, S->ok[k - 1].angles);
            if (x >= y) break;
            tried tmp = S->ok[k];
            S->ok[k] = S->ok[k - 1];
            S->ok[k - 1] = tmp;
        }
    return VXT_OK;
}

/* The file the checks kept. */
typedef struct chosen {
    vxt_texture *t;
    written w;
    double budget;
    int cells, angles;
    written seg; /* with depth profiles: the segments' check */
    char log[2048];
} chosen;

/* Bake one grid and code it at budgets from large to small; keep it in C if
 * the first budget whose check passes makes a smaller file than C holds.
 * *best gets the lowest p99 the checks saw. */
static vxt_result bake_grid(const vxt_source *src, const vxt_bake_options *opt, int cells, int angles,
                            const line *check, int n, double *err, chosen *C, double *best, vxt_diag *diag) {
    static const double shares[] = {1.0, 0.5, 0.25, 0.125}, pair_shares[] = {1.0, 0.85, 0.7, 0.5, 0.35, 0.25};
    const double E = opt->max_error;
    int pairs = vxt__kind_for(opt->param)->budget_codec == VXT__CODEC_QUANT_RC;
    size_t nshares = pairs ? sizeof pair_shares / sizeof *pair_shares : sizeof shares / sizeof *shares;
    vxt_bake_options o = *opt;
    o.cells = cells;
    o.angles = angles;
    o.auto_resolution = 0;
    o.profiles = 0; /* the chosen texture's, once (vxt__bake_auto) */
    o.sketch_cells = 0;
    o.light_cells = 0;
    o.radiance = 0;
    o.emission = NULL;
    vxt_texture *t = NULL;
    vxt_result r = vxt__bake_fixed(src, &o, &t, diag);
    int kept = 0;
    *best = INFINITY;
    for (size_t s = 0; s < nshares && r == VXT_OK; s++) {
        double budget = (pairs ? pair_shares[s] : shares[s]) * E;
        written w;
        r = vxt_texture_set_error_budget(t, opt->error_metric, budget);
        if (r == VXT_OK) r = measure_written(t, check, n, 0, err, &w, diag);
        if (r != VXT_OK) break;
        append(C->log, sizeof C->log, "%d/%d E=%.3g: %zu B p99 %.3g; ", cells, angles, budget, w.bytes,
               w.p99);
        *best = fmin(*best, w.p99);
        if (w.p99 > vxt__check_target(E, n)) continue;
        if (!C->t || w.bytes < C->w.bytes) {
            vxt_texture_free(C->t);
            C->t = t;
            C->w = w;
            C->budget = budget;
            C->cells = cells;
            C->angles = angles;
            kept = 1;
        }
        break; /* a smaller budget only grows the file */
    }
    if (!kept) vxt_texture_free(t);
    return r;
}

/* Bake a few of the passing grids, keep the smallest file whose check
 * passes.  If none does (the search's p99 is from fewer lines than the
 * check's, so an estimate at the target can be optimistic: the Disney cloud
 * at E = 0.3 estimated 12 cells, written 0.35), finer grids are baked, their
 * cells from the error's rate in n (about n^-1.5 on real volumes), until one
 * passes. */
#define AUTO_MORE_BAKES 3
static vxt_result bake_and_check(const vxt_source *src, const vxt_bake_options *opt, const search *S,
                                 const line *check, int n, double *err, chosen *C, vxt_diag *diag) {
    const double E = opt->max_error;
    uint64_t fewest = cost_proxy(src, opt, S->ok[0].cells, S->ok[0].angles);
    vxt_result r = VXT_OK;
    int cells = 0, angles = 0;
    double best = INFINITY;
    for (int i = 0; i < S->nok && i < AUTO_BAKES && r == VXT_OK; i++) {
        /* three times the cheapest has not made the smaller file: not worth its bake */
        if (cost_proxy(src, opt, S->ok[i].cells, S->ok[i].angles) > 3 * fewest) break;
        double p;
        r = bake_grid(src, opt, S->ok[i].cells, S->ok[i].angles, check, n, err, C, &p, diag);
        if (p < best) best = p, cells = S->ok[i].cells, angles = S->ok[i].angles;
    }
    for (int more = 0; r == VXT_OK && !C->t && more < AUTO_MORE_BAKES && isfinite(best); more++) {
        int next = (int)ceil(cells * pow(best / vxt__check_target(E, n), 1 / 1.5) * 1.05);
        cells = next > cells + 1 ? next : cells + 1;
        if (level0_values(src, opt, cells, angles) > AUTO_MAX_VALUES) break;
        r = bake_grid(src, opt, cells, angles, check, n, err, C, &best, diag);
    }
    if (r == VXT_OK && !C->t)
        r = vxt__fail(diag, VXT_ERR_LIMIT,
                      "auto resolution: the estimate passed but no written file met p99 <= %g on the check "
                      "lines (%s)",
                      vxt__check_target(E, n), C->log);
    return r;
}

/* With depth profiles the target covers segments too.  Their error is set
 * more by the node grid's spacing (the 16 lines whose shares are blended) than
 * by the knots: measured on the demo cloud, p99 |dT| 0.017 at 12 cells, 0.011
 * at 16, 0.009 at 20 at any knot budget up to 0.01 (about n^-1.5).  So the
 * knots get half the target unless profile_error is set, and when the chosen
 * grid misses the target on held-out segments, a finer grid is baked (its
 * cells from that rate, the codec budget 0.7 of the last, whole lines checked
 * again) until one meets it. */
#define AUTO_SEG_STEPS    4
#define AUTO_SKETCH_STEPS 3
/* What answers t's segments: its depth profiles and/or density sketch. */
static vxt_result bake_depth(const vxt_source *src, vxt_texture *t, const vxt_bake_options *po,
                             vxt_diag *diag) {
    vxt_result r = po->profiles ? vxt__bake_profiles(src, t, po, diag) : VXT_OK;
    if (r == VXT_OK && po->sketch_cells > 0) r = vxt__bake_sketch(src, t, po, diag);
    return r;
}

/* The next finer grid for segments that missed: its cells from the rate
 * above, the codec budget 0.7 of the last (the chord's coding error reaches
 * segments too: measured on the demo cloud (E = 0.01), keeping the budget held
 * segments at 0.011 from 19 to 25 cells), whole lines checked again, then
 * po's depth data; on success it replaces C's texture. */
static vxt_result finer_tables(const vxt_source *src, const vxt_bake_options *opt, const vxt_bake_options *po,
                               const line *check, int n, double *err, chosen *C, int cells, vxt_diag *diag) {
    vxt_bake_options o = *opt;
    o.cells = cells;
    o.angles = C->angles;
    o.auto_resolution = 0;
    o.profiles = 0;
    o.sketch_cells = 0;
    o.light_cells = 0;
    o.radiance = 0;
    o.emission = NULL;
    double budget = C->budget * 0.7;
    vxt_texture *t = NULL;
    vxt_result r = vxt__bake_fixed(src, &o, &t, diag);
    if (r == VXT_OK) r = vxt_texture_set_error_budget(t, opt->error_metric, budget);
    if (r == VXT_OK) r = measure_written(t, check, n, 0, err, &C->w, diag);
    if (r == VXT_OK) r = bake_depth(src, t, po, diag);
    if (r != VXT_OK) {
        vxt_texture_free(t);
        return r;
    }
    vxt_texture_free(C->t);
    C->t = t;
    C->cells = cells;
    C->budget = budget;
    return VXT_OK;
}

/* A sketch alone: while the lines pass and a finer sketch last gained at
 * least a tenth, refine the sketch (cheap) before the tables.  Returns 1 if it
 * baked a finer one (*r its result). */
static int finer_sketch(const vxt_source *src, vxt_bake_options *po, chosen *C, double E, int *finer,
                        double *before, vxt_result *r, vxt_diag *diag) {
    if (!(po->sketch_cells > 0 && !po->profiles && C->w.p99 <= E && *finer < AUTO_SKETCH_STEPS &&
          po->sketch_cells < VXT__GRID_MAX_NODES / 4 && C->seg.p99 < 0.9 * *before)) {
        *before = INFINITY;
        return 0;
    }
    *before = C->seg.p99;
    po->sketch_cells = (int)ceil(po->sketch_cells * 1.5);
    ++*finer;
    *r = vxt__bake_sketch(src, C->t, po, diag);
    return 1;
}

static vxt_result fit_segments(const vxt_source *src, const vxt_bake_options *opt, const line *check,
                               const line *segs, int n, double *err, chosen *C, vxt_diag *diag) {
    const double E = opt->max_error;
    vxt_bake_options po = *opt;
    if (!(po.profile_error > 0)) po.profile_error = E / 2;
    char steps[512] = "";
    vxt_result r = bake_depth(src, C->t, &po, diag);
    double before = INFINITY; /* segments before the last finer sketch */
    for (int step = 0, finer = 0; r == VXT_OK; step++) {
        r = measure_written(C->t, segs, n, 1, err, &C->seg, diag);
        if (r != VXT_OK) break;
        append(steps, sizeof steps, "%s%d cells E=%.3g: lines p99 %.3g, segments p99 %.3g", step ? "; " : "",
               C->cells, C->budget, C->w.p99, C->seg.p99);
        if (po.sketch_cells > 0 && !po.profiles) append(steps, sizeof steps, " (sketch %d)", po.sketch_cells);
        if (C->seg.p99 <= vxt__check_target(E, n) && C->w.p99 <= vxt__check_target(E, n)) break;
        if (finer_sketch(src, &po, C, E, &finer, &before, &r, diag)) continue;
        double worst = fmax(C->seg.p99, C->w.p99) / vxt__check_target(E, n);
        int next = (int)ceil(C->cells * pow(worst, 1 / 1.5) * 1.05);
        next = next > C->cells + 2 ? next : C->cells + 2;
        if (step - finer + 1 >= AUTO_SEG_STEPS || level0_values(src, opt, next, C->angles) > AUTO_MAX_VALUES)
            return vxt__fail(
                diag, VXT_ERR_LIMIT,
                "auto resolution with depth profiles or a sketch: no grid met p99 <= %g on held-out "
                "segments (%s); set --cells (and --profile-error) instead",
                E, steps);
        r = finer_tables(src, opt, &po, check, n, err, C, next, diag);
    }
    if (r == VXT_OK) append(C->log, sizeof C->log, "segments: %s; ", steps);
    return r;
}

/* The vxt:auto.* keys: the target, the choice, what the written file measured,
 * every estimate and every check. */
static vxt_result record_choice(const vxt_bake_options *opt, const search *S, const chosen *C, int n) {
    vxt_texture *t = C->t;
    vxt_result r = vxt_texture_set_error_budget(t, opt->error_metric, C->budget);
    char buf[4096];
    const char *what = opt->error_metric == VXT_ERROR_TAU ? "|dtau|" : "|dT|";
    snprintf(buf, sizeof buf,
             "p99 %s <= %g on %d held-out IUR lines and %d view rays (checked at %.4g for their sampling "
             "error)",
             what, opt->max_error, n, n, vxt__check_target(opt->max_error, n));
    if (r == VXT_OK) r = vxt_texture_set_meta(t, "vxt:auto.target", buf);
    char grid[96];
    vxt__kind_for(opt->param)->rules->describe(grid, sizeof grid, C->cells, C->angles);
    snprintf(buf, sizeof buf, "%s budget %g (%zu bytes written)", grid, C->budget, C->w.bytes);
    if (r == VXT_OK) r = vxt_texture_set_meta(t, "vxt:auto.choice", buf);
    snprintf(buf, sizeof buf,
             "p99 %.4g (IUR lines %.4g, view rays %.4g), max %.4g, rms %.4g %s on %d other lines and %d view "
             "rays, file as written",
             C->w.p99, C->w.set_p99[0], C->w.set_p99[1], C->w.max, C->w.rms, what, n, n);
    if (r == VXT_OK) r = vxt_texture_set_meta(t, "vxt:auto.measured", buf);
    if (opt->profiles || opt->sketch_cells > 0) {
        snprintf(buf, sizeof buf,
                 "p99 %.4g (segments %.4g, rays from inside %.4g), max %.4g %s on %d held-out segments "
                 "between uniform points of the box and %d rays from inside, file as written",
                 C->seg.p99, C->seg.set_p99[0], C->seg.set_p99[1], C->seg.max, what, n, n);
        if (r == VXT_OK) r = vxt_texture_set_meta(t, "vxt:auto.segments", buf);
    }
    buf[0] = 0;
    for (int i = 0; i < S->nall; i++)
        append(buf, sizeof buf, "%s%d/%d:%.3g", i ? " " : "", S->all[i].cells, S->all[i].angles,
               S->all[i].p99);
    if (r == VXT_OK) r = vxt_texture_set_meta(t, "vxt:auto.estimates", buf);
    if (r == VXT_OK) r = vxt_texture_set_meta(t, "vxt:auto.checks", C->log);
    return r;
}

vxt_result vxt__bake_auto(const vxt_source *src, const vxt_bake_options *opt, vxt_texture **out,
                          vxt_diag *diag) {
    int n = opt->auto_rays, nc = opt->auto_check_rays;
    VXT__FAIL_IF(n < 100 || n > 10000000, diag, VXT_ERR_INVALID_ARG,
                 "auto_rays = %d: expected 100 .. 10000000", n);
    VXT__FAIL_IF(nc < 100 || nc > 10000000, diag, VXT_ERR_INVALID_ARG,
                 "auto_check_rays = %d: expected 100 .. 10000000", nc);
    /* the check's lines, then the search's (later the segments' check) */
    size_t most = AUTO_SETS * (size_t)(n > nc ? n : nc);
    line *check = vxt__malloc(opt->alloc, sizeof(line) * (AUTO_SETS * (size_t)nc + most)),
         *lines = check ? check + AUTO_SETS * (size_t)nc : NULL;
    double *err = vxt__malloc(opt->alloc, sizeof(double) * most);
    search *S = vxt__calloc(opt->alloc, 1, sizeof *S);
    chosen *C = vxt__calloc(opt->alloc, 1, sizeof *C);
    vxt_result r = VXT_OK;
    if (!check || !err || !S || !C)
        r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for %zu held-out lines",
                      AUTO_SETS * (size_t)nc + most);
    if (r == VXT_OK) {
        vxt__heldout_lines(src, lines, n, 0x5eed0001u);
        vxt__heldout_lines(src, check, nc, 0x5eed0002u);
        r = search_grids(src, opt, lines, n, err, S, diag);
    }
    if (r == VXT_OK) r = bake_and_check(src, opt, S, check, nc, err, C, diag);
    if (r == VXT_OK && (opt->profiles || opt->sketch_cells > 0)) {
        vxt__heldout_segments(src, lines, nc, 0x5eed0003u); /* the search's lines are done with */
        r = fit_segments(src, opt, check, lines, nc, err, C, diag);
    }
    if (r == VXT_OK && opt->light_cells > 0) r = vxt__bake_light(src, C->t, opt, diag);
    if (r == VXT_OK && opt->radiance) r = vxt__bake_radiance(src, C->t, opt, diag);
    if (r == VXT_OK) {
        r = record_choice(opt, S, C, nc);
        if (r != VXT_OK) r = vxt__fail(diag, r, "out of memory for metadata");
    }
    if (r == VXT_OK)
        *out = C->t;
    else if (C)
        vxt_texture_free(C->t);
    vxt__free(opt->alloc, check);
    vxt__free(opt->alloc, err);
    vxt__free(opt->alloc, S);
    vxt__free(opt->alloc, C);
    return r;
}
