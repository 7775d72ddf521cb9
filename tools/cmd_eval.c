/* vxt eval: a texture's error on random lines against the exact integral. */
#include "stats.h"
#include "tool.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* Incidence bands of the error table, degrees from the entry face's normal. */
static const double edges[5] = {0, 30, 60, 80, 90.0001};

/* |dT| by incidence angle from the entry face's normal: where grazing hurts. */
static void by_incidence(const vxt_texture *t, const double *o, const double *d, const double *e2, long n,
                         double bmax[4], double bsum2[4], long bcount[4]) {
    for (long i = 0; i < n; i++) {
        vxt_hit h;
        vxt_trace(t, o + 3 * i, d + 3 * i, &h);
        if (h.face < 0) continue;
        double ta = tan(h.alpha), tb = tan(h.beta);
        double inc = acos(1 / sqrt(1 + ta * ta + tb * tb)) * 180 / 3.14159265358979323846;
        if (!isfinite(inc)) inc = 90;
        for (int b = 0; b < 4; b++)
            if (inc >= edges[b] && inc < edges[b + 1]) {
                double e = fabs(e2[i]);
                bmax[b] = e > bmax[b] ? e : bmax[b];
                bsum2[b] += e * e;
                bcount[b]++;
            }
    }
}

/* Errors in tau (e1) and transmittance (e2) of vxt's answers tv against the
 * exact te, and the mean and largest exact tau. */
static void errors(const double *tv, const double *te, long n, double *e1, double *e2, double *mean_tau,
                   double *max_tau) {
    for (long i = 0; i < n; i++) {
        e1[i] = tv[i] - te[i];
        e2[i] = exp(-tv[i]) - exp(-te[i]);
        *mean_tau += te[i];
        if (te[i] > *max_tau) *max_tau = te[i];
    }
    *mean_tau /= (double)n;
}

/* The object-space lines (o, d) in world space through M, in new arrays; 0 if
 * out of memory. */
static int world_lines(const double M[12], const double *o, const double *d, long n, double **ow,
                       double **dw) {
    *ow = malloc((size_t)n * 3 * sizeof(double));
    *dw = malloc((size_t)n * 3 * sizeof(double));
    if (!*ow || !*dw) return 0;
    for (long i = 0; i < n; i++)
        tool_xform(M, o + 3 * i, d + 3 * i, *ow + 3 * i, *dw + 3 * i);
    return 1;
}

/* vxt's answers tv (world lines ow, dw; level >= 0: that level, single calls,
 * since the batch reads level 0) and the exact te (object lines o, d), each
 * timed as the best of three passes: the first also pays for page faults. */
static void timed_passes(const vxt_texture *t, const vxt_source *src, long level, long n, const double *o,
                         const double *d, const double *ow, const double *dw, double *tv, double *te,
                         double *time_vxt, double *time_ref) {
    *time_vxt = *time_ref = INFINITY;
    for (int pass = 0; pass < 3; pass++) {
        double t0 = tool_now_s();
        if (level < 0)
            vxt_trace_batch(t, (size_t)n, ow, dw, tv, NULL);
        else
            for (long i = 0; i < n; i++)
                tv[i] = vxt_trace_level(t, ow + 3 * i, dw + 3 * i, (double)level, NULL);
        double el = tool_now_s() - t0;
        *time_vxt = el < *time_vxt ? el : *time_vxt;
        t0 = tool_now_s();
        for (long i = 0; i < n; i++)
            te[i] = vxt_source_integrate(src, o + 3 * i, d + 3 * i, 0, INFINITY);
        el = tool_now_s() - t0;
        *time_ref = el < *time_ref ? el : *time_ref;
    }
}

int cmd_eval(int argc, char **argv) {
    const char *path = NULL, *ref = NULL;
    long n = 100000, seed = 1, level = -1;
    int json = 0, half = 0;
    volume_args va;
    volume_args_init(&va);
    const opt opts[] = {{"--reference", NULL, OPT_STRING, &ref, 0, 0, 0, NULL, NULL, NULL},
                        {"--rays", NULL, OPT_LONG, &n, 1, 100000000, 0, NULL, NULL, NULL},
                        {"--seed", NULL, OPT_LONG, &seed, 0, 2147483647, 0, NULL, NULL, NULL},
                        {"--level", NULL, OPT_LONG, &level, 0, 64, 0, NULL, NULL, NULL},
                        {"--json", NULL, OPT_SET, &json, 0, 0, 1, NULL, NULL, NULL},
                        {"--half", NULL, OPT_SET, &half, 0, 0, 1, NULL, NULL, NULL}};
    parse_args("eval", argc, argv, opts, sizeof opts / sizeof *opts, &va, &path, 1);
    if (!path || !ref)
        die_usage("%s", "usage: vxt eval FILE --reference SCENE [--rays N] [--seed S] [--level L] [--half] "
                        "[--json]");
    vxt_texture *t = open_or_die(path, half);
    input src;
    load_input(ref, &va, &src);
    vxt_info in;
    vxt_texture_info(t, &in);
    if (level >= in.level_count) {
        fprintf(stderr, "%s: eval: %s: --level %ld: the file has levels 0 .. %d\n", prog, path, level,
                in.level_count - 1);
        return 1;
    }
    double *o = malloc((size_t)n * 3 * sizeof(double)), *d = malloc((size_t)n * 3 * sizeof(double));
    double *tv = malloc((size_t)n * sizeof(double)), *te = malloc((size_t)n * sizeof(double));
    double *e1 = malloc((size_t)n * sizeof(double)), *e2 = malloc((size_t)n * sizeof(double));
    if (!o || !d || !tv || !te || !e1 || !e2) {
        fprintf(stderr, "%s: out of memory\n", prog);
        return 1;
    }
    uint64_t rng = (uint64_t)seed * 0x9E3779B97F4A7C15ull + 12345;
    /* lines in the texture's object space, where the reference lives; vxt
     * answers them in world space (tau does not change with the transform) */
    double *ow = o, *dw = d;
    for (long i = 0; i < n; i++)
        vxt_random_line(&rng, in.box_min, in.box_max, o + 3 * i, d + 3 * i);
    if (in.has_transform && !world_lines(in.object_to_world, o, d, n, &ow, &dw)) {
        fprintf(stderr, "%s: out of memory\n", prog);
        return 1;
    }
    double time_vxt, time_ref;
    timed_passes(t, &src.src, level, n, o, d, ow, dw, tv, te, &time_vxt, &time_ref);
    double mean_tau = 0, max_tau = 0;
    errors(tv, te, n, e1, e2, &mean_tau, &max_tau);
    double bmax[4] = {0}, bsum2[4] = {0};
    long bcount[4] = {0};
    by_incidence(t, ow, dw, e2, n, bmax, bsum2, bcount);
    tool_errstats st, sT;
    tool_errstats_compute(e1, (size_t)n, &st);
    tool_errstats_compute(e2, (size_t)n, &sT);
    struct stat fs;
    long long fsize = stat(path, &fs) == 0 ? (long long)fs.st_size : -1;
    if (json)
        printf("{\"file\": \"%s\", \"file_bytes\": %lld, \"rays\": %ld, \"param\": \"%s\", \"angles\": %u, "
               "\"tau_mean\": %.6g, \"tau_max\": %.6g, "
               "\"dtau\": {\"max\": %.6g, \"p99\": %.6g, \"p50\": %.6g, \"rms\": %.6g}, "
               "\"dT\": {\"max\": %.6g, \"p99\": %.6g, \"p50\": %.6g, \"rms\": %.6g}, "
               "\"ns_per_ray_vxt\": %.2f, \"ns_per_ray_exact\": %.2f, "
               "\"dT_max_by_incidence\": [%.6g, %.6g, %.6g, %.6g]}\n",
               path, fsize, n, param_name(in.param), in.angles[0], mean_tau, max_tau, st.max, st.p99, st.p50,
               st.rms, sT.max, sT.p99, sT.p50, sT.rms, 1e9 * time_vxt / (double)n, 1e9 * time_ref / (double)n,
               bmax[0], bmax[1], bmax[2], bmax[3]);
    else {
        char kind[64] = "face-pair tables";
        if (in.param != VXT_PARAM_PAIRS)
            snprintf(kind, sizeof kind, "%s %u x %u directions", param_name(in.param), in.angles[0],
                     in.angles[1]);
        printf("%s: %lld bytes, %s, %ld random lines through the box (tau mean %.3g, max %.3g)\n", path,
               fsize, kind, n, mean_tau, max_tau);
        printf("  |dtau|: max %.4g  p99 %.4g  p50 %.4g  rms %.4g\n", st.max, st.p99, st.p50, st.rms);
        printf("  |dT|:   max %.4g  p99 %.4g  p50 %.4g  rms %.4g\n", sT.max, sT.p99, sT.p50, sT.rms);
        for (int b = 0; b < 4; b++)
            printf("  |dT| at incidence %2.0f-%2.0f deg: max %.4g  rms %.4g  (%ld rays)\n", edges[b],
                   floor(edges[b + 1]), bmax[b], bcount[b] ? sqrt(bsum2[b] / (double)bcount[b]) : 0.0,
                   bcount[b]);
        printf("  time:   vxt %.1f ns/ray, exact %s %.1f ns/ray (one thread, best of 3)\n",
               1e9 * time_vxt / (double)n, src.scene ? "closed form" : "voxel integral",
               1e9 * time_ref / (double)n);
    }
    if (ow != o) free(ow);
    if (dw != d) free(dw);
    double *bufs[] = {o, d, tv, te, e1, e2};
    for (size_t i = 0; i < sizeof bufs / sizeof *bufs; i++)
        free(bufs[i]);
    free_input(&src);
    vxt_texture_free(t);
    return 0;
}
