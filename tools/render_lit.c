/* vxt render --lit: a pixel's radiance and alpha from one trace of a file
 * with radiance tables, beside the exact single-scattering reference. */
#include "render_lit.h"

#include "image.h"
#include "stats.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The reference's steps along a ray: the radiance tables' own integration
 * converged at 16 (radiance.h); 256 leaves the reference's error far below. */
#define LIT_REF_STEPS 256

typedef struct ref_job {
    const lit_view *v;
    const vxt_source *src;
    const vxt_lighting *L;
    float *plane[4];
    int next, rows;
    pthread_mutex_t mu;
} ref_job;

/* One pixel of the reference: object-space ray, exact radiance and alpha. */
static void ref_pixel(const ref_job *J, size_t i) {
    const lit_view *v = J->v;
    double e[3], q[3], rgb[3];
    const double *d = v->dirs + 3 * i;
    if (v->w2o) {
        tool_xform(v->w2o, v->eye, d, e, q);
    } else {
        memcpy(e, v->eye, sizeof e);
        memcpy(q, d, sizeof q);
    }
    double tau = vxt_source_lit(J->src, J->L, e, q, 0, INFINITY, LIT_REF_STEPS, rgb);
    for (int c = 0; c < 3; c++)
        J->plane[c][i] = (float)rgb[c];
    J->plane[3][i] = (float)-expm1(-tau);
}

static void *ref_worker(void *arg) {
    ref_job *J = arg;
    for (;;) {
        pthread_mutex_lock(&J->mu);
        int y = J->next++;
        pthread_mutex_unlock(&J->mu);
        if (y >= J->rows) return NULL;
        for (int x = 0; x < J->v->w; x++)
            ref_pixel(J, (size_t)y * J->v->w + x);
    }
}

static void render_reference(const lit_view *v, const vxt_source *src, const vxt_lighting *L,
                             float *plane[4]) {
    ref_job J = {v, src, L, {plane[0], plane[1], plane[2], plane[3]}, 0, v->h, PTHREAD_MUTEX_INITIALIZER};
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    int n = cores < 1 ? 1 : cores > 64 ? 64 : (int)cores, started = 0;
    pthread_t tid[64];
    for (int i = 1; i < n; i++)
        if (pthread_create(&tid[started], NULL, ref_worker, &J) == 0) started++;
    ref_worker(&J);
    for (int i = 0; i < started; i++)
        pthread_join(tid[i], NULL);
}

static float **planes_new(size_t np) {
    float **p = malloc(4 * sizeof *p);
    for (int c = 0; p && c < 4; c++)
        if (!(p[c] = malloc(np * sizeof(float)))) exit(1);
    if (!p) exit(1);
    return p;
}

static void planes_free(float **p) {
    for (int c = 0; c < 4; c++)
        free(p[c]);
    free(p);
}

/* |dL| (the largest over R, G, B) and |dT| of every pixel; the error image
 * holds |dL| (x 10 in a PNG, so small errors show). */
static int report_errors(const lit_view *v, float *const img[4], float *const ref[4], const char *ep) {
    size_t np = (size_t)v->w * v->h;
    double *dl = malloc(np * sizeof *dl), *dt = malloc(np * sizeof *dt), *dc = malloc(np * sizeof *dc);
    float *eimg = malloc(np * sizeof *eimg);
    if (!dl || !dt || !dc || !eimg) exit(1);
    int png = strstr(ep, ".png") != NULL;
    size_t nc = 0;
    for (size_t i = 0; i < np; i++) {
        double m = 0;
        for (int c = 0; c < 3; c++)
            m = fmax(m, fabs((double)img[c][i] - ref[c][i]));
        dl[i] = m;
        dt[i] = fabs((double)img[3][i] - ref[3][i]);
        if (ref[3][i] > 0.01) dc[nc++] = m; /* the pixels the volume covers */
        eimg[i] = (float)(png ? fmin(1, 10 * m) : m);
    }
    char err[512];
    int rc = vxt_tool_write_image(ep, v->w, v->h, eimg, err, sizeof err);
    if (rc) fprintf(stderr, "%s: %s\n", prog, err);
    tool_errstats sl, st, sc;
    tool_errstats_compute(dl, np, &sl);
    tool_errstats_compute(dt, np, &st);
    tool_errstats_compute(dc, nc, &sc);
    printf("image |dL|: mean %.3g, p99 %.3g, max %.3g (largest over R, G, B; light colour units)\n", sl.mean,
           sl.p99, sl.max);
    printf("image |dT|: mean %.3g, p99 %.3g, max %.3g\n", st.mean, st.p99, st.max);
    printf("covered |dL|: mean %.3g, p99 %.3g on the %zu pixels whose reference alpha > 0.01\n", sc.mean,
           sc.p99, nc);
    free(dc);
    free(dl);
    free(dt);
    free(eimg);
    return rc ? 1 : 0;
}

int render_lit(const vxt_texture *t, const lit_view *v, const char *out, const input *ref,
               const char *ref_path, const char *err_path) {
    size_t np = (size_t)v->w * v->h;
    float **img = planes_new(np);
    double t0 = tool_now_s();
    for (size_t i = 0; i < np; i++) {
        vxt_hit h;
        vxt_trace(t, v->eye, v->dirs + 3 * i, &h);
        for (int c = 0; c < 3; c++)
            img[c][i] = (float)h.radiance[c];
        img[3][i] = (float)-expm1(-h.tau);
    }
    double tv = tool_now_s() - t0;
    char err[512];
    int rc = 0;
    if (vxt_tool_write_rgba(out, v->w, v->h, (const float *const *)img, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        rc = 1;
    }
    printf("rendered %s: %d x %d, lit (R, G, B radiance, A = 1 - T%s), vxt %.1f ns/ray\n", out, v->w, v->h,
           strstr(out, ".png") ? "; PNG: the colour over black, clipped at 1" : "", 1e9 * tv / (double)np);
    if (ref && rc == 0) {
        vxt_info in;
        vxt_texture_info(t, &in);
        vxt_lighting L;
        vxt_lighting_init(&L);
        memcpy(L.dir, in.light_dir, sizeof L.dir);
        memcpy(L.color, in.light_color, sizeof L.color);
        memcpy(L.albedo, in.albedo, sizeof L.albedo);
        L.phase_g = in.phase_g;
        float **rimg = planes_new(np);
        t0 = tool_now_s();
        render_reference(v, &ref->src, &L, rimg);
        double tr = tool_now_s() - t0;
        if (vxt_tool_write_rgba(ref_path, v->w, v->h, (const float *const *)rimg, err, sizeof err) != 0) {
            fprintf(stderr, "%s: %s\n", prog, err);
            rc = 1;
        }
        printf("reference %s (exact single scattering: %d steps a ray, exact shadow rays, %.1f us/ray on all "
               "cores), error %s (|dL|%s)\n",
               ref_path, LIT_REF_STEPS, 1e6 * tr / (double)np, err_path, strstr(out, ".png") ? " x 10" : "");
        if (rc == 0) rc = report_errors(v, img, rimg, err_path);
        planes_free(rimg);
    }
    planes_free(img);
    return rc;
}
