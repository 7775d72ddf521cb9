/* What single scattering leaves out: the radiance tables (format-spec 16) hold
 * the light of one directional light scattered once, and a real cloud is
 * bright because light scatters many times.  This Monte Carlo path tracer
 * measures the rest on a voxel volume: delta tracking against the grid's
 * largest density (trilinear densities never exceed it), next-event
 * estimation of the light at every collision with the light's transmittance
 * integrated exactly (vxt_volume_integrate), new directions drawn from the
 * phase function (isotropic or Henyey-Greenstein), scored by scattering
 * order on the camera rays of vxt render's pinhole.  Order 1 is checked
 * against the exact single-scattering reference (vxt_source_lit) on the same
 * rays.  Units as vxt's: light colour 1, phase scaled so isotropic is 1.
 * usage: vxt_ms_reference VOLUME [--grid NAME] [--scale S] [--light X Y Z]
 *        [--albedo A] [--phase-g G] [--eye X Y Z] [--at X Y Z] [--fov DEG]
 *        [--size W H] [--spp N] [--bounces K] [--threads N] */
#include "vxt.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_ORDERS 256
#define PI         3.14159265358979323846

typedef struct ms_args {
    const char *path, *grid;
    double scale, light[3], albedo, g, eye[3], at[3], fov;
    int w, h, spp, bounces, threads;
} ms_args;

typedef struct ms_view {
    const ms_args *a;
    const vxt_volume *vol;
    vxt_source src;
    double lo[3], hi[3], l[3], maj, fwd[3], right[3], up[3], tanh;
    double *order;  /* w * h * bounces: each pixel's radiance by scattering order */
    double *single; /* w * h: the exact single scattering */
    double *alpha;  /* w * h: 1 - T of the pixel's ray */
    int next_row;
    pthread_mutex_t mu;
} ms_view;

static void norm3(double v[3]) {
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; k++)
        v[k] /= l;
}

static void cross3(const double a[3], const double b[3], double o[3]) {
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* The ray's parameter interval inside the box, from s >= 0 (0: none). */
static int clip(const ms_view *V, const double o[3], const double d[3], double *t0, double *t1) {
    double a = 0, b = INFINITY;
    for (int k = 0; k < 3; k++) {
        if (d[k] == 0) {
            if (o[k] < V->lo[k] || o[k] > V->hi[k]) return 0;
            continue;
        }
        double s0 = (V->lo[k] - o[k]) / d[k], s1 = (V->hi[k] - o[k]) / d[k];
        a = fmax(a, fmin(s0, s1));
        b = fmin(b, fmax(s0, s1));
    }
    *t0 = a;
    *t1 = b;
    return b > a;
}

/* A direction whose cosine to d is Henyey-Greenstein distributed (g = 0: uniform). */
static void sample_dir(double g, const double d[3], uint64_t *rng, double out[3]) {
    double u = vxt_random_uniform(rng), c;
    if (fabs(g) < 1e-6) {
        c = 1 - 2 * u;
    } else {
        double s = (1 - g * g) / (1 - g + 2 * g * u);
        c = (1 + g * g - s * s) / (2 * g);
    }
    c = c > 1 ? 1 : c < -1 ? -1 : c;
    double sn = sqrt(1 - c * c), ph = 2 * PI * vxt_random_uniform(rng);
    double t[3] = {fabs(d[0]) < 0.9 ? 1 : 0, fabs(d[0]) < 0.9 ? 0 : 1, 0}, b1[3], b2[3];
    cross3(d, t, b1);
    norm3(b1);
    cross3(d, b1, b2);
    for (int k = 0; k < 3; k++)
        out[k] = c * d[k] + sn * (cos(ph) * b1[k] + sin(ph) * b2[k]);
    norm3(out);
}

/* The next real collision along o + s d inside the box (delta tracking): 1 and p. */
static int collide(const ms_view *V, const double o[3], const double d[3], uint64_t *rng, double p[3]) {
    double t0, t1;
    if (!clip(V, o, d, &t0, &t1)) return 0;
    for (double t = t0;;) {
        t -= log(1 - vxt_random_uniform(rng)) / V->maj;
        if (t >= t1) return 0;
        for (int k = 0; k < 3; k++)
            p[k] = o[k] + t * d[k];
        if (vxt_random_uniform(rng) * V->maj < vxt_volume_density(V->vol, p)) return 1;
    }
}

/* One path from the eye along d: each collision's light from the light source,
 * added to score[order - 1]. */
static void path(const ms_view *V, const double d0[3], uint64_t *rng, double *score) {
    const ms_args *a = V->a;
    double o[3], d[3], p[3], w = 1;
    memcpy(o, a->eye, sizeof o);
    memcpy(d, d0, sizeof d);
    for (int k = 0; k < a->bounces && collide(V, o, d, rng, p); k++) {
        double t0, t1;
        double tl = clip(V, p, V->l, &t0, &t1) ? vxt_volume_integrate(V->vol, p, V->l, 0, t1) : 0;
        /* the light travels along -l and leaves along -d: their cosine is l . d */
        double mu = V->l[0] * d[0] + V->l[1] * d[1] + V->l[2] * d[2];
        score[k] += w * a->albedo * vxt_phase_hg(a->g, mu) * exp(-tl);
        w *= a->albedo;
        double nd[3];
        sample_dir(a->g, d, rng, nd);
        memcpy(o, p, sizeof o);
        memcpy(d, nd, sizeof d);
    }
}

static void pixel_dir(const ms_view *V, int x, int y, double d[3]) {
    const ms_args *a = V->a;
    double sx = (2 * (x + 0.5) / a->w - 1) * V->tanh * a->w / a->h, sy = (1 - 2 * (y + 0.5) / a->h) * V->tanh;
    for (int k = 0; k < 3; k++)
        d[k] = V->fwd[k] + sx * V->right[k] + sy * V->up[k];
    norm3(d);
}

static void row(ms_view *V, int y) {
    const ms_args *a = V->a;
    vxt_lighting L;
    vxt_lighting_init(&L);
    memcpy(L.dir, V->l, sizeof L.dir);
    for (int c = 0; c < 3; c++)
        L.albedo[c] = a->albedo;
    L.phase_g = a->g;
    for (int x = 0; x < a->w; x++) {
        size_t i = (size_t)y * a->w + x;
        double d[3], rgb[3];
        pixel_dir(V, x, y, d);
        uint64_t rng = 0x9e3779b97f4a7c15ull ^ (i * 0x2545f4914f6cdd1dull);
        double *sc = V->order + i * a->bounces;
        for (int s = 0; s < a->spp; s++)
            path(V, d, &rng, sc);
        for (int k = 0; k < a->bounces; k++)
            sc[k] /= a->spp;
        double tau = vxt_source_lit(&V->src, &L, a->eye, d, 0, INFINITY, 256, rgb);
        V->single[i] = rgb[0];
        V->alpha[i] = 1 - exp(-tau);
    }
}

static void *worker(void *arg) {
    ms_view *V = arg;
    for (;;) {
        pthread_mutex_lock(&V->mu);
        int y = V->next_row++;
        pthread_mutex_unlock(&V->mu);
        if (y >= V->a->h) return NULL;
        row(V, y);
    }
}

static int cmp(const void *x, const void *y) {
    double a = *(const double *)x, b = *(const double *)y;
    return a < b ? -1 : a > b;
}

/* Image sums by order and, over covered pixels, the part of each pixel's
 * light that single scattering misses. */
static void report(const ms_view *V) {
    const ms_args *a = V->a;
    size_t n = (size_t)a->w * a->h, covered = 0;
    double sum[MAX_ORDERS] = {0}, total = 0, exact = 0;
    double *miss = malloc(n * sizeof *miss);
    for (size_t i = 0; i < n; i++) {
        double t = 0;
        for (int k = 0; k < a->bounces; k++) {
            sum[k] += V->order[i * a->bounces + k];
            t += V->order[i * a->bounces + k];
        }
        total += t;
        exact += V->single[i];
        if (V->alpha[i] > 0.01 && t > 0) miss[covered++] = 1 - V->order[i * a->bounces] / t;
    }
    qsort(miss, covered, sizeof *miss, cmp);
    printf("| quantity | value |\n|---|---|\n");
    printf("| order 1 (single scattering), Monte Carlo / exact (vxt_source_lit) | %.4f |\n", sum[0] / exact);
    static const int edges[] = {0, 1, 2, 4, 8, 16, 32, 64, 128, MAX_ORDERS};
    for (int e = 0; e + 1 < (int)(sizeof edges / sizeof *edges) && edges[e] < a->bounces; e++) {
        double s = 0;
        int hi = edges[e + 1] < a->bounces ? edges[e + 1] : a->bounces;
        for (int k = edges[e]; k < hi; k++)
            s += sum[k];
        if (hi == edges[e] + 1)
            printf("| order %d, share of all the light | %.4f |\n", hi, s / total);
        else
            printf("| orders %d-%d, share of all the light | %.4f |\n", edges[e] + 1, hi, s / total);
    }
    printf("| all orders / single scattering (the image's light) | %.3f |\n", total / sum[0]);
    if (covered)
        printf("| covered pixels (alpha > 0.01): %zu; the share single scattering misses, p10 / p50 / p90 | "
               "%.3f / %.3f / %.3f |\n",
               covered, miss[covered / 10], miss[covered / 2], miss[covered * 9 / 10]);
    free(miss);
}

static double num(int argc, char **argv, int *i) {
    if (*i + 1 >= argc) {
        fprintf(stderr, "vxt_ms_reference: %s needs a value\n", argv[*i]);
        exit(2);
    }
    return atof(argv[++*i]);
}

static void vec(int argc, char **argv, int *i, double v[3]) {
    for (int k = 0; k < 3; k++)
        v[k] = num(argc, argv, i);
}

static void parse(int argc, char **argv, ms_args *a) {
    *a = (ms_args){NULL, NULL, 1, {0.3, 0.9, 0.3}, 1, 0, {0, 0, 0}, {0, 0, 0}, 40, 96, 72, 64, 64, 0};
    int have_eye = 0;
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, "--grid") && i + 1 < argc)
            a->grid = argv[++i];
        else if (!strcmp(s, "--scale"))
            a->scale = num(argc, argv, &i);
        else if (!strcmp(s, "--light"))
            vec(argc, argv, &i, a->light);
        else if (!strcmp(s, "--albedo"))
            a->albedo = num(argc, argv, &i);
        else if (!strcmp(s, "--phase-g"))
            a->g = num(argc, argv, &i);
        else if (!strcmp(s, "--eye"))
            vec(argc, argv, &i, a->eye), have_eye = 1;
        else if (!strcmp(s, "--at"))
            vec(argc, argv, &i, a->at);
        else if (!strcmp(s, "--fov"))
            a->fov = num(argc, argv, &i);
        else if (!strcmp(s, "--size"))
            a->w = (int)num(argc, argv, &i), a->h = (int)num(argc, argv, &i);
        else if (!strcmp(s, "--spp"))
            a->spp = (int)num(argc, argv, &i);
        else if (!strcmp(s, "--bounces"))
            a->bounces = (int)num(argc, argv, &i);
        else if (!strcmp(s, "--threads"))
            a->threads = (int)num(argc, argv, &i);
        else if (s[0] != '-' && !a->path)
            a->path = s;
        else {
            fprintf(stderr, "vxt_ms_reference: unknown argument %s\n", s);
            exit(2);
        }
    }
    if (!a->path || !have_eye || a->w < 1 || a->h < 1 || a->spp < 1 || a->bounces < 1 ||
        a->bounces > MAX_ORDERS || !(a->albedo >= 0 && a->albedo <= 1) || !(fabs(a->g) < 1)) {
        fprintf(stderr, "usage: vxt_ms_reference VOLUME.vdb|.nhdr --eye X Y Z [--at X Y Z] [--grid NAME] "
                        "[--scale S] [--light X Y Z] [--albedo A (0..1)] [--phase-g G (|G| < 1)] [--fov DEG "
                        "(vertical)] [--size W H] [--spp N] [--bounces K (1..256)] [--threads N]\n");
        exit(2);
    }
}

int main(int argc, char **argv) {
    ms_args a;
    parse(argc, argv, &a);
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vo.scale = a.scale;
    vxt_volume *vol = NULL;
    vxt_diag d;
    size_t len = strlen(a.path);
    vxt_result r = len > 4 && !strcmp(a.path + len - 4, ".vdb")
                       ? vxt_volume_load_vdb(a.path, a.grid, &vo, &vol, &d)
                       : vxt_volume_load_nrrd(a.path, &vo, &vol, &d);
    if (r != VXT_OK) {
        fprintf(stderr, "vxt_ms_reference: %s: %s\n", a.path, d.message);
        return 1;
    }
    ms_view V = {.a = &a, .vol = vol, .maj = vxt_volume_max_density(vol), .mu = PTHREAD_MUTEX_INITIALIZER};
    vxt_volume_bounds(vol, V.lo, V.hi);
    vxt_source_from_volume(vol, &V.src);
    memcpy(V.l, a.light, sizeof V.l);
    norm3(V.l);
    for (int k = 0; k < 3; k++)
        V.fwd[k] = a.at[k] - a.eye[k];
    norm3(V.fwd);
    double up0[3] = {0, 1, 0};
    cross3(V.fwd, up0, V.right);
    norm3(V.right);
    cross3(V.right, V.fwd, V.up);
    V.tanh = tan(0.5 * a.fov * PI / 180);
    size_t n = (size_t)a.w * a.h;
    V.order = calloc(n * a.bounces, sizeof *V.order);
    V.single = calloc(n, sizeof *V.single);
    V.alpha = calloc(n, sizeof *V.alpha);
    if (!V.order || !V.single || !V.alpha || !(V.maj > 0)) {
        fprintf(stderr, "vxt_ms_reference: out of memory, or an empty volume\n");
        return 1;
    }
    int nt = a.threads > 0 ? a.threads : 2;
    pthread_t tid[64];
    for (int i = 0; i < nt && i < 64; i++)
        pthread_create(&tid[i], NULL, worker, &V);
    for (int i = 0; i < nt && i < 64; i++)
        pthread_join(tid[i], NULL);
    printf("%s (scale %g): %d x %d, %d paths a pixel, at most %d scatterings, albedo %g, g %g, light toward "
           "(%g %g %g)\n\n",
           a.path, a.scale, a.w, a.h, a.spp, a.bounces, a.albedo, a.g, a.light[0], a.light[1], a.light[2]);
    report(&V);
    free(V.order), free(V.single), free(V.alpha);
    vxt_volume_free(vol);
    return 0;
}
