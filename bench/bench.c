/* vxt_bench: accuracy against speed and size, vxt textures against ray marching.
 *
 * For each scene (the analytic Gaussian cloud, a homogeneous sphere, and the real
 * volumes of ../shared/data) and two ray sets (random lines through the box, and
 * the camera rays of a view that hit it) it measures, against the exact integral:
 * a fixed-step trilinear march at several steps, written as tightly as our own
 * hot path; and vxt textures at several resolutions, flat and quadtree.  Errors
 * are max / p99 / rms of |dT| and |dtau|; times are the median of 5 timed passes
 * after a warm-up, one thread.  Writes CSV, SVG charts and summary.md.
 *
 * usage: vxt_bench OUT_DIR [--data DIR] [--rays N] [--quick] */
#include "../tools/image.h"
#include "../tools/stats.h"
#include "svg.h"
#include "vxt.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <zlib.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct scene {
    const char *name, *label;
    vxt_scene *analytic;
    vxt_volume *vol;
    vxt_source src;
    double lo[3], hi[3];
    double unit;         /* march step unit: a voxel, or box / 128 for analytic scenes */
    uint64_t raw_bytes;  /* what a user would ship instead: the u8 volume ... */
    uint64_t zlib_bytes; /* ... and that zlib'd */
    vxt_volume *vox;     /* analytic scenes: their 128^3 u8 voxelization */
} scene;

typedef struct rays {
    const char *kind;
    size_t n;
    double *o, *d, *exact;
} rays;

typedef struct result {
    char method[32], config[48];
    double ns, bytes, bake_s;
    double maxT, p99T, rmsT, maxt, p99t, rmst;
    double spread; /* (slowest - fastest) / median of the timed passes */
} result;

/* ---- the march baseline: vxt_volume_march (an incremental trilinear march, as
 * tight as a renderer's) and vxt_source_march for analytic densities ---- */

/* ---- measurement ---- */

static int cmp_d(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, cmp_d);
    return v[n / 2];
}

static void errors(const rays *r, const double *tau, result *res) {
    double *eT = malloc(r->n * sizeof(double)), *et = malloc(r->n * sizeof(double));
    for (size_t i = 0; i < r->n; i++) {
        et[i] = tau[i] - r->exact[i];
        eT[i] = exp(-tau[i]) - exp(-r->exact[i]);
    }
    tool_errstats a, b;
    tool_errstats_compute(eT, r->n, &a);
    tool_errstats_compute(et, r->n, &b);
    res->maxT = a.max, res->p99T = a.p99, res->rmsT = a.rms;
    res->maxt = b.max, res->p99t = b.p99, res->rmst = b.rms;
    free(eT);
    free(et);
}

typedef double (*ray_fn)(const void *ctx, const double o[3], const double d[3]);

/* Run fn over the rays: one warm-up pass, then the median of 5 timed passes. */
static void measure(const rays *r, ray_fn fn, const void *ctx, double *tau, result *res) {
    double t[5];
    for (int pass = -1; pass < 5; pass++) {
        double s = tool_now_s();
        for (size_t i = 0; i < r->n; i++)
            tau[i] = fn(ctx, r->o + 3 * i, r->d + 3 * i);
        if (pass >= 0) t[pass] = tool_now_s() - s;
    }
    res->ns = 1e9 * median(t, 5) / (double)r->n;
    res->spread = (t[4] - t[0]) / t[2]; /* t is sorted by median() */
    errors(r, tau, res);
}

typedef struct march_ctx {
    const scene *sc;
    double step;
} march_ctx;

static double ray_march(const void *c, const double o[3], const double d[3]) {
    const march_ctx *m = c;
    return m->sc->vol ? vxt_volume_march(m->sc->vol, o, d, 0, INFINITY, m->step)
                      : vxt_source_march(&m->sc->src, o, d, 0, INFINITY, m->step);
}

static double ray_vxt(const void *c, const double o[3], const double d[3]) {
    return vxt_trace(c, o, d, NULL);
}

/* All-threads throughput of vxt_trace_batch: the rays split across threads. */
typedef struct batch_job {
    const vxt_texture *t;
    const double *o, *d;
    double *tau;
    size_t n;
} batch_job;

static void *batch_worker(void *arg) {
    batch_job *j = arg;
    vxt_trace_batch(j->t, j->n, j->o, j->d, j->tau, NULL);
    return NULL;
}

static double all_threads_ns(const vxt_texture *t, const rays *r, double *tau, int threads) {
    double best[5];
    for (int pass = -1; pass < 5; pass++) {
        pthread_t th[16];
        batch_job jobs[16];
        double s = tool_now_s();
        size_t per = (r->n + (size_t)threads - 1) / (size_t)threads;
        for (int i = 0; i < threads; i++) {
            size_t a = (size_t)i * per, b = a + per > r->n ? r->n : a + per;
            jobs[i] = (batch_job){t, r->o + 3 * a, r->d + 3 * a, tau + a, b > a ? b - a : 0};
            pthread_create(&th[i], NULL, batch_worker, &jobs[i]);
        }
        for (int i = 0; i < threads; i++)
            pthread_join(th[i], NULL);
        if (pass >= 0) best[pass] = tool_now_s() - s;
    }
    return 1e9 * median(best, 5) / (double)r->n;
}

static double ray_exact(const void *c, const double o[3], const double d[3]) {
    return vxt_source_integrate(c, o, d, 0, INFINITY);
}

/* ---- scenes and rays ---- */

static int load_volume(scene *s, const char *path, double scale) {
    vxt_volume_options o;
    vxt_volume_options_init(&o);
    o.scale = scale;
    vxt_diag d;
    if (vxt_volume_load_nrrd(path, &o, &s->vol, &d) != VXT_OK) {
        fprintf(stderr, "vxt_bench: %s\n", d.message);
        return -1;
    }
    vxt_source_from_volume(s->vol, &s->src);
    memcpy(s->lo, s->src.box_min, sizeof s->lo);
    memcpy(s->hi, s->src.box_max, sizeof s->hi);
    uint32_t dims[3];
    double sp[3], org[3];
    vxt_volume_grid(s->vol, dims, sp, org);
    s->unit = sp[0];
    size_t n = (size_t)dims[0] * dims[1] * dims[2];
    s->raw_bytes = n;
    /* the u8 volume zlib'd, as a user would ship it */
    uint8_t *u8 = malloc(n);
    double mx = vxt_volume_max_density(s->vol) > 0 ? vxt_volume_max_density(s->vol) : 1;
    size_t i = 0; /* the voxel values: the field at the lattice nodes */
    for (uint32_t z = 0; z < dims[2]; z++)
        for (uint32_t y = 0; y < dims[1]; y++)
            for (uint32_t x = 0; x < dims[0]; x++, i++) {
                double p[3] = {org[0] + x * sp[0], org[1] + y * sp[1], org[2] + z * sp[2]};
                u8[i] = (uint8_t)(255 * vxt_volume_density(s->vol, p) / mx + 0.5);
            }
    uLongf zl = compressBound((uLong)n);
    uint8_t *z = malloc(zl);
    compress2(z, &zl, u8, (uLong)n, 6);
    s->zlib_bytes = zl;
    free(u8);
    free(z);
    return 0;
}

static void analytic_sizes(scene *s) {
    /* the scene voxelized at 128^3 u8: what a user would march instead */
    size_t n = 128 * 128 * 128;
    uint8_t *u8 = malloc(n);
    double mx = 0;
    float *f = malloc(n * sizeof(float));
    for (size_t i = 0; i < n; i++) {
        double p[3] = {s->lo[0] + (i % 128 + 0.5) / 128 * (s->hi[0] - s->lo[0]),
                       s->lo[1] + (i / 128 % 128 + 0.5) / 128 * (s->hi[1] - s->lo[1]),
                       s->lo[2] + (i / 16384 + 0.5) / 128 * (s->hi[2] - s->lo[2])};
        f[i] = (float)vxt_scene_density(s->analytic, p);
        mx = f[i] > mx ? f[i] : mx;
    }
    for (size_t i = 0; i < n; i++)
        u8[i] = (uint8_t)(255 * f[i] / (mx > 0 ? mx : 1) + 0.5);
    /* keep it as a volume (voxel centres at the cell centres of a 128^3 grid
     * over the box) to measure what the voxelization itself costs in accuracy */
    uint32_t dims[3] = {128, 128, 128};
    double sp[3], org[3];
    for (int a = 0; a < 3; a++) {
        sp[a] = (s->hi[a] - s->lo[a]) / 128;
        org[a] = s->lo[a] + 0.5 * sp[a];
    }
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vo.scale = mx;
    vxt_volume_create(dims, VXT_VOXEL_U8, 0, u8, n, sp, org, &vo, &s->vox, NULL);
    uLongf zl = compressBound((uLong)n);
    uint8_t *z = malloc(zl);
    compress2(z, &zl, u8, (uLong)n, 6);
    s->raw_bytes = n;
    s->zlib_bytes = zl;
    free(u8);
    free(f);
    free(z);
}

static void make_rays(const scene *s, rays *random, rays *camera, size_t n, int cam) {
    random->kind = "random lines";
    random->n = n;
    random->o = malloc(n * 3 * sizeof(double));
    random->d = malloc(n * 3 * sizeof(double));
    random->exact = malloc(n * sizeof(double));
    uint64_t rng = 12345;
    for (size_t i = 0; i < n; i++)
        vxt_random_line(&rng, s->lo, s->hi, random->o + 3 * i, random->d + 3 * i);
    /* a camera at 2.2 box extents, the rays of a cam x cam view that meet the box */
    camera->kind = "camera rays";
    camera->o = malloc((size_t)cam * cam * 3 * sizeof(double));
    camera->d = malloc((size_t)cam * cam * 3 * sizeof(double));
    camera->exact = malloc((size_t)cam * cam * sizeof(double));
    double c[3], ext = 0, eye[3], dir[3] = {0.45, 0.35, 1}, l = sqrt(0.45 * 0.45 + 0.35 * 0.35 + 1);
    for (int a = 0; a < 3; a++) {
        c[a] = 0.5 * (s->lo[a] + s->hi[a]);
        ext = fmax(ext, s->hi[a] - s->lo[a]);
    }
    for (int a = 0; a < 3; a++)
        eye[a] = c[a] + 2.2 * ext * dir[a] / l;
    double f[3] = {c[0] - eye[0], c[1] - eye[1], c[2] - eye[2]},
           fl = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int a = 0; a < 3; a++)
        f[a] /= fl;
    double up[3] = {0, 1, 0},
           r[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
    double rl = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (int a = 0; a < 3; a++)
        r[a] /= rl;
    double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
    double th = tan(20 * M_PI / 180);
    size_t k = 0;
    for (int y = 0; y < cam; y++)
        for (int x = 0; x < cam; x++) {
            double sx = (2 * (x + 0.5) / cam - 1) * th, sy = (1 - 2 * (y + 0.5) / cam) * th, d[3];
            for (int a = 0; a < 3; a++)
                d[a] = f[a] + sx * r[a] + sy * u[a];
            double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (int a = 0; a < 3; a++)
                d[a] /= dl;
            double t0 = -INFINITY, t1 = INFINITY;
            for (int a = 0; a < 3; a++) {
                double ta = (s->lo[a] - eye[a]) / d[a], tb = (s->hi[a] - eye[a]) / d[a];
                t0 = fmax(t0, fmin(ta, tb));
                t1 = fmin(t1, fmax(ta, tb));
            }
            if (!(t1 > t0 && t1 > 0)) continue;
            memcpy(camera->o + 3 * k, eye, sizeof eye);
            memcpy(camera->d + 3 * k, d, sizeof d);
            k++;
        }
    camera->n = k;
    for (int w = 0; w < 2; w++) {
        rays *rr = w ? camera : random;
        for (size_t i = 0; i < rr->n; i++)
            rr->exact[i] = ray_exact(&s->src, rr->o + 3 * i, rr->d + 3 * i);
    }
}

static void free_rays(rays *r) {
    free(r->o);
    free(r->d);
    free(r->exact);
}

/* The march's cost at a given p99 |dT|: log-log interpolation between the
 * steps that bracket it.  Negative (minus the coarsest step's cost) when even
 * the coarsest step tested is more accurate. */
static double march_ns_at(const result *r, int n, double p99) {
    double cx = 0, cy = INFINITY; /* the coarsest: largest error */
    int have = 0;
    for (int i = 0; i < n; i++) {
        if (strcmp(r[i].method, "march")) continue;
        for (int j = 0; j < n; j++) {
            if (strcmp(r[j].method, "march") || r[j].p99T >= r[i].p99T) continue;
            /* i coarser (bigger error) than j: bracket? */
            if (r[i].p99T >= p99 && p99 >= r[j].p99T && r[j].p99T > 0) {
                double w = (log(p99) - log(r[i].p99T)) / (log(r[j].p99T) - log(r[i].p99T));
                double best = exp(log(r[i].ns) + w * (log(r[j].ns) - log(r[i].ns)));
                if (!have || best < cy) cy = best;
                have = 1;
            }
        }
        if (r[i].p99T > cx) cx = r[i].p99T;
    }
    if (have) return cy;
    double coarse_ns = INFINITY;
    for (int i = 0; i < n; i++)
        if (!strcmp(r[i].method, "march") && r[i].p99T == cx) coarse_ns = r[i].ns;
    if (p99 >= cx) return -coarse_ns;
    return 0; /* finer than every step: not bracketed */
}

/* ---- chart 4: what a viewer sees ---- */

typedef struct view {
    double eye[3], f[3], r[3], u[3], th;
} view;

static void view_setup(const scene *s, view *v) {
    double c[3], ext = 0, dir[3] = {0.45, 0.35, 1}, l = sqrt(0.45 * 0.45 + 0.35 * 0.35 + 1);
    for (int a = 0; a < 3; a++) {
        c[a] = 0.5 * (s->lo[a] + s->hi[a]);
        ext = fmax(ext, s->hi[a] - s->lo[a]);
    }
    for (int a = 0; a < 3; a++)
        v->eye[a] = c[a] + 2.2 * ext * dir[a] / l;
    double fl = 0;
    for (int a = 0; a < 3; a++)
        fl += (c[a] - v->eye[a]) * (c[a] - v->eye[a]);
    fl = sqrt(fl);
    for (int a = 0; a < 3; a++)
        v->f[a] = (c[a] - v->eye[a]) / fl;
    double up[3] = {0, 1, 0};
    v->r[0] = v->f[1] * up[2] - v->f[2] * up[1];
    v->r[1] = v->f[2] * up[0] - v->f[0] * up[2];
    v->r[2] = v->f[0] * up[1] - v->f[1] * up[0];
    double rl = sqrt(v->r[0] * v->r[0] + v->r[1] * v->r[1] + v->r[2] * v->r[2]);
    for (int a = 0; a < 3; a++)
        v->r[a] /= rl;
    v->u[0] = v->r[1] * v->f[2] - v->r[2] * v->f[1];
    v->u[1] = v->r[2] * v->f[0] - v->r[0] * v->f[2];
    v->u[2] = v->r[0] * v->f[1] - v->r[1] * v->f[0];
    v->th = tan(20 * M_PI / 180);
}

static void view_ray(const view *v, int n, double px, double py, double d[3]) {
    double sx = (2 * px / n - 1) * v->th, sy = (1 - 2 * py / n) * v->th, l = 0;
    for (int a = 0; a < 3; a++) {
        d[a] = v->f[a] + sx * v->r[a] + sy * v->u[a];
        l += d[a] * d[a];
    }
    l = sqrt(l);
    for (int a = 0; a < 3; a++)
        d[a] /= l;
}

/* Render n x n: one sample a pixel with fn, or 16 (the reference). */
static double render(const view *v, int n, ray_fn fn, const void *ctx, int spp16, float *img) {
    double t0 = tool_now_s();
    int ns = spp16 ? 4 : 1;
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            double sum = 0, d[3];
            for (int sy = 0; sy < ns; sy++)
                for (int sx = 0; sx < ns; sx++) {
                    view_ray(v, n, x + (sx + 0.5) / ns, y + (sy + 0.5) / ns, d);
                    sum += exp(-fn(ctx, v->eye, d));
                }
            img[(size_t)y * n + x] = (float)(sum / (ns * ns));
        }
    return tool_now_s() - t0;
}

static void image_error(const float *a, const float *ref, size_t n, double *psnr, double *mean, double *max) {
    double se = 0, s1 = 0, mx = 0;
    for (size_t i = 0; i < n; i++) {
        double e = fabs((double)a[i] - ref[i]);
        se += e * e;
        s1 += e;
        mx = fmax(mx, e);
    }
    *psnr = se > 0 ? 10 * log10((double)n / se) : INFINITY;
    *mean = s1 / (double)n;
    *max = mx;
}

static void render_study(FILE *md, const char *out, const scene *s, const vxt_texture *tex, double bytes) {
    view v;
    view_setup(s, &v);
    fprintf(
        md,
        "### What a viewer sees: %s from three distances\n\nThe view covers about N pixels across the box; "
        "reference: 16 exact samples a pixel (4 x 4 stratified); vxt (32/33, %.0f bytes) and the march: one "
        "sample a pixel at its centre; one thread.\n\n| N | method | render ms | PSNR dB | mean / max "
        "\\|ΔT\\| |\n|---|---|---|---|---|\n",
        s->name, bytes);
    static const int sizes[] = {64, 256, 1024};
    double px[3][3], py[3][3];
    for (int si = 0; si < 3; si++) {
        int n = sizes[si];
        size_t np = (size_t)n * n;
        float *ref = malloc(np * sizeof(float)), *img = malloc(np * sizeof(float)),
              *err = malloc(np * sizeof(float));
        double tref = render(&v, n, ray_exact, &s->src, 1, ref);
        fprintf(md, "| %d | exact, 16 spp | %.0f | - | - |\n", n, 1e3 * tref);
        for (int m = 0; m < 3; m++) {
            march_ctx mc = {s, (m == 1 ? 8 : 2) * s->unit};
            double t = m == 0 ? render(&v, n, ray_vxt, tex, 0, img) : render(&v, n, ray_march, &mc, 0, img);
            double psnr, mean, mx;
            image_error(img, ref, np, &psnr, &mean, &mx);
            px[m][si] = 1e3 * t;
            py[m][si] = psnr;
            fprintf(md, "| %d | %s | %.1f | %.1f | %.4f / %.3f |\n", n,
                    m == 0   ? "vxt"
                    : m == 1 ? "march, step 8"
                             : "march, step 2",
                    1e3 * t, psnr, mean, mx);
            if (n == 256 && m == 0) {
                char path[1024], e[256];
                for (size_t i = 0; i < np; i++)
                    err[i] = fminf(1.0f, 10 * fabsf(img[i] - ref[i]));
                snprintf(path, sizeof path, "%s/%s-view-vxt.png", out, s->name);
                vxt_tool_write_png(path, n, n, img, e, sizeof e);
                snprintf(path, sizeof path, "%s/%s-view-ref.png", out, s->name);
                vxt_tool_write_png(path, n, n, ref, e, sizeof e);
                snprintf(path, sizeof path, "%s/%s-view-err.png", out, s->name);
                vxt_tool_write_png(path, n, n, err, e, sizeof e);
            }
        }
        free(ref);
        free(img);
        free(err);
    }
    fprintf(md,
            "\nN = 256: vxt, exact 16 spp, |ΔT| x 10: ![](%s-view-vxt.png) ![](%s-view-ref.png) "
            "![](%s-view-err.png)\n\n",
            s->name, s->name, s->name);
    svg_series ser[3] = {{"vxt 32/33", 3, px[0], py[0], NULL, 0},
                         {"march step 8", 3, px[1], py[1], NULL, 0},
                         {"march step 2", 3, px[2], py[2], NULL, 0}};
    char title[128], path[1024];
    snprintf(title, sizeof title, "%s: image PSNR vs render time (views of 64, 256, 1024 px)", s->name);
    svg_chart ch = {title, "render ms (one thread)", "PSNR dB vs 16-spp exact", 1, 0, 0, NULL};
    snprintf(path, sizeof path, "%s/%s-views.svg", out, s->name);
    svg_write(path, &ch, ser, 3);
    fprintf(md, "![](%s-views.svg)\n\n", s->name);
}

/* March steps, in the scene's unit (a voxel, or box / 128), coarse to fine. */
static const double march_steps[] = {64, 32, 16, 8, 4, 2, 1, 0.5};

/* Bake the crossover texture (16 cells, 17^2 directions), time it and the
 * march at every step on the rays; returns the march's cost at vxt's p99 error
 * (see march_ns_at), or NAN if the bake failed. */
static double vxt_against_march(const scene *sc, const rays *rr, result *rv) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_HEMIOCT;
    o.cells = 16;
    o.angles = 17;
    o.threads = 2;
    vxt_texture *t = NULL;
    if (vxt_bake(&sc->src, &o, &t, NULL) != VXT_OK) return NAN;
    double *tau = malloc(rr->n * sizeof(double));
    result rm[8];
    memset(rv, 0, sizeof *rv);
    snprintf(rv->method, sizeof rv->method, "vxt flat");
    measure(rr, ray_vxt, t, tau, rv);
    int nm = 0;
    for (size_t m = 0; m < sizeof march_steps / sizeof march_steps[0]; m++) {
        march_ctx mc = {sc, march_steps[m] * sc->unit};
        memset(&rm[nm], 0, sizeof rm[nm]);
        snprintf(rm[nm].method, sizeof rm[nm].method, "march");
        measure(rr, ray_march, &mc, tau, &rm[nm]);
        nm++;
    }
    free(tau);
    vxt_texture_free(t);
    return march_ns_at(rm, nm, rv->p99T);
}

/* ---- the run ---- */

typedef struct cfg {
    int cells, angles; /* angles 0: face pairs */
    double max_error;
} cfg;

/* The method a configuration measures, as the tables and charts name it. */
static const char *cfg_method(const cfg *c) {
    if (c->angles == 0) return c->max_error > 0 ? "vxt pairs codec 4" : "vxt pairs flat";
    return c->max_error > 0 ? "vxt quadtree" : "vxt flat";
}

static FILE *csv;

/* bake timings, for chart 3 */
typedef struct bake_row {
    const char *scene;
    int threads;
    double values, seconds;
} bake_row;
static bake_row bakes[64];
static int nbakes;

static void emit(const scene *s, const rays *r, const result *res) {
    fprintf(csv, "%s,%s,%s,%s,%.0f,%.2f,%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", s->name, r->kind, res->method,
            res->config, res->bytes, res->ns, res->bake_s, res->maxT, res->p99T, res->rmsT, res->maxt,
            res->p99t, res->rmst);
    fflush(csv);
}

static uint64_t file_bytes(const char *p) {
    struct stat st;
    return stat(p, &st) == 0 ? (uint64_t)st.st_size : 0;
}

/* What one run writes to and reads from. */
typedef struct bench {
    const char *out, *data;
    size_t nrays;
    int quick;
    FILE *bake_csv, *md;
    char path[1024];
    scene scenes[5];
    int ns;
} bench;

/* per-face tables (cells/angles), then face pairs (angles 0): index 3
 * (32/33) is the per-face reference the render study and the all-core
 * throughput use */
static const cfg cfgs[] = {{8, 9, 0},      {16, 17, 0}, {32, 17, 0}, {32, 33, 0},
                           {32, 33, 0.01}, {16, 0, 0},  {24, 0, 0},  {20, 0, 0.001}};
#define NCFG ((int)(sizeof cfgs / sizeof *cfgs))

static int parse_args(int argc, char **argv, bench *B) {
    if (argc < 2) {
        fprintf(stderr, "usage: vxt_bench OUT_DIR [--data DIR] [--rays N] [--quick]\n");
        return 2;
    }
    B->out = argv[1], B->data = "../shared/data";
    B->nrays = 20000;
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--data") && i + 1 < argc)
            B->data = argv[++i];
        else if (!strcmp(argv[i], "--rays") && i + 1 < argc)
            B->nrays = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--quick"))
            B->quick = 1;
        else {
            fprintf(stderr, "vxt_bench: unknown argument '%s'\n", argv[i]);
            return 2;
        }
    }
    return 0;
}

static void host_name(char *host, size_t n) {
    snprintf(host, n, "?");
    FILE *cpu = fopen("/proc/cpuinfo", "r");
    if (!cpu) return;
    char line[256];
    while (fgets(line, sizeof line, cpu))
        if (!strncmp(line, "model name", 10)) {
            char *c = strchr(line, ':');
            snprintf(host, n, "%.100s", c ? c + 2 : line);
            host[strcspn(host, "\n")] = 0;
            break;
        }
    fclose(cpu);
}

/* results.csv, bake.csv and summary.md's heading. */
static int open_outputs(bench *B) {
    mkdir(B->out, 0755);
    snprintf(B->path, sizeof B->path, "%s/results.csv", B->out);
    csv = fopen(B->path, "w");
    snprintf(B->path, sizeof B->path, "%s/bake.csv", B->out);
    B->bake_csv = fopen(B->path, "w");
    snprintf(B->path, sizeof B->path, "%s/summary.md", B->out);
    B->md = fopen(B->path, "w");
    if (!csv || !B->bake_csv || !B->md) {
        fprintf(stderr, "vxt_bench: %s: %s\n", B->out, strerror(errno));
        return 1;
    }
    fprintf(
        csv,
        "scene,rays,method,config,bytes,ns_per_ray,bake_s,max_dT,p99_dT,rms_dT,max_dtau,p99_dtau,rms_dtau\n");
    fprintf(B->bake_csv, "scene,cells,angles,values,threads,seconds,rays_per_s\n");
    char host[128];
    host_name(host, sizeof host);
    fprintf(B->md,
            "# vxt benchmarks\n\nReproduce: `scripts/bench.sh` (writes this folder). Machine: %s, %ld cores; "
            "timings one thread, median of 5 passes after a warm-up; errors against the exact integral "
            "(closed form, or exact cell-by-cell voxel integration). %zu random lines per scene plus the "
            "camera rays of a 160 x 160 view that meet the box. March steps are in voxels (analytic scenes: "
            "box/128).\n\n",
            host, sysconf(_SC_NPROCESSORS_ONLN), B->nrays);
    return 0;
}

/* The analytic Gaussian cloud (examples/cloud.scene), a homogeneous sphere
 * and, unless quick, the real volumes. */
static int load_scenes(bench *B) {
    static const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5};
    scene *s = &B->scenes[B->ns++];
    s->name = "gaussian";
    s->label = "12-Gaussian cloud (analytic)";
    vxt_diag d;
    if (vxt_scene_create(NULL, &s->analytic) != VXT_OK ||
        vxt_scene_load(s->analytic, VXT_SOURCE_DIR "/examples/cloud.scene", &d) != VXT_OK) {
        fprintf(stderr, "vxt_bench: %s\n", d.message);
        return 1;
    }
    s = &B->scenes[B->ns++];
    s->name = "sphere";
    s->label = "homogeneous sphere (sharp edge, analytic)";
    vxt_scene_create(NULL, &s->analytic);
    vxt_scene_set_box(s->analytic, lo, hi);
    vxt_scene_add_sphere(s->analytic, c, 0.4, 2.0);
    for (int i = 0; i < 2; i++) {
        s = &B->scenes[i];
        vxt_source_from_scene(s->analytic, &s->src);
        memcpy(s->lo, lo, sizeof lo);
        memcpy(s->hi, hi, sizeof hi);
        s->unit = 1.0 / 128;
        analytic_sizes(s);
    }
    static const struct {
        const char *name, *label, *file;
        double scale;
    } vols[] = {{"wdas_cloud", "Disney cloud 126x86x154, scale 0.05",
                 "wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr", 0.05},
                {"neghip", "neghip 64^3, scale 0.05", "neghip/neghip_64x64x64_uint8.nhdr", 0.05},
                {"stent", "stent 128x128x256, scale 1", "stent/stent_128x128x256_uint8.nhdr", 1.0}};
    for (int i = 0; i < 3 && !B->quick; i++) {
        snprintf(B->path, sizeof B->path, "%s/%s", B->data, vols[i].file);
        s = &B->scenes[B->ns];
        s->name = vols[i].name;
        s->label = vols[i].label;
        if (load_volume(s, B->path, vols[i].scale) == 0) B->ns++;
    }
    return 0;
}

/* Bake each configuration on 1 and 2 threads (bake.csv) and open what the
 * 2-thread bake wrote, as a reader gets it. */
static void bake_configs(bench *B, const scene *s, vxt_texture *tex[NCFG], double bytes[NCFG],
                         double bake_s[NCFG]) {
    int ncfg = B->quick ? 3 : NCFG;
    for (int c = 0; c < ncfg; c++) {
        vxt_bake_options o;
        vxt_bake_options_init(&o);
        o.cells = cfgs[c].cells;
        o.param = cfgs[c].angles ? VXT_PARAM_HEMIOCT : VXT_PARAM_PAIRS;
        o.angles = cfgs[c].angles ? cfgs[c].angles : 16;
        o.max_error = cfgs[c].max_error;
        o.levels = 1; /* what is measured is level 0 */
        for (int th = 1; th <= 2; th++) {
            if (th == 1 && (cfgs[c].max_error > 0 || (s->vol && (cfgs[c].angles > 17 || !cfgs[c].angles))))
                continue; /* keep it short */
            o.threads = th;
            vxt_texture *t = NULL;
            double t0 = tool_now_s();
            if (vxt_bake(&s->src, &o, &t, NULL) != VXT_OK) continue;
            double el = tool_now_s() - t0;
            vxt_info in = {.struct_size = sizeof in};
            vxt_texture_info(t, &in);
            fprintf(B->bake_csv, "%s,%d,%d,%llu,%d,%.3f,%.4g\n", s->name, o.cells, o.angles,
                    (unsigned long long)in.value_count, th, el, in.value_count / el);
            if (nbakes < 64 && cfgs[c].max_error == 0)
                bakes[nbakes++] = (bake_row){s->name, th, (double)in.value_count, el};
            fflush(B->bake_csv);
            if (th == 2) {
                snprintf(B->path, sizeof B->path, "%s/%s-%d.vxt", B->out, s->name, c);
                vxt_write_file(t, B->path, NULL);
                bytes[c] = (double)file_bytes(B->path);
                vxt_open_file(B->path, NULL, &tex[c], NULL); /* measure what a reader gets */
                unlink(B->path);
                bake_s[c] = el;
            }
            vxt_texture_free(t);
        }
    }
}

static void cfg_label(const cfg *c, char *buf, size_t n) {
    if (!c->angles && c->max_error > 0)
        snprintf(buf, n, "n=%d E=%g", c->cells, c->max_error);
    else if (!c->angles)
        snprintf(buf, n, "n=%d", c->cells);
    else if (c->max_error > 0)
        snprintf(buf, n, "%d/%d E=%g", c->cells, c->angles, c->max_error);
    else
        snprintf(buf, n, "%d/%d", c->cells, c->angles);
}

/* The exact integral, the marches and every texture on one ray set; returns
 * the results' count. */
static int measure_set(const scene *s, const rays *r, vxt_texture *const tex[NCFG], const double bytes[NCFG],
                       const double bake_s[NCFG], result *out) {
    double *tau = malloc(r->n * sizeof(double));
    int k = 0;
    result ex;
    memset(&ex, 0, sizeof ex);
    snprintf(ex.method, sizeof ex.method, "exact");
    snprintf(ex.config, sizeof ex.config, "%s", s->vol ? "cell-by-cell" : "closed form");
    measure(r, ray_exact, &s->src, tau, &ex);
    ex.bytes = (double)s->raw_bytes;
    emit(s, r, &ex);
    out[k++] = ex;
    for (size_t m = 0; m < sizeof march_steps / sizeof march_steps[0]; m++) {
        march_ctx mc = {s, march_steps[m] * s->unit};
        result res;
        memset(&res, 0, sizeof res);
        snprintf(res.method, sizeof res.method, "march");
        snprintf(res.config, sizeof res.config, "step %g", march_steps[m]);
        measure(r, ray_march, &mc, tau, &res);
        res.bytes = (double)s->raw_bytes;
        emit(s, r, &res);
        out[k++] = res;
    }
    for (int c = 0; c < NCFG; c++) {
        if (!tex[c]) continue;
        result res;
        memset(&res, 0, sizeof res);
        snprintf(res.method, sizeof res.method, "%s", cfg_method(&cfgs[c]));
        cfg_label(&cfgs[c], res.config, sizeof res.config);
        measure(r, ray_vxt, tex[c], tau, &res);
        res.bytes = bytes[c];
        res.bake_s = bake_s[c];
        emit(s, r, &res);
        out[k++] = res;
    }
    free(tau);
    return k;
}

static void write_table(FILE *md, const rays *r, const result *res, int nres, double all_ns, int all_cores) {
    fprintf(md,
            "### %s (%zu rays)\n\n| method | config | bytes | ns/ray (spread) | max / p99 / rms "
            "\\|ΔT\\| | "
            "p99 \\|Δτ\\| | march speed ratio at equal p99 |\n|---|---|---|---|---|---|---|\n",
            r->kind, r->n);
    for (int i = 0; i < nres; i++) {
        const result *x = &res[i];
        char ratio[64] = "";
        if (!strncmp(x->method, "vxt", 3)) {
            double m = march_ns_at(res, nres, x->p99T);
            if (m > 0)
                snprintf(ratio, sizeof ratio, "%.1fx %s", m / x->ns, m / x->ns >= 1 ? "faster" : "slower");
            else
                snprintf(ratio, sizeof ratio, "<= %.1fx (the coarsest march is more accurate)", -m / x->ns);
        }
        fprintf(md, "| %s | %s | %.0f | %.1f (%.0f%%) | %.3g / %.3g / %.3g | %.3g | %s |\n", x->method,
                x->config, x->bytes, x->ns, 100 * x->spread, x->maxT, x->p99T, x->rmsT, x->p99t, ratio);
    }
    if (all_ns > 0)
        for (int i = 0; i < nres; i++)
            if (!strcmp(res[i].method, "vxt flat") && !strcmp(res[i].config, "32/33"))
                fprintf(md, "\nvxt 32/33 on all %d cores: %.1f ns per ray of throughput (vs %.1f on one).\n",
                        all_cores, all_ns, res[i].ns);
    fprintf(md, "\n");
}

/* Accuracy against speed on one ray set: one curve per method and metric,
 * rms solid, max dashed. */
static void speed_chart(bench *B, const scene *s, const rays *r, const result *res, int nres, int w) {
    double mx[8], mrms[8], mmax[8], vx[8], vrms[8], vmax[8], px[8], prms[8], pmax[8], ex[1] = {0},
                                                                                      ey[1] = {0};
    const char *ml[8], *vl[8], *pl[8];
    int nm = 0, nv = 0, np = 0;
    for (int i = 0; i < nres; i++) {
        const result *x = &res[i];
        if (!strcmp(x->method, "march")) {
            mx[nm] = x->ns, mrms[nm] = x->rmsT, mmax[nm] = x->maxT;
            ml[nm++] = x->config;
        } else if (!strcmp(x->method, "vxt flat")) {
            vx[nv] = x->ns, vrms[nv] = x->rmsT, vmax[nv] = x->maxT;
            vl[nv++] = x->config;
        } else if (!strncmp(x->method, "vxt pairs", 9)) {
            px[np] = x->ns, prms[np] = x->rmsT, pmax[np] = x->maxT;
            pl[np++] = x->config;
        } else if (!strcmp(x->method, "exact")) {
            ex[0] = x->ns, ey[0] = 1e-6;
        }
    }
    svg_series ser[7] = {{"march, rms", (size_t)nm, mx, mrms, ml, 0},
                         {"march, max", (size_t)nm, mx, mmax, NULL, 1},
                         {"vxt per-face flat, rms", (size_t)nv, vx, vrms, vl, 0},
                         {"vxt per-face flat, max", (size_t)nv, vx, vmax, NULL, 1},
                         {"vxt face pairs, rms", (size_t)np, px, prms, pl, 0},
                         {"vxt face pairs, max", (size_t)np, px, pmax, NULL, 1},
                         {"exact (error 0, at 1e-6)", 1, ex, ey, NULL, 1}};
    char title[160];
    snprintf(title, sizeof title, "%s: accuracy vs speed, %s", s->name, r->kind);
    svg_chart ch = {
        title, "ns per ray (one thread)", "|dT| vs exact (rms solid, max dashed)", 1, 1, 1.0 / 255, "1/255"};
    snprintf(B->path, sizeof B->path, "%s/%s-speed-%s.svg", B->out, s->name, w ? "camera" : "random");
    svg_write(B->path, &ch, ser, 7);
    fprintf(B->md, "![](%s-speed-%s.svg)\n\n", s->name, w ? "camera" : "random");
}

/* What the volume itself costs in accuracy: voxel scenes are the truth,
 * marched finely; analytic ones, the 128^3 u8 voxelization integrated
 * exactly against the closed form. */
static double voxel_p99(FILE *md, const scene *s, const rays *r, double best_march) {
    if (!s->vox) return best_march;
    double *tv = malloc(r->n * sizeof(double));
    for (size_t i = 0; i < r->n; i++)
        tv[i] = vxt_volume_integrate(s->vox, r->o + 3 * i, r->d + 3 * i, 0, INFINITY);
    result vr;
    errors(r, tv, &vr);
    free(tv);
    fprintf(md,
            "The 128^3 u8 voxelization itself, integrated exactly: p99 |dT| %.3g, max %.3g (random "
            "lines).\n\n",
            vr.p99T, vr.maxT);
    return vr.p99T;
}

/* Accuracy against size, random lines. */
static void size_chart(bench *B, const scene *s, const rays *r, const result *res, int nres) {
    double fx[8], fy[8], qx[8], qy[8], px[8], py[8], rx[2], ry[2];
    const char *fl[8], *ql[8], *pl[8], *rl[2] = {"u8 raw", "u8 zlib'd"};
    int nf = 0, nq = 0, np = 0;
    double best_march = INFINITY;
    for (int i = 0; i < nres; i++) {
        const result *x = &res[i];
        if (!strcmp(x->method, "vxt flat")) fx[nf] = x->bytes, fy[nf] = x->p99T, fl[nf++] = x->config;
        if (!strcmp(x->method, "vxt quadtree")) qx[nq] = x->bytes, qy[nq] = x->p99T, ql[nq++] = x->config;
        if (!strncmp(x->method, "vxt pairs", 9)) px[np] = x->bytes, py[np] = x->p99T, pl[np++] = x->config;
        if (!strcmp(x->method, "march")) best_march = fmin(best_march, x->p99T);
    }
    rx[0] = (double)s->raw_bytes, rx[1] = (double)s->zlib_bytes;
    ry[0] = ry[1] = voxel_p99(B->md, s, r, best_march);
    svg_series ser[4] = {{"vxt per-face flat float32", (size_t)nf, fx, fy, fl, 0},
                         {"vxt per-face quadtree", (size_t)nq, qx, qy, ql, 0},
                         {"vxt face pairs (flat, codec 4)", (size_t)np, px, py, pl, 0},
                         {s->vox ? "128^3 u8 voxelized" : "u8 volume (finest march)", 2, rx, ry, rl, 1}};
    char title[160];
    snprintf(title, sizeof title, "%s: accuracy vs size, random lines", s->name);
    svg_chart ch = {title, "bytes", "p99 |dT| vs exact", 1, 1, 1.0 / 255, "1/255"};
    snprintf(B->path, sizeof B->path, "%s/%s-size.svg", B->out, s->name);
    svg_write(B->path, &ch, ser, 4);
    fprintf(B->md, "![](%s-size.svg)\n\n", s->name);
}

static void run_scene(bench *B, const scene *s) {
    rays rs[2];
    make_rays(s, &rs[0], &rs[1], B->nrays, 160);
    fprintf(B->md, "## %s\n\nWhat a user would ship instead: %llu bytes raw u8 (%s), %llu zlib'd.\n\n",
            s->label, (unsigned long long)s->raw_bytes, s->vol ? "the volume" : "voxelized at 128^3",
            (unsigned long long)s->zlib_bytes);
    result res[2][24];
    double all_ns[2] = {0, 0}, bytes[NCFG] = {0}, bake_s[NCFG] = {0};
    int nres = 0, cores = (int)sysconf(_SC_NPROCESSORS_ONLN);
    cores = cores < 1 ? 1 : cores > 16 ? 16 : cores;
    vxt_texture *tex[NCFG] = {0};
    bake_configs(B, s, tex, bytes, bake_s);
    for (int w = 0; w < 2; w++) {
        nres = measure_set(s, &rs[w], tex, bytes, bake_s, res[w]);
        if (tex[3]) { /* the 32/33 table on every core: throughput, not latency */
            double *tt = malloc(rs[w].n * sizeof(double));
            all_ns[w] = all_threads_ns(tex[3], &rs[w], tt, cores);
            free(tt);
        }
    }
    for (int w = 0; w < 2; w++)
        write_table(B->md, &rs[w], res[w], nres, all_ns[w], cores);
    for (int w = 0; w < 2; w++)
        speed_chart(B, s, &rs[w], res[w], nres, w);
    size_chart(B, s, &rs[0], res[0], nres);
    if (tex[3] && (!strcmp(s->name, "gaussian") || !strcmp(s->name, "wdas_cloud")))
        render_study(B->md, B->out, s, tex[3], bytes[3]);
    for (int c = 0; c < NCFG; c++)
        vxt_texture_free(tex[c]);
    free_rays(&rs[0]);
    free_rays(&rs[1]);
    fprintf(stderr, "vxt_bench: %s done\n", s->name);
}

/* The crossover: a procedural cloud whose density sample costs more with
 * every octave; vxt's lookup cost does not move. */
static void crossover_octaves(bench *B) {
    fprintf(B->md,
            "## Crossover: a procedural cloud, cost per density sample\n\n"
            "`noise 0.5 0.5 0.5 0.45 0.35 0.4 6 OCTAVES 7` in a unit box (fBm of gradient noise in an "
            "ellipsoid; reference: converged numerical integral), vxt at 16 cells / 17² directions, random "
            "lines; march steps box/128 x {64 ... 0.5}.\n\n"
            "| octaves | ns per density sample | vxt ns/ray | vxt p99 \\|ΔT\\| | march ns/ray at that p99 | "
            "speed ratio |\n|---|---|---|---|---|---|\n");
    double cx[8], cy[8];
    int nc = 0;
    static const int octs[] = {1, 2, 4, 6, 8};
    for (size_t oi = 0; oi < sizeof octs / sizeof octs[0] && !B->quick; oi++) {
        scene sc;
        memset(&sc, 0, sizeof sc);
        sc.name = "noise";
        vxt_scene_create(NULL, &sc.analytic);
        double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5}, r[3] = {0.45, 0.35, 0.4};
        vxt_scene_set_box(sc.analytic, lo, hi);
        vxt_scene_add_noise(sc.analytic, c, r, 6, octs[oi], 7);
        vxt_source_from_scene(sc.analytic, &sc.src);
        memcpy(sc.lo, lo, sizeof lo);
        memcpy(sc.hi, hi, sizeof hi);
        sc.unit = 1.0 / 128;
        /* cost of one density sample */
        double t0 = tool_now_s(), acc = 0;
        for (int i = 0; i < 200000; i++) {
            double p[3] = {0.2 + 0.6 * (i % 97) / 97.0, 0.2 + 0.6 * (i % 89) / 89.0,
                           0.2 + 0.6 * (i % 83) / 83.0};
            acc += vxt_scene_density(sc.analytic, p);
        }
        double per_sample = 1e9 * (tool_now_s() - t0) / 200000 + 0 * acc;
        rays rr, cam;
        make_rays(&sc, &rr, &cam, B->nrays / 4, 8);
        result rv;
        double m = vxt_against_march(&sc, &rr, &rv);
        if (isnan(m)) continue;
        char mstr[48], rstr[48];
        if (m > 0) {
            snprintf(mstr, sizeof mstr, "%.0f", m);
            snprintf(rstr, sizeof rstr, "%.1fx", m / rv.ns);
            cx[nc] = per_sample;
            cy[nc++] = m / rv.ns;
        } else {
            snprintf(mstr, sizeof mstr, "<= %.0f", -m);
            snprintf(rstr, sizeof rstr, "<= %.1fx", -m / rv.ns);
        }
        fprintf(B->md, "| %d | %.1f | %.1f | %.3g | %s | %s |\n", octs[oi], per_sample, rv.ns, rv.p99T, mstr,
                rstr);
        fflush(B->md);
        free_rays(&rr);
        free_rays(&cam);
        vxt_scene_free(sc.analytic);
    }
    svg_series ser[1] = {{"vxt / march at equal p99", (size_t)nc, cx, cy, NULL, 0}};
    svg_chart ch = {"crossover: speed ratio vs cost of one density sample",
                    "ns per density sample",
                    "march ns / vxt ns at equal p99 |dT|",
                    1,
                    1,
                    1,
                    "1x (break-even)"};
    snprintf(B->path, sizeof B->path, "%s/crossover.svg", B->out);
    svg_write(B->path, &ch, ser, 1);
    fprintf(B->md, "\n![](crossover.svg)\n\n");
    fprintf(stderr, "vxt_bench: crossover done\n");
}

/* ... and against volume resolution: the octave-4 cloud voxelized at N^3
 * (float32), each grid its own exact reference. */
static void crossover_resolution(bench *B) {
    fprintf(B->md,
            "Against volume resolution: the octave-4 cloud voxelized at N³ (float32), vxt 16 cells / 17² "
            "directions baked from the grid, each grid's exact cell-by-cell integral as the reference; march "
            "steps in voxels.\n\n| N | vxt ns/ray | vxt p99 \\|ΔT\\| | march ns/ray at that p99 | speed "
            "ratio |\n|---|---|---|---|---|\n");
    static const uint32_t res[] = {32, 64, 128, 256};
    for (size_t ri = 0; ri < sizeof res / sizeof res[0] && !B->quick; ri++) {
        uint32_t n = res[ri];
        vxt_scene *ns_ = NULL;
        vxt_scene_create(NULL, &ns_);
        double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5}, r[3] = {0.45, 0.35, 0.4};
        vxt_scene_set_box(ns_, lo, hi);
        vxt_scene_add_noise(ns_, c, r, 6, 4, 7);
        size_t nv = (size_t)n * n * n;
        float *g = malloc(nv * sizeof(float));
        for (size_t i = 0; i < nv; i++) {
            double p[3] = {(i % n + 0.5) / n, (i / n % n + 0.5) / n, (i / ((size_t)n * n) + 0.5) / n};
            g[i] = (float)vxt_scene_density(ns_, p);
        }
        scene sc;
        memset(&sc, 0, sizeof sc);
        sc.name = "noise-grid";
        uint32_t dims[3] = {n, n, n};
        double sp[3] = {1.0 / n, 1.0 / n, 1.0 / n}, org[3] = {0.5 / n, 0.5 / n, 0.5 / n};
        if (vxt_volume_create(dims, VXT_VOXEL_F32, 0, g, nv * sizeof(float), sp, org, NULL, &sc.vol, NULL) !=
            VXT_OK) {
            free(g);
            vxt_scene_free(ns_);
            continue;
        }
        free(g);
        vxt_source_from_volume(sc.vol, &sc.src);
        memcpy(sc.lo, sc.src.box_min, sizeof sc.lo);
        memcpy(sc.hi, sc.src.box_max, sizeof sc.hi);
        sc.unit = 1.0 / n;
        rays rr, cam;
        make_rays(&sc, &rr, &cam, B->nrays / 4, 8);
        result rv;
        double m = vxt_against_march(&sc, &rr, &rv);
        if (!isnan(m)) {
            if (m > 0)
                fprintf(B->md, "| %u | %.1f | %.3g | %.0f | %.1fx |\n", n, rv.ns, rv.p99T, m, m / rv.ns);
            else
                fprintf(B->md, "| %u | %.1f | %.3g | <= %.0f | <= %.1fx |\n", n, rv.ns, rv.p99T, -m,
                        -m / rv.ns);
            fflush(B->md);
        }
        free_rays(&rr);
        free_rays(&cam);
        vxt_volume_free(sc.vol);
        vxt_scene_free(ns_);
    }
    fprintf(B->md, "\n");
    fprintf(stderr, "vxt_bench: resolution crossover done\n");
}

/* Rays per second against table size, per scene and thread count. */
static void bake_chart(bench *B) {
    /* chart 3: rays per second against table size, per scene and thread count */
    svg_series ser[10];
    double xs[10][8], ys[10][8];
    int nser = 0;
    for (int si = 0; si < B->ns && nser < 10; si++)
        for (int th = 1; th <= 2 && nser < 10; th++) {
            int k = 0;
            for (int i = 0; i < nbakes && k < 8; i++)
                if (bakes[i].scene == B->scenes[si].name && bakes[i].threads == th) {
                    xs[nser][k] = bakes[i].values;
                    ys[nser][k++] = bakes[i].values / bakes[i].seconds;
                }
            if (!k) continue;
            static char names[10][64];
            snprintf(names[nser], sizeof names[nser], "%s, %d thread%s", B->scenes[si].name, th,
                     th > 1 ? "s" : "");
            ser[nser] = (svg_series){names[nser], (size_t)k, xs[nser], ys[nser], NULL, th == 1};
            nser++;
        }
    svg_chart ch = {"bake cost: rays per second (dashed: 1 thread)",
                    "table values (rays baked)",
                    "rays / s",
                    1,
                    1,
                    0,
                    NULL};
    snprintf(B->path, sizeof B->path, "%s/bake.svg", B->out);
    svg_write(B->path, &ch, ser, (size_t)nser);
    fprintf(B->md,
            "## Bake cost\n\n![](bake.svg)\n\nExact integration per ray: closed form for the analytic "
            "scenes, the cell-by-cell voxel integral for the volumes; 1 and 2 threads (bake.csv).\n\n");
}

int main(int argc, char **argv) {
    static bench B; /* zeroed */
    int r = parse_args(argc, argv, &B);
    if (r || (r = open_outputs(&B)) || (r = load_scenes(&B))) return r;
    for (int si = 0; si < B.ns; si++)
        run_scene(&B, &B.scenes[si]);
    crossover_octaves(&B);
    crossover_resolution(&B);
    fclose(B.bake_csv);
    fclose(csv);
    bake_chart(&B);
    fprintf(B.md,
            "Stability where the method fails: [stability.md](stability.md).\n\nRaw numbers: results.csv "
            "(every method, both ray sets) and bake.csv (bake time on 1 and 2 "
            "threads).\n");
    fclose(B.md);
    for (int si = 0; si < B.ns; si++) {
        vxt_scene_free(B.scenes[si].analytic);
        vxt_volume_free(B.scenes[si].vol);
        vxt_volume_free(B.scenes[si].vox);
    }
    return 0;
}
