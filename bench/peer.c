/* vxt against the marches a user would write instead, on one voxel grid:
 * single and batched vxt_trace of .vxt files beside the dense tight march
 * (bench/march_dense.c) and NanoVDB (bench/march_nanovdb.cc, when built) at
 * fixed steps, on IUR lines (vxt eval's) and on camera rays; errors |dT|
 * against the grid's exact integral; ratios at equal p99 in one run, one
 * thread.  usage: vxt_peer VOLUME.nhdr|VOLUME.vdb|SCENE [--scale S] [--rays N] [--half] [--q8]
 *                 [--grid NAME] [--voxels N] FILE.vxt...
 * --half, --q8: every file again, its tables held as binary16, in 8 bits.
 * A scene is voxelized at N voxels along its longest edge (float32 at the
 * voxel centres, default 128): the grid a user who marches would ship, and
 * its exact integral the reference for every row, the files' too. */
#include "../tools/stats.h"
#include "peer_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* The dense march (family 0, skip on and off) or NanoVDB (family 1) at one step. */
static void march_row(const march_dense *g, const march_nano *nv, double step, int skip, const rays *R,
                      double *got, row *out) {
    double best = INFINITY;
    for (int pass = 0; pass < 3; pass++) {
        double t0 = tool_now_s();
        for (size_t i = 0; i < R->n; i++)
            got[i] = nv ? march_nano_tau(nv, R->o + 3 * i, R->d + 3 * i, step)
                        : march_dense_tau(g, R->o + 3 * i, R->d + 3 * i, step, skip);
        peer_now_best(&best, t0);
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
        peer_now_best(&best, t0);
    }
    out->family = batch ? 5 : 2;
    out->step = 0;
    snprintf(out->what, sizeof out->what, "%s, %s", name, batch ? "vxt_trace_batch" : "vxt_trace");
    errors(R, got, &out->p99, &out->max);
    out->ns = 1e9 * best / (double)R->n;
}

static void print_ratio(const row *rows, int nr, const row *v, int family, const char *name) {
    int bound;
    double c = peer_cost_at(rows, nr, family, v->p99, &bound);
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

static double reference(const vxt_volume *v, rays *R) {
    double best = INFINITY;
    for (int pass = 0; pass < 2; pass++) {
        double t0 = tool_now_s();
        for (size_t i = 0; i < R->n; i++)
            R->tau[i] = vxt_volume_integrate(v, R->o + 3 * i, R->d + 3 * i, 0, INFINITY);
        peer_now_best(&best, t0);
    }
    return 1e9 * best / (double)R->n;
}

int main(int argc, char **argv) {
    const char *vol = NULL, *grid = NULL;
    double scale = 1;
    int voxels = 128, q8 = 0, half = 0;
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
        else if (!strcmp(argv[i], "--q8"))
            q8 = 1;
        else if (!strcmp(argv[i], "--half"))
            half = 1;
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
            "[--half] [--q8] FILE.vxt...\n");
        return 2;
    }
    vxt_volume *v = peer_load(vol, scale, grid, voxels);
    march_dense g;
    if (!v || !peer_dense_of(v, &g)) return 1;
    march_nano *nv = march_nano_available() ? march_nano_create(&g) : NULL;
    int files = argc - first, nf = files * (1 + half + q8);
    vxt_texture **tex = calloc(nf ? nf : 1, sizeof *tex);
    char **names = calloc(nf ? nf : 1, sizeof *names);
    for (int f = 0; f < nf; f++) { /* every file as float32, then binary16 and q8 when asked */
        vxt_diag dg;
        vxt_open_options oo;
        vxt_open_options_init(&oo);
        int pass = f / (files ? files : 1);
        oo.resident = pass == 0 ? VXT_RESIDENT_F32 : pass == 1 && half ? VXT_RESIDENT_F16 : VXT_RESIDENT_Q8;
        const char *path = argv[first + f % files], *base = strrchr(path, '/');
        if (vxt_open_file(path, &oo, &tex[f], &dg) != VXT_OK) {
            fprintf(stderr, "%s\n", dg.message);
            return 1;
        }
        names[f] = malloc(strlen(path) + 16);
        sprintf(names[f], "%s%s", base ? base + 1 : path,
                oo.resident == VXT_RESIDENT_F16  ? " (binary16)"
                : oo.resident == VXT_RESIDENT_Q8 ? " (q8)"
                                                 : "");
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
    peer_camera_rays(lo, hi, &C);
    rays *sets[2] = {&C, &L};
    for (int s = 0; s < 2; s++)
        run_set(sets[s], &g, nv, tex, names, nf, reference(v, sets[s]));
    for (int f = 0; f < nf; f++) {
        vxt_texture_free(tex[f]);
        free(names[f]);
    }
    free(tex);
    free(names);
    free(L.o), free(L.d), free(L.tau), free(C.o), free(C.d), free(C.tau);
    march_nano_free(nv);
    march_dense_free(&g);
    vxt_volume_free(v);
    return 0;
}
