/* vxt eval: a texture's error against the exact integral on three sets of
 * rays -- IUR lines, view rays, rays from inside -- in tau, in transmittance,
 * and in the transmittance of the medium thinned and thickened four times. */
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

enum { SET_IUR, SET_VIEW, SET_INSIDE, SETS };
static const char *const set_keys[SETS] = {"iur", "view", "inside"};

/* What an error is measured in: tau, then exp(-k tau) for k = 1, 1/4, 4. */
/* Rays "through density": exact tau above this (1 % of the light absorbed; a
 * Gaussian's tails give every ray some tau). */
#define NONEMPTY_TAU 0.01
/* Rays "through the core": exact tau above this, where a coding that caps tau
 * (metric 0 at E = 0.02 reads 4.6) shows. */
#define OPAQUE_TAU 5.0
enum { M_TAU, M_T, M_THIN, M_DENSE, MEASURES };
static const double measure_k[MEASURES] = {0, 1, 0.25, 4};
static const char *const measure_keys[MEASURES] = {"dtau", "dT", "dT_thin", "dT_dense"};
static const char *const measure_labels[MEASURES] = {
    "|dtau|:          ", "|dT|:            ", "|d exp(-tau/4)|: ", "|d exp(-4 tau)|: "};

/* One set's rays (object space, and world space for vxt), answers and errors. */
typedef struct rayset {
    long n;
    double *o, *d, *ow, *dw, *tv, *te, *err;
    double tau_mean, tau_max, time_vxt, time_ref;
    tool_errstats st[MEASURES], nonempty; /* nonempty: |dT| on rays through density */
    long n_nonempty;
    long n_opaque;                   /* rays with exact tau > OPAQUE_TAU, */
    double opaque_exact, opaque_vxt; /* and the medians of their exact and vxt tau */
} rayset;

/* |dT| by incidence angle from the entry face's normal: where grazing hurts. */
static void by_incidence(const vxt_texture *t, const rayset *s, double bmax[4], double bsum2[4],
                         long bcount[4]) {
    for (long i = 0; i < s->n; i++) {
        vxt_hit h = {.struct_size = sizeof h};
        vxt_trace(t, s->ow + 3 * i, s->dw + 3 * i, &h);
        if (h.face < 0) continue;
        double ta = tan(h.alpha), tb = tan(h.beta);
        double inc = acos(1 / sqrt(1 + ta * ta + tb * tb)) * 180 / 3.14159265358979323846;
        if (!isfinite(inc)) inc = 90;
        for (int b = 0; b < 4; b++)
            if (inc >= edges[b] && inc < edges[b + 1]) {
                double e = fabs(exp(-s->tv[i]) - exp(-s->te[i]));
                bmax[b] = e > bmax[b] ? e : bmax[b];
                bsum2[b] += e * e;
                bcount[b]++;
            }
    }
}

/* The median of v over the rays through the core (exact tau > OPAQUE_TAU),
 * counted in s->n_opaque (err is scratch). */
static double core_median(rayset *s, const double *v) {
    tool_errstats st;
    s->n_opaque = 0;
    for (long i = 0; i < s->n; i++)
        if (s->te[i] > OPAQUE_TAU) s->err[s->n_opaque++] = v[i];
    tool_errstats_compute(s->err, (size_t)s->n_opaque, &st);
    return st.p50;
}

/* The set's statistics in every measure (err is scratch). */
static void set_stats(rayset *s) {
    s->tau_mean = s->tau_max = 0;
    for (long i = 0; i < s->n; i++) {
        s->tau_mean += s->te[i] / (double)s->n;
        s->tau_max = s->te[i] > s->tau_max ? s->te[i] : s->tau_max;
    }
    for (int m = 0; m < MEASURES; m++) {
        double k = measure_k[m];
        for (long i = 0; i < s->n; i++)
            s->err[i] = m == M_TAU ? s->tv[i] - s->te[i] : exp(-k * s->tv[i]) - exp(-k * s->te[i]);
        tool_errstats_compute(s->err, (size_t)s->n, &s->st[m]);
    }
    s->n_nonempty = 0;
    for (long i = 0; i < s->n; i++)
        if (s->te[i] > NONEMPTY_TAU) s->err[s->n_nonempty++] = exp(-s->tv[i]) - exp(-s->te[i]);
    memset(&s->nonempty, 0, sizeof s->nonempty);
    if (s->n_nonempty) tool_errstats_compute(s->err, (size_t)s->n_nonempty, &s->nonempty);
    s->opaque_exact = core_median(s, s->te);
    s->opaque_vxt = core_median(s, s->tv);
}

/* Draw the set's object-space rays (seeds 2^32 draws apart: seed 1 is the
 * state vxt eval always used; seed * the generator's step made seeds s and
 * s + 4 share all but one line). */
static void draw(int set, long seed, const vxt_info *in, rayset *s) {
    uint64_t rng = 0x9E3779B97F4A7C15ull + 12345 + (uint64_t)(seed - 1) * (0x9E3779B97F4A7C15ull << 32) +
                   (uint64_t)set * 0x632BE59BD9B4E019ull;
    for (long i = 0; i < s->n; i++) {
        double *o = s->o + 3 * i, *d = s->d + 3 * i;
        if (set == SET_IUR) {
            vxt_random_line(&rng, in->box_min, in->box_max, o, d);
        } else if (set == SET_VIEW) {
            vxt_random_view_ray(&rng, in->box_min, in->box_max, o, d);
        } else { /* origin uniform in the box, direction uniform on the sphere */
            double z = 2 * vxt_random_uniform(&rng) - 1, phi = 6.283185307179586 * vxt_random_uniform(&rng);
            double r = sqrt(1 - z * z);
            d[0] = r * cos(phi), d[1] = r * sin(phi), d[2] = z;
            for (int k = 0; k < 3; k++)
                o[k] = in->box_min[k] + (in->box_max[k] - in->box_min[k]) * vxt_random_uniform(&rng);
        }
    }
}

/* vxt's answers (world rays; level >= 0: that level, single calls, since the
 * batch reads level 0) and the exact ones (object rays), each timed as the
 * best of `passes`: the first also pays for page faults. */
static void answer(const vxt_texture *t, const vxt_source *src, long level, int passes, rayset *s) {
    s->time_vxt = s->time_ref = INFINITY;
    for (int pass = 0; pass < passes; pass++) {
        double t0 = tool_now_s();
        if (level < 0)
            vxt_trace_batch(t, (size_t)s->n, s->ow, s->dw, s->tv, NULL);
        else
            for (long i = 0; i < s->n; i++)
                s->tv[i] = vxt_trace_level(t, s->ow + 3 * i, s->dw + 3 * i, (double)level, NULL);
        double el = tool_now_s() - t0;
        s->time_vxt = el < s->time_vxt ? el : s->time_vxt;
        t0 = tool_now_s();
        for (long i = 0; i < s->n; i++)
            s->te[i] = vxt_source_integrate(src, s->o + 3 * i, s->d + 3 * i, 0, INFINITY);
        el = tool_now_s() - t0;
        s->time_ref = el < s->time_ref ? el : s->time_ref;
    }
}

static int alloc_set(rayset *s, long n, int world) {
    memset(s, 0, sizeof *s);
    s->n = n;
    s->o = malloc((size_t)n * 3 * sizeof(double));
    s->d = malloc((size_t)n * 3 * sizeof(double));
    s->ow = world ? malloc((size_t)n * 3 * sizeof(double)) : s->o;
    s->dw = world ? malloc((size_t)n * 3 * sizeof(double)) : s->d;
    s->tv = malloc((size_t)n * sizeof(double));
    s->te = malloc((size_t)n * sizeof(double));
    s->err = malloc((size_t)n * sizeof(double));
    return s->o && s->d && s->ow && s->dw && s->tv && s->te && s->err;
}

static void free_set(rayset *s) {
    if (s->ow != s->o) free(s->ow);
    if (s->dw != s->d) free(s->dw);
    double *bufs[] = {s->o, s->d, s->tv, s->te, s->err};
    for (size_t i = 0; i < sizeof bufs / sizeof *bufs; i++)
        free(bufs[i]);
}

static void json_stats(const char *key, const tool_errstats *st) {
    printf("\"%s\": {\"max\": %.6g, \"p99\": %.6g, \"p50\": %.6g, \"rms\": %.6g}", key, st->max, st->p99,
           st->p50, st->rms);
}

/* A set's measures as JSON members (no braces). */
static void json_set(const rayset *s) {
    printf("\"rays\": %ld, \"tau_mean\": %.6g, \"tau_max\": %.6g, ", s->n, s->tau_mean, s->tau_max);
    for (int m = 0; m < MEASURES; m++) {
        json_stats(measure_keys[m], &s->st[m]);
        printf(", ");
    }
    printf("\"nonempty\": {\"tau_above\": %g, \"rays\": %ld, ", NONEMPTY_TAU, s->n_nonempty);
    json_stats("dT", &s->nonempty);
    printf("}, \"opaque\": {\"tau_above\": %g, \"rays\": %ld, \"median_tau_exact\": %.6g, "
           "\"median_tau_vxt\": %.6g}",
           OPAQUE_TAU, s->n_opaque, s->opaque_exact, s->opaque_vxt);
}

/* --lit: radiance on the first view rays (at most 2000: the reference walks
 * 256 steps with an exact shadow ray each) against vxt_source_lit with the
 * file's light, |dL| the largest over R, G, B; "covered": exact alpha > 0.01. */
#define LIT_RAYS 2000
static void eval_lit(const vxt_texture *t, const vxt_lighting *L, const vxt_source *src, const rayset *s,
                     int json) {
    long m = s->n < LIT_RAYS ? s->n : LIT_RAYS, nc = 0;
    double *e = malloc((size_t)m * sizeof *e), *ec = malloc((size_t)m * sizeof *ec);
    if (!e || !ec) exit(1);
    for (long i = 0; i < m; i++) {
        vxt_hit h = {.struct_size = sizeof h};
        double rgb[3];
        vxt_trace(t, s->ow + 3 * i, s->dw + 3 * i, &h);
        double tau = vxt_source_lit(src, L, s->o + 3 * i, s->d + 3 * i, 0, INFINITY, 256, rgb);
        double d = 0;
        for (int c = 0; c < 3; c++)
            d = fmax(d, fabs(h.radiance[c] - rgb[c]));
        e[i] = d;
        if (-expm1(-tau) > 0.01) ec[nc++] = d;
    }
    tool_errstats st, sc;
    tool_errstats_compute(e, (size_t)m, &st);
    tool_errstats_compute(ec, (size_t)nc, &sc);
    if (json)
        printf(", \"lit\": {\"rays\": %ld, \"covered\": %ld, \"dL\": {\"p50\": %.6g, \"p99\": %.6g, \"max\": "
               "%.6g, \"rms\": %.6g}, \"dL_covered\": {\"p99\": %.6g, \"mean\": %.6g}}",
               m, nc, st.p50, st.p99, st.max, st.rms, sc.p99, sc.mean);
    else
        printf("lit (%ld view rays, %ld through the volume): |dL| p50 %.3g, p99 %.3g, max %.3g; through the "
               "volume "
               "p99 %.3g, mean %.3g (light colour units, the largest over R, G, B)\n",
               m, nc, st.p50, st.p99, st.max, sc.p99, sc.mean);
    free(e);
    free(ec);
}

static void print_json(const char *path, long long fsize, const vxt_info *in, const rayset *S,
                       const double bmax[4], const vxt_texture *lit, const vxt_lighting *L,
                       const vxt_source *src) {
    printf("{\"file\": ");
    tool_json_str(stdout, path);
    printf(", \"file_bytes\": %lld, \"param\": \"%s\", \"angles\": %u, ", fsize, param_name(in->param),
           in->angles[0]);
    printf("\"resident\": \"%s\", \"resident_max_dtau\": %.6g, \"resident_max_dt\": %.6g, ",
           vxt_resident_name(in->resident), in->resident_max_dtau, in->resident_max_dt);
    json_set(&S[SET_IUR]); /* IUR lines at the top level, as before the other sets */
    printf(", \"ns_per_ray_vxt\": %.2f, \"ns_per_ray_exact\": %.2f, "
           "\"dT_max_by_incidence\": [%.6g, %.6g, %.6g, %.6g]",
           1e9 * S[SET_IUR].time_vxt / (double)S[SET_IUR].n, 1e9 * S[SET_IUR].time_ref / (double)S[SET_IUR].n,
           bmax[0], bmax[1], bmax[2], bmax[3]);
    for (int k = SET_VIEW; k < SETS; k++) {
        printf(", \"%s\": {", set_keys[k]);
        json_set(&S[k]);
        printf("}");
    }
    if (lit) eval_lit(lit, L, src, &S[SET_VIEW], 1);
    printf("}\n");
}

static void print_measures(const rayset *s, int from) {
    for (int m = from; m < MEASURES; m++)
        printf("  %smax %.4g  p99 %.4g  p50 %.4g  rms %.4g\n", measure_labels[m], s->st[m].max, s->st[m].p99,
               s->st[m].p50, s->st[m].rms);
    printf("  through density (exact tau > %g, %ld rays): |dT| max %.4g  p99 %.4g  p50 %.4g  rms %.4g\n",
           NONEMPTY_TAU, s->n_nonempty, s->nonempty.max, s->nonempty.p99, s->nonempty.p50, s->nonempty.rms);
    if (s->n_opaque)
        printf("  through the core (exact tau > %g, %ld rays): median tau exact %.4g, vxt %.4g\n", OPAQUE_TAU,
               s->n_opaque, s->opaque_exact, s->opaque_vxt);
}

static void print_text(const char *path, long long fsize, const vxt_info *in, const rayset *S,
                       const double bmax[4], const double bsum2[4], const long bcount[4], int scene) {
    char kind[64] = "face-pair tables";
    if (in->param != VXT_PARAM_PAIRS)
        snprintf(kind, sizeof kind, "%s %u x %u directions", param_name(in->param), in->angles[0],
                 in->angles[1]);
    const rayset *L = &S[SET_IUR];
    printf("%s: %lld bytes, %s, %ld random lines through the box (tau mean %.3g, max %.3g)\n", path, fsize,
           kind, L->n, L->tau_mean, L->tau_max);
    printf("  |dtau|: max %.4g  p99 %.4g  p50 %.4g  rms %.4g\n", L->st[M_TAU].max, L->st[M_TAU].p99,
           L->st[M_TAU].p50, L->st[M_TAU].rms);
    printf("  |dT|:   max %.4g  p99 %.4g  p50 %.4g  rms %.4g\n", L->st[M_T].max, L->st[M_T].p99,
           L->st[M_T].p50, L->st[M_T].rms);
    for (int b = 0; b < 4; b++)
        printf("  |dT| at incidence %2.0f-%2.0f deg: max %.4g  rms %.4g  (%ld rays)\n", edges[b],
               floor(edges[b + 1]), bmax[b], bcount[b] ? sqrt(bsum2[b] / (double)bcount[b]) : 0.0, bcount[b]);
    print_measures(L, M_THIN);
    const char *inside = in->profiles          ? "depth profiles"
                         : in->sketch_nodes[0] ? "the density sketch"
                                               : "shares of the chord";
    printf("%ld view rays (eye on the sphere of radius 2 box diagonals, aimed at a uniform point of the box; "
           "tau mean %.3g, max %.3g)\n",
           S[SET_VIEW].n, S[SET_VIEW].tau_mean, S[SET_VIEW].tau_max);
    print_measures(&S[SET_VIEW], M_TAU);
    printf("%ld rays from inside (origin uniform in the box, direction uniform; answered from %s; tau mean "
           "%.3g, max %.3g)\n",
           S[SET_INSIDE].n, inside, S[SET_INSIDE].tau_mean, S[SET_INSIDE].tau_max);
    print_measures(&S[SET_INSIDE], M_TAU);
    if (in->resident != VXT_RESIDENT_F32)
        printf("  tables held as %s: every value within |dtau| %.3g, |dT| %.3g of the file's\n",
               vxt_resident_name(in->resident), in->resident_max_dtau, in->resident_max_dt);
    printf("  time:   vxt %.1f ns/ray, exact %s %.1f ns/ray (one thread, best of 3, IUR lines)\n",
           1e9 * L->time_vxt / (double)L->n, scene ? "closed form" : "voxel integral",
           1e9 * L->time_ref / (double)L->n);
}

int cmd_eval(int argc, char **argv) {
    const char *path = NULL, *ref = NULL;
    long n = 100000, seed = 1, level = -1;
    int json = 0, resident = 0, lit = 0;
    volume_args va;
    volume_args_init(&va);
    const opt opts[] = {
        {"--reference", NULL, OPT_STRING, &ref, 0, 0, 0, NULL, NULL, NULL},
        {"--rays", NULL, OPT_LONG, &n, 1, 100000000, 0, NULL, NULL, NULL},
        {"--seed", NULL, OPT_LONG, &seed, 0, 2147483647, 0, NULL, NULL, NULL},
        {"--level", NULL, OPT_LONG, &level, 0, 64, 0, NULL, NULL, NULL},
        {"--json", NULL, OPT_SET, &json, 0, 0, 1, NULL, NULL, NULL},
        {"--half", NULL, OPT_SET, &resident, 0, 0, VXT_RESIDENT_F16, NULL, NULL, NULL},
        {"--resident", NULL, OPT_CHOICE, &resident, 0, 0, 0, NULL, parse_resident, "'f32', 'f16' or 'q8'"},
        {"--lit", NULL, OPT_SET, &lit, 0, 0, 1, NULL, NULL, NULL}};
    parse_args("eval", argc, argv, opts, sizeof opts / sizeof *opts, &va, &path, 1);
    if (!path || !ref)
        die_usage("%s", "usage: vxt eval FILE --reference SCENE [--rays N] [--seed S] [--level L] [--half | "
                        "--resident f32|f16|q8] "
                        "[--json] [--lit]");
    vxt_texture *t = open_or_die(path, resident);
    vxt_info in0 = {.struct_size = sizeof in0};
    vxt_texture_info(t, &in0);
    if (lit && !in0.radiance) {
        fprintf(stderr,
                "%s: eval --lit: %s has no radiance tables (bake it with --light DX DY DZ --radiance)\n",
                prog, path);
        return EXIT_USAGE;
    }
    input src;
    load_input(ref, &va, &src);
    vxt_lighting L; /* the file's light and emission, its sources checked before any work */
    if (lit) lit_lighting(&in0, &src, ref, &L);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    if (level >= in.level_count) {
        fprintf(stderr, "%s: eval: %s: --level %ld: the file has levels 0 .. %d\n", prog, path, level,
                in.level_count - 1);
        return 1;
    }
    rayset S[SETS];
    for (int k = 0; k < SETS; k++) {
        if (!alloc_set(&S[k], n, in.has_transform)) {
            fprintf(stderr, "%s: out of memory\n", prog);
            return 1;
        }
        /* rays in the texture's object space, where the reference lives; vxt
         * answers them in world space (tau does not change with the transform) */
        draw(k, seed, &in, &S[k]);
        for (long i = 0; i < n && in.has_transform; i++)
            tool_xform(in.object_to_world, S[k].o + 3 * i, S[k].d + 3 * i, S[k].ow + 3 * i, S[k].dw + 3 * i);
        answer(t, &src.src, level, k == SET_IUR ? 3 : 1, &S[k]);
        set_stats(&S[k]);
    }
    double bmax[4] = {0}, bsum2[4] = {0};
    long bcount[4] = {0};
    by_incidence(t, &S[SET_IUR], bmax, bsum2, bcount);
    struct stat fs;
    long long fsize = stat(path, &fs) == 0 ? (long long)fs.st_size : -1;
    if (json)
        print_json(path, fsize, &in, S, bmax, lit ? t : NULL, &L, &src.src);
    else
        print_text(path, fsize, &in, S, bmax, bsum2, bcount, src.scene != NULL);
    if (lit && !json) eval_lit(t, &L, &src.src, &S[SET_VIEW], 0);
    for (int k = 0; k < SETS; k++)
        free_set(&S[k]);
    free_input(&src);
    vxt_texture_free(t);
    return 0;
}
