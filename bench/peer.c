/* vxt against the marches a user would write instead, on one voxel grid:
 * single and batched vxt_trace of .vxt files beside the dense tight march
 * (bench/march_dense.c) and NanoVDB (bench/march_nanovdb.cc, when built) at
 * fixed steps, on IUR lines (vxt eval's) and on camera rays; errors |dT|
 * against the grid's exact integral; ratios at equal p99 in one run, one
 * thread.  usage: vxt_peer VOLUME.nhdr|VOLUME.vdb|SCENE [--scale S] [--rays N]
 *                 [--grid NAME] [--voxels N] FILE.vxt...
 * A scene is voxelized at N voxels along its longest edge (float32 at the
 * voxel centres, default 128): the grid a user who marches would ship, and
 * its exact integral the reference for every row, the files' too. */
#include "../tools/stats.h"
#include "march.h"
#include "vxt.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_ROWS 64
#define CAMERAS  8

typedef struct rays {
    const char *name;
    size_t n;
    double *o, *d, *tau; /* tau: the exact integral */
} rays;

typedef struct row {
    char what[160];
    int family; /* 0 dense march (with and without the brick skip), 1 NanoVDB, 2 vxt_trace, 5 its batch */
    double step, p99, max, ns;
} row;

/* p99 and max |dT| of answers `got` against the rays' exact integrals. */
static void errors(const rays *R, const double *got, double *p99, double *max) {
    double *e = malloc(R->n * sizeof *e);
    for (size_t i = 0; i < R->n; i++)
        e[i] = fabs(exp(-got[i]) - exp(-R->tau[i]));
    tool_errstats st;
    tool_errstats_compute(e, R->n, &st);
    *p99 = st.p99;
    *max = st.max;
    free(e);
}

/* CAMERAS pinhole cameras 2 box diagonals from the centre, aimed at it, each
 * a square image whose field of view holds the box's bounding sphere; rays in
 * scanline order, as a renderer shoots them. */
static void camera_rays(const double lo[3], const double hi[3], rays *R) {
    size_t w = (size_t)sqrt((double)R->n / CAMERAS);
    R->n = CAMERAS * w * w;
    double c[3], diag = 0;
    for (int a = 0; a < 3; a++) {
        c[a] = 0.5 * (lo[a] + hi[a]);
        diag += (hi[a] - lo[a]) * (hi[a] - lo[a]);
    }
    diag = sqrt(diag);
    uint64_t rng = 7;
    size_t k = 0;
    for (int cam = 0; cam < CAMERAS; cam++) {
        double z = 2 * vxt_random_uniform(&rng) - 1, ph = 6.283185307179586 * vxt_random_uniform(&rng);
        double s = sqrt(1 - z * z), f[3] = {-s * cos(ph), -s * sin(ph), -z}; /* forward */
        double eye[3] = {c[0] - 2 * diag * f[0], c[1] - 2 * diag * f[1], c[2] - 2 * diag * f[2]};
        double up0[3] = {fabs(f[2]) < 0.9 ? 0 : 1, 0, fabs(f[2]) < 0.9 ? 1 : 0}, r[3], u[3];
        r[0] = f[1] * up0[2] - f[2] * up0[1];
        r[1] = f[2] * up0[0] - f[0] * up0[2];
        r[2] = f[0] * up0[1] - f[1] * up0[0];
        double rl = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        for (int a = 0; a < 3; a++)
            r[a] /= rl;
        u[0] = r[1] * f[2] - r[2] * f[1];
        u[1] = r[2] * f[0] - r[0] * f[2];
        u[2] = r[0] * f[1] - r[1] * f[0];
        double half = tan(asin(0.5 / 2.0)); /* the sphere of radius diag/2 seen from 2 diag */
        for (size_t py = 0; py < w; py++)
            for (size_t px = 0; px < w; px++, k++) {
                double sx = half * (2 * (px + 0.5) / w - 1), sy = half * (2 * (py + 0.5) / w - 1), l = 0;
                double *o = R->o + 3 * k, *d = R->d + 3 * k;
                for (int a = 0; a < 3; a++) {
                    o[a] = eye[a];
                    d[a] = f[a] + sx * r[a] + sy * u[a];
                    l += d[a] * d[a];
                }
                for (int a = 0; a < 3; a++)
                    d[a] /= sqrt(l);
            }
    }
}

static double now_best(double *best, double t0) {
    double el = tool_now_s() - t0;
    if (el < *best) *best = el;
    return el;
}

/* The dense march (family 0, skip on and off) or NanoVDB (family 1) at one step. */
static void march_row(const march_dense *g, const march_nano *nv, double step, int skip, const rays *R,
                      double *got, row *out) {
    double best = INFINITY;
    for (int pass = 0; pass < 3; pass++) {
        double t0 = tool_now_s();
        for (size_t i = 0; i < R->n; i++)
            got[i] = nv ? march_nano_tau(nv, R->o + 3 * i, R->d + 3 * i, step)
                        : march_dense_tau(g, R->o + 3 * i, R->d + 3 * i, step, skip);
        now_best(&best, t0);
    }
    out->family = nv ? 1 : 0; /* with and without the skip: the cheaper counts */
    out->step = step;
    snprintf(out->what, sizeof out->what, "%s, %g voxel%s a step",
             nv     ? "NanoVDB march"
             : skip ? "dense march"
                    : "dense march, no brick skip",
             step, step == 1 ? "" : "s");
    errors(R, got, &out->p99, &out->max);
    out->ns = 1e9 * best / (double)R->n;
}

/* vxt_trace (batch 0) or vxt_trace_batch (1) of one file. */
static void file_row(const vxt_texture *t, const char *name, int batch, const rays *R, double *got,
                     row *out) {
    double best = INFINITY;
    for (int pass = 0; pass < 3; pass++) {
        double t0 = tool_now_s();
        if (batch)
            vxt_trace_batch(t, R->n, R->o, R->d, got, NULL);
        else
            for (size_t i = 0; i < R->n; i++)
                got[i] = vxt_trace(t, R->o + 3 * i, R->d + 3 * i, NULL);
        now_best(&best, t0);
    }
    out->family = batch ? 5 : 2;
    out->step = 0;
    snprintf(out->what, sizeof out->what, "%s, %s", name, batch ? "vxt_trace_batch" : "vxt_trace");
    errors(R, got, &out->p99, &out->max);
    out->ns = 1e9 * best / (double)R->n;
}

/* A march row with a cheaper one of its family at the same step (the dense
 * march with and without the skip: their p99 differ in the last digits). */
static int slower_twin(const row *rows, int nr, const row *r) {
    for (int i = 0; i < nr; i++)
        if (&rows[i] != r && rows[i].family == r->family && rows[i].step == r->step && rows[i].ns < r->ns)
            return 1;
    return 0;
}

/* The cost of a march family at p99 `p` (log-log between the steps that
 * bracket it); *bound: -1 when no step is that accurate (the finest step's
 * cost, a lower bound), +1 when every step is (the coarsest's, an upper bound). */
static double cost_at(const row *rows, int nr, int family, double p, int *bound) {
    const row *fine = NULL, *coarse = NULL;
    for (int i = 0; i < nr; i++) {
        const row *r = &rows[i];
        if (r->family != family || slower_twin(rows, nr, r)) continue;
        if (r->p99 <= p && (!fine || r->ns < fine->ns)) fine = r; /* the cheapest accurate enough */
        if (r->p99 > p && (!coarse || r->p99 < coarse->p99 || (r->p99 == coarse->p99 && r->ns < coarse->ns)))
            coarse = r; /* the most accurate too coarse, the cheaper of equals */
    }
    *bound = 0;
    if (!fine) {
        *bound = -1;
        return coarse ? coarse->ns : NAN;
    }
    if (!coarse || coarse->ns >= fine->ns || !(fine->p99 > 0)) {
        *bound = coarse ? 0 : 1;
        return fine->ns;
    }
    double s = (log(p) - log(fine->p99)) / (log(coarse->p99) - log(fine->p99));
    return exp(log(fine->ns) + s * (log(coarse->ns) - log(fine->ns)));
}

static void print_ratio(const row *rows, int nr, const row *v, int family, const char *name) {
    int bound;
    double c = cost_at(rows, nr, family, v->p99, &bound);
    if (isnan(c)) return;
    printf("| %s | %s | %.4f | %.0f | %s%.0f | %s%.2fx |\n", v->what, name, v->p99, v->ns,
           bound < 0   ? "> "
           : bound > 0 ? "< "
                       : "",
           c,
           bound < 0   ? "> "
           : bound > 0 ? "< "
                       : "",
           c / v->ns);
}

static void run_set(const rays *R, const march_dense *g, const march_nano *nv, vxt_texture **tex,
                    char **names, int nf, double ns_ref) {
    /* steps up to a quarter of the longest edge: fine grids need coarse steps to meet vxt's error */
    static const double steps[] = {0.25, 0.5, 1, 2, 4, 8, 16, 32, 64};
    uint32_t edge = g->n[0] > g->n[1] ? g->n[0] : g->n[1];
    edge = edge > g->n[2] ? edge : g->n[2];
    row rows[MAX_ROWS];
    int nr = 0;
    double *got = malloc(R->n * sizeof *got);
    for (size_t s = 0; s < sizeof steps / sizeof *steps && steps[s] <= edge / 4.0; s++) {
        march_row(g, NULL, steps[s], 1, R, got, &rows[nr++]);
        if (steps[s] >= 1) march_row(g, NULL, steps[s], 0, R, got, &rows[nr++]);
        if (nv) march_row(g, nv, steps[s], 0, R, got, &rows[nr++]);
    }
    for (int f = 0; f < nf && nr + 2 <= MAX_ROWS; f++)
        for (int b = 0; b < 2; b++)
            file_row(tex[f], names[f], b, R, got, &rows[nr++]);
    printf("%s: %zu rays, |dT| against the exact integral of the grid, one thread, best of 3\n\n", R->name,
           R->n);
    printf("| answer | p99 \\|dT\\| | max \\|dT\\| | ns/ray |\n|---|---|---|---|\n");
    printf("| exact integral of the grid | 0 | 0 | %.0f |\n", ns_ref);
    for (int i = 0; i < nr; i++)
        printf("| %s | %.4f | %.3f | %.0f |\n", rows[i].what, rows[i].p99, rows[i].max, rows[i].ns);
    printf("\nAt equal p99 (a march's cost interpolated log-log between the steps either side of vxt's p99;\n"
           "`>`: no step is as accurate, the finest step's cost; `<`: every step is, the coarsest's):\n\n");
    printf("| vxt | against | vxt p99 | vxt ns | march ns at that p99 | vxt speed-up "
           "|\n|---|---|---|---|---|---|\n");
    for (int i = 0; i < nr; i++) {
        if (rows[i].family != 2 && rows[i].family != 5) continue;
        print_ratio(rows, nr, &rows[i], 0, "dense march");
        if (nv) print_ratio(rows, nr, &rows[i], 1, "NanoVDB march");
    }
    printf("\n");
    free(got);
}

typedef struct vox_job {
    const vxt_scene *sc;
    uint32_t n[3];
    double org[3], sp[3];
    float *val;
    uint32_t next; /* the next z slab, under mu */
    pthread_mutex_t mu;
} vox_job;

static void *vox_worker(void *arg) {
    vox_job *J = arg;
    for (;;) {
        pthread_mutex_lock(&J->mu);
        uint32_t z = J->next++;
        pthread_mutex_unlock(&J->mu);
        if (z >= J->n[2]) return NULL;
        for (uint32_t y = 0; y < J->n[1]; y++)
            for (uint32_t x = 0; x < J->n[0]; x++) {
                double p[3] = {J->org[0] + x * J->sp[0], J->org[1] + y * J->sp[1], J->org[2] + z * J->sp[2]};
                J->val[x + J->n[0] * (y + (size_t)J->n[1] * z)] = (float)vxt_scene_density(J->sc, p);
            }
    }
}

/* A scene's density at the centres of N voxels along its box's longest edge
 * (proportionally on the others), float32, sampled on two threads. */
static vxt_volume *voxelize(const char *path, int N) {
    vxt_scene *sc = NULL;
    vxt_diag dg;
    if (vxt_scene_create(NULL, &sc) != VXT_OK || vxt_scene_load(sc, path, &dg) != VXT_OK) {
        fprintf(stderr, "%s\n", dg.message);
        vxt_scene_free(sc);
        return NULL;
    }
    vox_job J = {.sc = sc, .next = 0};
    double lo[3], hi[3];
    vxt_scene_box(sc, lo, hi);
    double e = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2])), h = e / N;
    for (int a = 0; a < 3; a++) {
        J.n[a] = (uint32_t)fmax(2, lround((hi[a] - lo[a]) / h));
        J.sp[a] = (hi[a] - lo[a]) / J.n[a];
        J.org[a] = lo[a] + 0.5 * J.sp[a];
    }
    size_t total = (size_t)J.n[0] * J.n[1] * J.n[2];
    J.val = malloc(total * sizeof *J.val);
    if (!J.val) return NULL;
    pthread_mutex_init(&J.mu, NULL);
    pthread_t tid;
    int two = pthread_create(&tid, NULL, vox_worker, &J) == 0;
    vox_worker(&J);
    if (two) pthread_join(tid, NULL);
    pthread_mutex_destroy(&J.mu);
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vxt_volume *v = NULL;
    vxt_result r =
        vxt_volume_create(J.n, VXT_VOXEL_F32, 0, J.val, total * sizeof *J.val, J.sp, J.org, &vo, &v, &dg);
    free(J.val);
    vxt_scene_free(sc);
    if (r != VXT_OK) fprintf(stderr, "%s: %s\n", path, dg.message);
    return r == VXT_OK ? v : NULL;
}

static vxt_volume *load(const char *path, double scale, const char *grid, int voxels) {
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vo.scale = scale;
    vxt_volume *v = NULL;
    vxt_diag dg;
    const char *dot = strrchr(path, '.');
    if (dot && !strcmp(dot, ".scene")) return voxelize(path, voxels);
    vxt_result r = dot && !strcmp(dot, ".vdb") ? vxt_volume_load_vdb(path, grid, &vo, &v, &dg)
                                               : vxt_volume_load_nrrd(path, &vo, &v, &dg);
    if (r != VXT_OK) {
        fprintf(stderr, "%s\n", dg.message);
        return NULL;
    }
    double m[12];
    if (vxt_volume_transform(v, m)) {
        fprintf(stderr, "%s: a volume under a transform is not marched here\n", path);
        vxt_volume_free(v);
        return NULL;
    }
    return v;
}

/* The volume's voxels as the dense grid both marches read. */
static int dense_of(const vxt_volume *v, march_dense *g) {
    uint32_t n[3];
    double sp[3], org[3];
    vxt_volume_grid(v, n, sp, org);
    size_t total = (size_t)n[0] * n[1] * n[2];
    float *val = malloc(total * sizeof *val);
    if (!val) return 0;
    for (size_t i = 0; i < total; i++) {
        size_t x = i % n[0], y = i / n[0] % n[1], z = i / ((size_t)n[0] * n[1]);
        double p[3] = {org[0] + x * sp[0], org[1] + y * sp[1], org[2] + z * sp[2]};
        val[i] = (float)vxt_volume_density(v, p); /* exact at a centre */
    }
    if (march_dense_init(g, n, org, sp, val)) return 1;
    free(val);
    return 0;
}

static double reference(const vxt_volume *v, rays *R) {
    double best = INFINITY;
    for (int pass = 0; pass < 2; pass++) {
        double t0 = tool_now_s();
        for (size_t i = 0; i < R->n; i++)
            R->tau[i] = vxt_volume_integrate(v, R->o + 3 * i, R->d + 3 * i, 0, INFINITY);
        now_best(&best, t0);
    }
    return 1e9 * best / (double)R->n;
}

int main(int argc, char **argv) {
    const char *vol = NULL, *grid = NULL;
    double scale = 1;
    int voxels = 128;
    size_t n = 100000;
    int first = argc;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--scale") && i + 1 < argc)
            scale = atof(argv[++i]);
        else if (!strcmp(argv[i], "--rays") && i + 1 < argc)
            n = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--grid") && i + 1 < argc)
            grid = argv[++i];
        else if (!strcmp(argv[i], "--voxels") && i + 1 < argc)
            voxels = atoi(argv[++i]);
        else if (!vol)
            vol = argv[i];
        else {
            first = i;
            break;
        }
    }
    if (!vol || !(scale > 0) || n < CAMERAS || voxels < 2) {
        fprintf(
            stderr,
            "usage: vxt_peer VOLUME.nhdr|VOLUME.vdb|SCENE [--scale S] [--rays N] [--grid NAME] [--voxels N] "
            "FILE.vxt...\n");
        return 2;
    }
    vxt_volume *v = load(vol, scale, grid, voxels);
    march_dense g;
    if (!v || !dense_of(v, &g)) return 1;
    march_nano *nv = march_nano_available() ? march_nano_create(&g) : NULL;
    int nf = argc - first;
    vxt_texture **tex = calloc(nf ? nf : 1, sizeof *tex);
    for (int f = 0; f < nf; f++) {
        vxt_diag dg;
        if (vxt_open_file(argv[first + f], NULL, &tex[f], &dg) != VXT_OK) {
            fprintf(stderr, "%s\n", dg.message);
            return 1;
        }
        const char *base = strrchr(argv[first + f], '/');
        argv[first + f] = base ? (char *)base + 1 : argv[first + f];
    }
    double lo[3], hi[3];
    vxt_volume_bounds(v, lo, hi);
    printf("%s, scale %g: %u x %u x %u voxels; dense float32 grid %zu bytes", vol, scale, g.n[0], g.n[1],
           g.n[2], march_dense_bytes(&g));
    if (nv) printf(", NanoVDB FloatGrid %zu bytes", march_nano_bytes(nv));
    printf("\n\n");
    rays L = {"IUR lines (vxt eval's, seed 1)", n, malloc(3 * n * sizeof(double)),
              malloc(3 * n * sizeof(double)), malloc(n * sizeof(double))};
    rays C = {"camera rays (8 pinhole cameras 2 box diagonals out, scanline order, misses included)", n,
              malloc(3 * n * sizeof(double)), malloc(3 * n * sizeof(double)), malloc(n * sizeof(double))};
    uint64_t rng = 1 * 0x9E3779B97F4A7C15ull + 12345; /* vxt eval --seed 1 */
    for (size_t i = 0; i < n; i++)
        vxt_random_line(&rng, lo, hi, L.o + 3 * i, L.d + 3 * i);
    camera_rays(lo, hi, &C);
    rays *sets[2] = {&C, &L};
    for (int s = 0; s < 2; s++)
        run_set(sets[s], &g, nv, tex, argv + first, nf, reference(v, sets[s]));
    for (int f = 0; f < nf; f++)
        vxt_texture_free(tex[f]);
    free(tex);
    free(L.o), free(L.d), free(L.tau), free(C.o), free(C.d), free(C.tau);
    march_nano_free(nv);
    march_dense_free(&g);
    vxt_volume_free(v);
    return 0;
}
