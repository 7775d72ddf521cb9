/* Segments and rays from inside (issue "Segments and rays from inside"):
 * face-pair textures with depth profiles, a density sketch or neither, against the exact
 * integral and against a fixed-step march of the same field.
 *
 *   vxt_segments [--queries N] [--data DIR] [--cells N,N,...] [--disney-cells N,N,...]
 *                [--profile-error E]   (the knot budget in tau; default: the bake's)
 *                [--max-error E] [--sketch N] [--disney-sketch N]
 *   (coded tables within E, default flat; density sketch cells, default 32 / 64)
 *                [--svg DIR]   (accuracy against cost charts: cloud-segments.svg,
 *                               wdas_cloud-shadow-rays.svg)
 *
 * The demo cloud (examples/cloud.scene, closed form): random segments between
 * uniform points of the box, rays from uniform inside points in uniform
 * directions, and short segments (at most 1/20 of the box).  The Disney cloud
 * (--scale 0.05; exact cell-by-cell voxel integral): shadow rays from uniform
 * inside points toward one light direction, beside a march of the grid at 4
 * and 8 voxels a step.  Error: p99 and max |dT|; cost: ns a query (single
 * calls, and through vxt_trace_segment_batch; the march one at a time), one
 * thread, best of three passes.  Bytes: the file with and without profiles.
 * Results: docs/benchmarks.md "Segments and rays from inside". */
#include "svg.h"
#include "vxt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* p99 and max of n errors (sorts them). */
static void stats(double *e, size_t n, double *p99, double *max) {
    qsort(e, n, sizeof *e, cmp_double);
    *p99 = e[n * 99 / 100];
    *max = e[n - 1];
}

typedef struct query_set {
    size_t n;
    double *a, *b, *exact; /* segment a -> b (rays: b far beyond the box), exact tau */
} query_set;

static void unit_dir(uint64_t *r, double d[3]) {
    double z = 2 * vxt_random_uniform(r) - 1, phi = 6.283185307179586 * vxt_random_uniform(r);
    double s = sqrt(1 - z * z);
    d[0] = s * cos(phi);
    d[1] = s * sin(phi);
    d[2] = z;
}

static double seg_exact(const vxt_source *src, const double a[3], const double b[3]) {
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(l > 0)) return 0;
    double u[3] = {d[0] / l, d[1] / l, d[2] / l};
    return vxt_source_integrate(src, a, u, 0, l);
}

/* kind 0: segments between uniform points; 1: rays from inside in uniform
 * directions; 2: short segments; 3: shadow rays toward `light`. */
static void make_queries(const vxt_source *src, int kind, size_t n, const double light[3], query_set *q) {
    q->n = n;
    q->a = malloc(3 * n * sizeof(double));
    q->b = malloc(3 * n * sizeof(double));
    q->exact = malloc(n * sizeof(double));
    uint64_t r = 0x5e9 + (uint64_t)kind;
    double ext = 0;
    for (int k = 0; k < 3; k++)
        if (src->box_max[k] - src->box_min[k] > ext) ext = src->box_max[k] - src->box_min[k];
    for (size_t i = 0; i < n; i++) {
        double *a = q->a + 3 * i, *b = q->b + 3 * i, d[3];
        for (int k = 0; k < 3; k++)
            a[k] = src->box_min[k] + (src->box_max[k] - src->box_min[k]) * vxt_random_uniform(&r);
        if (kind == 0) {
            for (int k = 0; k < 3; k++)
                b[k] = src->box_min[k] + (src->box_max[k] - src->box_min[k]) * vxt_random_uniform(&r);
        } else {
            unit_dir(&r, d);
            if (kind == 3) memcpy(d, light, sizeof d);
            double len = kind == 2 ? ext / 20 * vxt_random_uniform(&r) : 4 * ext;
            for (int k = 0; k < 3; k++)
                b[k] = a[k] + len * d[k];
        }
        q->exact[i] = seg_exact(src, a, b);
    }
}

static void free_queries(query_set *q) {
    free(q->a);
    free(q->b);
    free(q->exact);
}

/* Error and cost of answering q with texture t (segments; *ns_batch: through
 * vxt_trace_segment_batch) or a march (t NULL, step > 0; *ns_batch 0). */
static void measure(const vxt_texture *t, const vxt_source *src, double step, const query_set *q, double *p99,
                    double *max, double *ns, double *ns_batch) {
    double *err = malloc(q->n * sizeof *err), *got = malloc(q->n * sizeof *got), best = 1e30, bbest = 1e30;
    for (int pass = 0; pass < 3 && t; pass++) {
        double t0 = now_s();
        vxt_trace_segment_batch(t, q->n, q->a, q->b, got, NULL);
        double dt = now_s() - t0;
        if (dt < bbest) bbest = dt;
    }
    *ns_batch = t ? 1e9 * bbest / (double)q->n : 0;
    for (int pass = 0; pass < 3; pass++) {
        double t0 = now_s();
        for (size_t i = 0; i < q->n; i++) {
            const double *a = q->a + 3 * i, *b = q->b + 3 * i;
            if (t) {
                got[i] = vxt_trace_segment(t, a, b, NULL);
            } else {
                double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
                double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                double u[3] = {d[0] / l, d[1] / l, d[2] / l};
                got[i] = l > 0 ? vxt_source_march(src, a, u, 0, l, step) : 0;
            }
        }
        double dt = now_s() - t0;
        if (dt < best) best = dt;
    }
    for (size_t i = 0; i < q->n; i++)
        err[i] = fabs(exp(-got[i]) - exp(-q->exact[i]));
    stats(err, q->n, p99, max);
    *ns = 1e9 * best / (double)q->n;
    free(err);
    free(got);
}

static double profile_error; /* --profile-error; 0: the bake's default */
static double max_error;     /* --max-error: coded tables (0: flat float32) */

/* What answers a segment's part of its chord. */
enum { CHORD_SHARE, PROFILES, SKETCH, MODES, LIGHT = MODES };
static const char *mode_name[MODES] = {"no (chord share)", "profiles", "sketch"};

static double disney_light[3]; /* the Disney cloud's light, for LIGHT bakes */
static const char *svg_dir;    /* --svg DIR: accuracy against cost charts */

/* Points of one chart: the march's, then the textures' (labelled). */
typedef struct chart_points {
    size_t nm, nt;
    double mx[8], my[8], tx[32], ty[32];
    char label[32][64];
    const char *tl[32];
} chart_points;

static void chart_texture(chart_points *c, double ns, double p99, const char *label) {
    if (c->nt >= 32) return;
    c->tx[c->nt] = ns;
    c->ty[c->nt] = p99;
    snprintf(c->label[c->nt], sizeof c->label[0], "%s", label);
    c->tl[c->nt] = c->label[c->nt];
    c->nt++;
}

static void chart_march(chart_points *c, double ns, double p99) {
    if (c->nm >= 8) return;
    c->mx[c->nm] = ns;
    c->my[c->nm++] = p99;
}

static void chart_write(const chart_points *c, const char *file, const char *title) {
    if (!svg_dir) return;
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", svg_dir, file);
    svg_series ser[2] = {{"march of the same field", c->nm, c->mx, c->my, NULL, 1},
                         {"vxt (tables + depth data)", c->nt, c->tx, c->ty, c->tl, 0}};
    svg_chart ch = {title, "ns a query (one thread, single calls)", "p99 |dT| vs exact", 1, 1, 0.01, "0.01"};
    if (svg_write(path, &ch, ser, 2) != 0) fprintf(stderr, "%s: cannot write\n", path);
}

static vxt_texture *bake(const vxt_source *src, int cells, int mode, int sketch, size_t *bytes) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_PAIRS;
    o.cells = cells;
    o.levels = 1;
    o.interp = VXT_INTERP_CUBIC;
    o.max_error = max_error;
    o.profiles = mode == PROFILES;
    o.profile_error = profile_error;
    o.sketch_cells = mode == SKETCH ? sketch : 0;
    o.light_cells = mode == LIGHT ? sketch : 0;
    memcpy(o.light_dir, disney_light, sizeof disney_light);
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_bake(src, &o, &t, &d) != VXT_OK) {
        fprintf(stderr, "bake: %s\n", d.message);
        exit(1);
    }
    void *buf = NULL;
    if (vxt_write_memory(t, &buf, bytes, &d) != VXT_OK) {
        fprintf(stderr, "write: %s\n", d.message);
        exit(1);
    }
    free(buf);
    return t;
}

static int parse_list(const char *s, int *v, int max) {
    int n = 0;
    while (*s && n < max) {
        v[n++] = atoi(s);
        const char *c = strchr(s, ',');
        if (!c) break;
        s = c + 1;
    }
    return n;
}

static void demo_cloud(const char *scene, const int *cells, int nc, int sketch, size_t n) {
    vxt_scene *s = NULL;
    vxt_diag d;
    if (vxt_scene_create(NULL, &s) != VXT_OK || vxt_scene_load(s, scene, &d) != VXT_OK) {
        fprintf(stderr, "%s: %s\n", scene, d.message);
        exit(1);
    }
    vxt_source src;
    vxt_source_from_scene(s, &src);
    static const char *names[3] = {"segments", "rays from inside", "short segments"};
    query_set q[3];
    for (int k = 0; k < 3; k++)
        make_queries(&src, k, n, NULL, &q[k]);
    static chart_points chart;
    printf("### Demo cloud (%zu queries of each kind; tables %s; sketch %d cells)\n\n", n,
           max_error > 0 ? "coded" : "flat float32", sketch);
    printf(
        "| cells | segments from | file bytes | queries | p99 \\|dT\\| | max \\|dT\\| | ns/query | batched "
        "|\n");
    printf("|---|---|---|---|---|---|---|---|\n");
    for (int c = 0; c < nc; c++)
        for (int m = PROFILES; m < PROFILES + MODES; m++) {
            size_t bytes;
            vxt_texture *t = bake(&src, cells[c], m % MODES, sketch, &bytes);
            for (int k = 0; k < 3; k++) {
                double p99, max, ns, nb;
                measure(t, &src, 0, &q[k], &p99, &max, &ns, &nb);
                printf("| %d | %s | %zu | %s | %.4f | %.4f | %.0f | %.0f |\n", cells[c], mode_name[m % MODES],
                       bytes, names[k], p99, max, ns, nb);
                char label[64];
                snprintf(label, sizeof label, "%d cells, %s", cells[c],
                         m % MODES == CHORD_SHARE ? "share" : mode_name[m % MODES]);
                if (k == 0) chart_texture(&chart, ns, p99, label);
            }
            vxt_texture_free(t);
        }
    for (int step = 2; step <= 8; step *= 2)
        for (int k = 0; k < 3; k++) {
            double p99, max, ns, nb;
            measure(NULL, &src, step / 128.0, &q[k], &p99, &max, &ns, &nb);
            printf("| march, step 1/%d of the box | - | - | %s | %.4f | %.4f | %.0f | - |\n", 128 / step,
                   names[k], p99, max, ns);
            if (k == 0) chart_march(&chart, ns, p99);
        }
    printf("\n");
    chart_write(&chart, "cloud-segments.svg", "Demo cloud: random segments inside the box");
    for (int k = 0; k < 3; k++)
        free_queries(&q[k]);
    vxt_scene_free(s);
}

static void disney_cloud(const char *data, const int *cells, int nc, int sketch, size_t n) {
    char path[1024];
    snprintf(path, sizeof path, "%s/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr", data);
    vxt_volume_options o;
    vxt_volume_options_init(&o);
    o.scale = 0.05;
    vxt_volume *v = NULL;
    vxt_diag d;
    if (vxt_volume_load_nrrd(path, &o, &v, &d) != VXT_OK) {
        fprintf(stderr, "%s: %s (skipping the Disney cloud)\n", path, d.message);
        return;
    }
    vxt_source src;
    vxt_source_from_volume(v, &src);
    uint32_t dims[3];
    double spacing[3], origin[3];
    vxt_volume_grid(v, dims, spacing, origin);
    double l = sqrt(0.99);
    disney_light[0] = 0.3 / l;
    disney_light[1] = 0.9 / l;
    disney_light[2] = 0.3 / l;
    query_set q;
    make_queries(&src, 3, n, disney_light, &q);
    static chart_points chart;
    printf("### Disney cloud, --scale 0.05 (%u x %u x %u voxels): %zu shadow rays toward (0.3, 0.9, 0.3)\n\n",
           dims[0], dims[1], dims[2], n);
    printf("| method | file bytes | p99 \\|dT\\| | max \\|dT\\| | ns/ray | batched "
           "|\n|---|---|---|---|---|---|\n");
    for (int c = 0; c < nc; c++)
        for (int m = PROFILES; m < PROFILES + MODES; m++) {
            size_t bytes;
            vxt_texture *t = bake(&src, cells[c], m % MODES, sketch, &bytes);
            double p99, max, ns, nb;
            measure(t, &src, 0, &q, &p99, &max, &ns, &nb);
            char what[32] = "sketch";
            if (m % MODES == SKETCH) snprintf(what, sizeof what, "sketch %d cells", sketch);
            printf("| pairs %d cells, %s | %zu | %.4f | %.4f | %.0f | %.0f |\n", cells[c],
                   m % MODES == SKETCH ? what : mode_name[m % MODES], bytes, p99, max, ns, nb);
            char label[64];
            snprintf(label, sizeof label, "%d cells, %s", cells[c],
                     m % MODES == CHORD_SHARE ? "share" : what);
            if (m % MODES == PROFILES) snprintf(label, sizeof label, "%d cells, profiles", cells[c]);
            chart_texture(&chart, ns, p99, label);
            vxt_texture_free(t);
        }
    /* light volumes toward the queries' light: coarser than the grid, and at its resolution */
    int lcells[2] = {(int)(dims[2] / 2), (int)dims[2] - 1};
    for (int c = 0; c < 2 && nc > 0; c++) {
        size_t bytes;
        vxt_texture *t = bake(&src, cells[0], LIGHT, lcells[c], &bytes);
        double p99, max, ns, nb;
        measure(t, &src, 0, &q, &p99, &max, &ns, &nb);
        printf("| pairs %d cells, light volume %d cells | %zu | %.4f | %.4f | %.0f | %.0f |\n", cells[0],
               lcells[c], bytes, p99, max, ns, nb);
        char label[64];
        snprintf(label, sizeof label, "light volume %d", lcells[c]);
        chart_texture(&chart, ns, p99, label);
        vxt_texture_free(t);
    }
    for (int step = 1; step <= 8; step *= 2) {
        double p99, max, ns, nb;
        measure(NULL, &src, step * spacing[0], &q, &p99, &max, &ns, &nb);
        printf("| march, %d voxel%s a step | - | %.4f | %.4f | %.0f | - |\n", step, step > 1 ? "s" : "", p99,
               max, ns);
        chart_march(&chart, ns, p99);
    }
    printf("\n");
    chart_write(&chart, "wdas_cloud-shadow-rays.svg",
                "Disney cloud: shadow rays from inside toward one light");
    free_queries(&q);
    vxt_volume_free(v);
}

int main(int argc, char **argv) {
    size_t n = 20000;
    const char *data = "../shared/data", *scene = "examples/cloud.scene";
    int cells[8] = {12, 16, 20}, nc = 3, dcells[8] = {16, 24, 32}, nd = 3, sketch = 32, dsketch = 64;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--queries") && i + 1 < argc)
            n = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--data") && i + 1 < argc)
            data = argv[++i];
        else if (!strcmp(argv[i], "--scene") && i + 1 < argc)
            scene = argv[++i];
        else if (!strcmp(argv[i], "--cells") && i + 1 < argc)
            nc = parse_list(argv[++i], cells, 8);
        else if (!strcmp(argv[i], "--disney-cells") && i + 1 < argc)
            nd = parse_list(argv[++i], dcells, 8);
        else if (!strcmp(argv[i], "--profile-error") && i + 1 < argc)
            profile_error = atof(argv[++i]);
        else if (!strcmp(argv[i], "--max-error") && i + 1 < argc)
            max_error = atof(argv[++i]);
        else if (!strcmp(argv[i], "--sketch") && i + 1 < argc)
            sketch = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--disney-sketch") && i + 1 < argc)
            dsketch = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--svg") && i + 1 < argc)
            svg_dir = argv[++i];
        else {
            fprintf(stderr, "usage: vxt_segments [--queries N] [--data DIR] [--scene FILE] [--cells N,N] "
                            "[--disney-cells N,N] [--profile-error E] [--max-error E] [--sketch N] "
                            "[--disney-sketch N] [--svg DIR]\n");
            return 2;
        }
    }
    if (n < 100) n = 100;
    demo_cloud(scene, cells, nc, sketch, n);
    disney_cloud(data, dcells, nd, dsketch, n);
    return 0;
}
