/* vxt render --lit: a pixel's radiance and alpha from one trace of a file
 * with radiance tables, beside the exact single-scattering reference. */
#include "render_lit.h"

#include "image.h"
#include "parallel.h"
#include "stats.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The reference's steps along a ray: the radiance tables' own integration
 * converged at 16 (radiance.h); 256 leaves the reference's error far below. */
#define LIT_REF_STEPS 256

typedef struct ref_job {
    const lit_view *v;
    const vxt_texture *t;  /* the render, or */
    const vxt_source *src; /* the reference */
    const vxt_lighting *L;
    float *plane[4];
} ref_job;

/* Pixels [b, e) of the reference: object-space ray, exact radiance and alpha. */
static void ref_range(void *ctx, size_t b, size_t e) {
    const ref_job *J = ctx;
    const lit_view *v = J->v;
    for (size_t i = b; i < e; i++) {
        double o[3], q[3], rgb[3];
        const double *d = v->dirs + 3 * i;
        if (v->w2o) {
            tool_xform(v->w2o, v->eye, d, o, q);
        } else {
            memcpy(o, v->eye, sizeof o);
            memcpy(q, d, sizeof q);
        }
        double tau = vxt_source_lit(J->src, J->L, o, q, 0, INFINITY, LIT_REF_STEPS, rgb);
        for (int c = 0; c < 3; c++)
            J->plane[c][i] = (float)rgb[c];
        J->plane[3][i] = (float)-expm1(-tau);
    }
}

/* Pixels [b, e) of the render: one lit batch, each pixel a lit trace's
 * answer bit for bit (sorted: on the glowing demo cloud at 16 cells, 512^2,
 * measured 1.3x single traces on camera rays, 1.8x on random view rays). */
static void lit_range(void *ctx, size_t b, size_t e) {
    const ref_job *J = ctx;
    size_t n = e - b;
    double *o = calloc(7 * n + 1, sizeof *o); /* origins, radiance, tau */
    if (!o) exit(1);
    double *rgb = o + 3 * n, *tau = o + 6 * n;
    for (size_t i = 0; i < 3 * n; i++)
        o[i] = J->v->eye[i % 3];
    vxt_trace_batch_lit(J->t, n, o, J->v->dirs + 3 * b, tau, rgb);
    for (size_t i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++)
            J->plane[c][b + i] = (float)rgb[3 * i + c];
        J->plane[3][b + i] = (float)-expm1(-tau[i]);
    }
    free(o);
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
               const vxt_lighting *L, const char *ref_path, const char *err_path) {
    size_t np = (size_t)v->w * v->h;
    float **img = planes_new(np);
    double t0 = tool_now_s();
    ref_job J = {v, t, NULL, NULL, {img[0], img[1], img[2], img[3]}};
    tool_parallel(v->threads, np, 4 * (size_t)v->w, lit_range, &J); /* as trace_pixels */
    double tv = tool_now_s() - t0;
    char err[512];
    int rc = 0;
    if (vxt_tool_write_rgba(out, v->w, v->h, (const float *const *)img, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        rc = 1;
    }
    int nt = v->threads > 0 ? v->threads : tool_cores();
    printf("rendered %s: %d x %d, lit (R, G, B radiance, A = 1 - T%s), vxt %.1f ns/ray (wall time over %d "
           "thread%s)\n",
           out, v->w, v->h, strstr(out, ".png") ? "; PNG: the colour over black, clipped at 1" : "",
           1e9 * tv / (double)np, nt, nt == 1 ? "" : "s");
    if (ref && rc == 0) {
        float **rimg = planes_new(np);
        t0 = tool_now_s();
        ref_job R = {v, NULL, &ref->src, L, {rimg[0], rimg[1], rimg[2], rimg[3]}};
        tool_parallel(v->threads, np, (size_t)v->w, ref_range, &R);
        double tr = tool_now_s() - t0;
        if (vxt_tool_write_rgba(ref_path, v->w, v->h, (const float *const *)rimg, err, sizeof err) != 0) {
            fprintf(stderr, "%s: %s\n", prog, err);
            rc = 1;
        }
        printf("reference %s (exact single scattering: %d steps a ray, exact shadow rays, %.1f us/ray wall)"
               ", error %s (|dL|%s)\n",
               ref_path, LIT_REF_STEPS, 1e6 * tr / (double)np, err_path, strstr(out, ".png") ? " x 10" : "");
        if (rc == 0) rc = report_errors(v, img, rimg, err_path);
        planes_free(rimg);
    }
    planes_free(img);
    return rc;
}
