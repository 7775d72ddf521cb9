/* A lit lookup against the lit marches a renderer would write instead, on one
 * voxel grid and one directional light: vxt_trace of a file with radiance
 * tables (one lookup a ray: transmittance and the light scattered toward the
 * eye) beside (a) a march that samples the density and a light volume
 * (exact transmittance toward the light at every voxel centre, trilinear
 * between: what a renderer precomputes) at each step, and (b) a march that
 * casts a shadow-ray march toward the light at each step.  Both marches are
 * tight (inlined trilinear samplers, incremental positions, empty bricks
 * skipped, the ray stopped once T < 1e-4).  Camera rays (8 pinhole cameras,
 * scanline order, misses included); |dL| against the exact single-scattering
 * reference (vxt_source_lit, 256 steps, exact shadow rays); costs at equal
 * p99 |dL| in one run, one thread.
 * usage: vxt_lit_peer VOLUME.nhdr|VOLUME.vdb|SCENE [--scale S] [--grid NAME] [--voxels N] [--rays N]
 *                     [--light X Y Z] [--cells N] [--max-error E] [FILE.vxt]
 * Without FILE the table is baked here from the same voxels the marches read
 * (a scene's voxelized grid, not its analytic field), with --light, --cells
 * and --max-error; a FILE must have been baked with --light and --radiance
 * from the same volume. */
#include "../tools/stats.h"
#include "peer_common.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define T_STOP 1e-4 /* a march stops when so little light gets through */

/* The light volume of a lit march: T toward the light at each voxel centre. */
typedef struct light_job {
    const vxt_volume *v;
    const march_dense *g;
    const double *l;
    float *T;
    uint32_t next;
    pthread_mutex_t mu;
} light_job;

static void *light_worker(void *arg) {
    light_job *J = arg;
    const march_dense *g = J->g;
    for (;;) {
        pthread_mutex_lock(&J->mu);
        uint32_t z = J->next++;
        pthread_mutex_unlock(&J->mu);
        if (z >= g->n[2]) return NULL;
        for (uint32_t y = 0; y < g->n[1]; y++)
            for (uint32_t x = 0; x < g->n[0]; x++) {
                double p[3] = {g->org[0] + x * g->sp[0], g->org[1] + y * g->sp[1], g->org[2] + z * g->sp[2]};
                J->T[x + g->n[0] * (y + (size_t)g->n[1] * z)] =
                    (float)exp(-vxt_volume_integrate(J->v, p, J->l, 0, INFINITY));
            }
    }
}

static float *light_volume(const vxt_volume *v, const march_dense *g, const double l[3]) {
    light_job J = {.v = v, .g = g, .l = l, .T = malloc((size_t)g->n[0] * g->n[1] * g->n[2] * sizeof(float))};
    if (!J.T) return NULL;
    pthread_mutex_init(&J.mu, NULL);
    pthread_t tid;
    int two = pthread_create(&tid, NULL, light_worker, &J) == 0;
    light_worker(&J);
    if (two) pthread_join(tid, NULL);
    pthread_mutex_destroy(&J.mu);
    return J.T;
}

static inline float trilinear(const float *val, size_t sx, size_t sxy, int ix, int iy, int iz, float fx,
                              float fy, float fz) {
    const float *q = val + ix + iy * sx + iz * sxy;
    float c00 = q[0] + fx * (q[1] - q[0]), c10 = q[sx] + fx * (q[sx + 1] - q[sx]);
    float c01 = q[sxy] + fx * (q[sxy + 1] - q[sxy]), c11 = q[sxy + sx] + fx * (q[sxy + sx + 1] - q[sxy + sx]);
    float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    return c0 + fz * (c1 - c0);
}

/* The light scattered toward the eye along o + t d (unit d), unit colour,
 * albedo and phase: sum T (1 - e^-sigma h) T_light over midpoint samples
 * `step` voxels apart; T_light from the light volume lv, or (lv NULL) from a
 * shadow-ray march toward l at the same step from every sample. */
static double lit_march(const march_dense *g, const float *lv, const double l[3], const double o[3],
                        const double d[3], double step) {
    double t0, h;
    long steps;
    if (!march_dense_lattice(g, o, d, step, &t0, &h, &steps)) return 0;
    float x = (float)((o[0] + (t0 + 0.5 * h) * d[0] - g->org[0]) / g->sp[0]);
    float y = (float)((o[1] + (t0 + 0.5 * h) * d[1] - g->org[1]) / g->sp[1]);
    float z = (float)((o[2] + (t0 + 0.5 * h) * d[2] - g->org[2]) / g->sp[2]);
    const float dx = (float)(h * d[0] / g->sp[0]), dy = (float)(h * d[1] / g->sp[1]),
                dz = (float)(h * d[2] / g->sp[2]);
    const size_t sx = g->n[0], sxy = (size_t)g->n[0] * g->n[1], bsy = g->nb[0],
                 bsz = (size_t)g->nb[0] * g->nb[1];
    const int cx = (int)g->n[0] - 2, cy = (int)g->n[1] - 2, cz = (int)g->n[2] - 2;
    const float fh = (float)h;
    const float x0 = x, y0 = y, z0 = z;
    float T = 1, L = 0;
    for (long i = 0; i < steps && T > T_STOP; i++, x += dx, y += dy, z += dz) {
        int ix = (int)x, iy = (int)y, iz = (int)z;
        ix = ix > cx ? cx : ix < 0 ? 0 : ix;
        iy = iy > cy ? cy : iy < 0 ? 0 : iy;
        iz = iz > cz ? cz : iz < 0 ? 0 : iz;
        if (g->empty[(ix >> 3) + (iy >> 3) * bsy + (iz >> 3) * bsz]) { /* jump the empty brick */
            i += march_dense_brick_exit(x, y, z, dx, dy, dz) - 1;
            x = x0 + (float)i * dx, y = y0 + (float)i * dy, z = z0 + (float)i * dz; /* then one more step */
            continue;
        }
        float fx = x - (float)ix, fy = y - (float)iy, fz = z - (float)iz;
        float s = trilinear(g->v, sx, sxy, ix, iy, iz, fx, fy, fz);
        if (!(s > 0)) continue;
        float a = expf(-s * fh), tl;
        if (lv) {
            tl = trilinear(lv, sx, sxy, ix, iy, iz, fx, fy, fz);
        } else {
            double p[3] = {g->org[0] + x * g->sp[0], g->org[1] + y * g->sp[1], g->org[2] + z * g->sp[2]};
            tl = (float)exp(-march_dense_tau(g, p, l, step, 1));
        }
        L += T * (1 - a) * tl;
        T *= a;
    }
    return L;
}

/* p99 and max |dL| of `got` against `want` over n rays. */
static void lerrors(size_t n, const double *got, const double *want, double *p99, double *max) {
    double *e = malloc(n * sizeof *e);
    for (size_t i = 0; i < n; i++)
        e[i] = fabs(got[i] - want[i]);
    tool_errstats st;
    tool_errstats_compute(e, n, &st);
    *p99 = st.p99;
    *max = st.max;
    free(e);
}

typedef struct lit_setup {
    const march_dense *g;
    const float *lv;
    const double *l, *scale; /* scale: colour x albedo x phase of each ray */
} lit_setup;

/* A lit march (family 0: light volume; 1: shadow rays) at one step over the
 * first n rays. */
static void march_row(const lit_setup *S, int family, double step, const rays *R, size_t n, const double *ref,
                      double *got, row *out) {
    double best = INFINITY;
    for (int pass = 0; pass < (family ? 1 : 3); pass++) {
        double t0 = tool_now_s();
        for (size_t i = 0; i < n; i++)
            got[i] =
                S->scale[i] * lit_march(S->g, family ? NULL : S->lv, S->l, R->o + 3 * i, R->d + 3 * i, step);
        peer_now_best(&best, t0);
    }
    out->family = family;
    out->step = step;
    snprintf(out->what, sizeof out->what, "%s, %g voxel%s a step%s",
             family ? "lit march, a shadow-ray march a step" : "lit march, light volume", step,
             step == 1 ? "" : "s", n < R->n ? " (a tenth of the rays)" : "");
    lerrors(n, got, ref, &out->p99, &out->max);
    out->ns = 1e9 * best / (double)n;
}

static void file_row(const vxt_texture *t, const char *name, const rays *R, const double *ref, double *got,
                     row *out) {
    double best = INFINITY;
    for (int pass = 0; pass < 3; pass++) {
        double t0 = tool_now_s();
        for (size_t i = 0; i < R->n; i++) {
            vxt_hit h = {.struct_size = sizeof h};
            vxt_trace(t, R->o + 3 * i, R->d + 3 * i, &h);
            got[i] = h.radiance[0];
        }
        peer_now_best(&best, t0);
    }
    out->family = 2;
    out->step = 0;
    snprintf(out->what, sizeof out->what, "%.120s, vxt_trace with a hit", name);
    lerrors(R->n, got, ref, &out->p99, &out->max);
    out->ns = 1e9 * best / (double)R->n;
}

/* The exact reference on two threads: rays [lo, hi) each. */
typedef struct ref_job {
    const vxt_source *src;
    const vxt_lighting *L;
    const rays *R;
    double *out;
    size_t lo, hi;
} ref_job;

static void *ref_worker(void *arg) {
    ref_job *J = arg;
    for (size_t i = J->lo; i < J->hi; i++) {
        double rgb[3];
        vxt_source_lit(J->src, J->L, J->R->o + 3 * i, J->R->d + 3 * i, 0, INFINITY, 256, rgb);
        J->out[i] = rgb[0];
    }
    return NULL;
}

static void reference(const vxt_volume *v, const vxt_lighting *L, const rays *R, double *out) {
    vxt_source src;
    vxt_source_from_volume(v, &src);
    ref_job a = {&src, L, R, out, 0, R->n / 2}, b = {&src, L, R, out, R->n / 2, R->n};
    pthread_t tid;
    int two = pthread_create(&tid, NULL, ref_worker, &b) == 0;
    ref_worker(&a);
    if (two)
        pthread_join(tid, NULL);
    else
        ref_worker(&b);
}

static void print_ratio(const row *rows, int nr, const row *v, int family, const char *name) {
    int bound;
    double c = peer_cost_at(rows, nr, family, v->p99, &bound);
    if (isnan(c)) return;
    const char *b = bound < 0 ? "> " : bound > 0 ? "< " : "";
    printf("| %s | %s | %.4f | %.0f | %s%.0f | %s%.1fx |\n", v->what, name, v->p99, v->ns, b, c, b,
           c / v->ns);
}

typedef struct args {
    const char *vol, *grid, *file;
    double scale, light[3], max_error;
    int voxels, cells;
    size_t n;
} args;

static int parse(int argc, char **argv, args *a) {
    *a = (args){.scale = 1, .light = {0.3, 0.9, 0.3}, .voxels = 128, .cells = 16, .n = 40000};
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--scale") && i + 1 < argc)
            a->scale = atof(argv[++i]);
        else if (!strcmp(argv[i], "--rays") && i + 1 < argc)
            a->n = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--grid") && i + 1 < argc)
            a->grid = argv[++i];
        else if (!strcmp(argv[i], "--voxels") && i + 1 < argc)
            a->voxels = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--cells") && i + 1 < argc)
            a->cells = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--max-error") && i + 1 < argc)
            a->max_error = atof(argv[++i]);
        else if (!strcmp(argv[i], "--light") && i + 3 < argc)
            for (int k = 0; k < 3; k++)
                a->light[k] = atof(argv[++i]);
        else if (!a->vol)
            a->vol = argv[i];
        else
            a->file = argv[i];
    }
    if (a->vol && a->scale > 0 && a->n >= 10 * CAMERAS && a->voxels >= 2 && a->cells >= 1) return 1;
    fprintf(stderr, "usage: vxt_lit_peer VOLUME.nhdr|VOLUME.vdb|SCENE [--scale S] [--grid NAME] [--voxels N] "
                    "[--rays N] [--light X Y Z] [--cells N] [--max-error E] [FILE.vxt]\n");
    return 0;
}

/* The lit table: the file given, or baked from the marches' own voxels (its
 * name then into `name`, the bake's seconds into *secs); NULL with the message
 * printed. */
static vxt_texture *lit_table(const args *a, const vxt_volume *v, char *name, size_t nn, double *secs) {
    vxt_texture *t = NULL;
    vxt_diag dg;
    *secs = 0;
    if (a->file) {
        snprintf(name, nn, "%s", a->file);
        if (vxt_open_file(a->file, NULL, &t, &dg) == VXT_OK) return t;
        fprintf(stderr, "%s\n", dg.message);
        return NULL;
    }
    vxt_source src;
    vxt_source_from_volume(v, &src);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = a->cells;
    o.max_error = a->max_error;
    o.light_cells = 64;
    o.radiance = 1;
    memcpy(o.light_dir, a->light, sizeof o.light_dir);
    double tb = tool_now_s();
    if (vxt_bake(&src, &o, &t, &dg) != VXT_OK) {
        fprintf(stderr, "bake: %s\n", dg.message);
        return NULL;
    }
    *secs = tool_now_s() - tb;
    snprintf(name, nn, "baked here at %d cells%s", a->cells, a->max_error > 0 ? ", coded" : "");
    return t;
}

/* The rows (the two marches at every step, the table) and the ratios. */
static void report(const lit_setup *S, const vxt_texture *t, const char *name, const rays *R,
                   const double *ref) {
    static const double steps[] = {0.25, 0.5, 1, 2, 4, 8, 16};
    row rows[MAX_ROWS];
    int nr = 0;
    double *got = malloc(R->n * sizeof *got);
    for (size_t s = 0; s < sizeof steps / sizeof *steps; s++)
        march_row(S, 0, steps[s], R, R->n, ref, got, &rows[nr++]);
    for (size_t s = 2; s < sizeof steps / sizeof *steps; s++) /* a tenth of the rays: it costs steps^2 */
        march_row(S, 1, steps[s], R, R->n / 10, ref, got, &rows[nr++]);
    const char *base = strrchr(name, '/');
    file_row(t, base ? base + 1 : name, R, ref, got, &rows[nr++]);
    free(got);
    printf("%s: %zu rays, |dL| (light colour units) against the exact reference, one thread, best of 3\n\n",
           R->name, R->n);
    printf("| answer | p99 \\|dL\\| | max \\|dL\\| | ns/ray |\n|---|---|---|---|\n");
    for (int i = 0; i < nr; i++)
        printf("| %s | %.4f | %.3f | %.0f |\n", rows[i].what, rows[i].p99, rows[i].max, rows[i].ns);
    printf(
        "\nAt equal p99 |dL| (a march's cost interpolated log-log between the steps either side of vxt's;\n"
        "`>`: no step is as accurate, the finest step's cost; `<`: every step is, the coarsest's):\n\n");
    printf("| vxt | against | vxt p99 | vxt ns | march ns at that p99 | vxt speed-up "
           "|\n|---|---|---|---|---|---|\n");
    print_ratio(rows, nr, &rows[nr - 1], 0, "lit march with a light volume");
    print_ratio(rows, nr, &rows[nr - 1], 1, "lit march with shadow-ray marches");
    printf("\n");
}

/* Colour x albedo x phase of each ray's direction. */
static double *ray_scales(const vxt_info *in, const rays *R) {
    double *sc = malloc(R->n * sizeof *sc);
    for (size_t i = 0; sc && i < R->n; i++) {
        const double *d = R->d + 3 * i, *l = in->light_dir;
        sc[i] = in->light_color[0] * in->albedo[0] *
                vxt_phase_hg(in->phase_g, l[0] * d[0] + l[1] * d[1] + l[2] * d[2]);
    }
    return sc;
}

int main(int argc, char **argv) {
    args a;
    if (!parse(argc, argv, &a)) return 2;
    vxt_volume *v = peer_load(a.vol, a.scale, a.grid, a.voxels);
    march_dense g;
    if (!v || !peer_dense_of(v, &g)) return 1;
    char name[160];
    double t_bake;
    vxt_texture *t = lit_table(&a, v, name, sizeof name, &t_bake);
    if (!t) return 1;
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    if (!in.radiance) {
        fprintf(stderr, "%s: no radiance tables (bake it with --light and --radiance)\n", name);
        return 1;
    }
    vxt_lighting L;
    vxt_lighting_init(&L);
    memcpy(L.dir, in.light_dir, sizeof L.dir);
    memcpy(L.color, in.light_color, sizeof L.color);
    memcpy(L.albedo, in.albedo, sizeof L.albedo);
    L.phase_g = in.phase_g;
    double lo[3], hi[3];
    vxt_volume_bounds(v, lo, hi);
    rays R = {"camera rays (8 pinhole cameras 2 box diagonals out, scanline order, misses included)", a.n,
              malloc(3 * a.n * sizeof(double)), malloc(3 * a.n * sizeof(double)), NULL};
    peer_camera_rays(lo, hi, &R);
    double *ref = malloc(R.n * sizeof *ref), t0 = tool_now_s();
    float *lv = light_volume(v, &g, in.light_dir);
    double t_light = tool_now_s() - t0;
    t0 = tool_now_s();
    reference(v, &L, &R, ref);
    double t_ref = tool_now_s() - t0;
    lit_setup S = {&g, lv, in.light_dir, ray_scales(&in, &R)};
    void *mem = NULL;
    size_t bytes = 0;
    if (vxt_write_memory(t, &mem, &bytes, NULL) == VXT_OK) free(mem);
    printf(
        "%s, scale %g: %u x %u x %u voxels (dense float32 %zu bytes, its light volume as many); the table: "
        "%s, "
        "%zu bytes; light (%.3f, %.3f, %.3f); the march's light volume %.1f s, the table's bake %.1f s, the "
        "reference %.1f s to compute (2 threads)\n\n",
        a.vol, a.scale, g.n[0], g.n[1], g.n[2], march_dense_bytes(&g), name, bytes, in.light_dir[0],
        in.light_dir[1], in.light_dir[2], t_light, t_bake, t_ref);
    report(&S, t, name, &R, ref);
    free(ref), free((double *)S.scale), free(lv), free(R.o), free(R.d);
    vxt_texture_free(t);
    march_dense_free(&g);
    vxt_volume_free(v);
    return 0;
}
