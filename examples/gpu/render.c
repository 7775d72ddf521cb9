/* Render a volumetric texture on the GPU path: the export (`vxt export`) read
 * and uploaded by host.c, shaders/vxt.glsl run per pixel in a compute shader,
 * the transmittance written as a PNG or EXR.  With --compare FILE.vxt the same
 * rays go through the CPU decoder (vxt_trace_batch) too, and both times and
 * the largest difference are printed.
 *
 *   vxt_gpu_render TABLES.exr -o IMG.png [--size W H] [--eye x y z] [--at x y z]
 *                  [--fov DEG] [--part P] [--compare FILE.vxt]
 *   vxt_gpu_render TABLES.exr --lines N --compare FILE.vxt
 *                  (throughput: N random lines through the box, no image)
 * Exit 0, 1 on an error, 2 on a bad command line, 3 where there is no OpenGL
 * 4.5 through EGL. */
#include "host.h"
#include "image.h"
#include "stats.h"
#include "vxt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct cam {
    int w, h, part;
    long lines;
    double eye[3], at[3], fov;
} cam;

static void norm(double v[3]) {
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; i++)
        v[i] /= l;
}

/* Pinhole camera rays, +y up, row 0 at the top (as vxt render). */
static void camera_rays(const cam *c, float *r) {
    double f[3], up[3] = {0, 1, 0}, s[3], u[3];
    for (int i = 0; i < 3; i++)
        f[i] = c->at[i] - c->eye[i];
    norm(f);
    s[0] = f[1] * up[2] - f[2] * up[1], s[1] = f[2] * up[0] - f[0] * up[2],
    s[2] = f[0] * up[1] - f[1] * up[0];
    norm(s);
    u[0] = s[1] * f[2] - s[2] * f[1], u[1] = s[2] * f[0] - s[0] * f[2], u[2] = s[0] * f[1] - s[1] * f[0];
    double th = tan(0.5 * c->fov * 3.14159265358979323846 / 180), aspect = (double)c->w / c->h;
    for (int y = 0; y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            double px = (2 * (x + 0.5) / c->w - 1) * th * aspect, py = (1 - 2 * (y + 0.5) / c->h) * th;
            float *o = r + 6 * ((size_t)y * c->w + x);
            for (int i = 0; i < 3; i++) {
                o[i] = (float)c->eye[i];
                o[3 + i] = (float)(f[i] + px * s[i] + py * u[i]);
            }
        }
}

/* The CPU decoder on the same rays: seconds, and max |dT| against T. */
static int compare(const char *path, const float *r, const float *T, size_t n) {
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_open_file(path, NULL, &t, &d) != VXT_OK) {
        fprintf(stderr, "vxt_gpu_render: %s\n", d.message);
        return 1;
    }
    double *o = malloc(n * 3 * sizeof *o), *dir = malloc(n * 3 * sizeof *dir), *tau = malloc(n * sizeof *tau);
    if (!o || !dir || !tau) return 1;
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) {
            o[3 * i + k] = r[6 * i + k];
            dir[3 * i + k] = r[6 * i + 3 + k];
        }
    double t0 = tool_now_s();
    vxt_trace_batch(t, n, o, dir, tau, NULL);
    double secs = tool_now_s() - t0, worst = 0;
    for (size_t i = 0; i < n; i++) {
        double e = fabs(exp(-tau[i]) - (double)T[i]);
        if (e > worst) worst = e;
    }
    printf("CPU vxt_trace_batch (one thread): %.3f s, %.0f rays/s; max |dT| GPU vs CPU %.3g\n", secs,
           (double)n / secs, worst);
    free(o), free(dir), free(tau);
    vxt_texture_free(t);
    return 0;
}

/* Transmittance of n rays on the GPU path from export `exr` (part `part`): the
 * second of two runs is timed (the first includes the driver's shader compile). */
static int gpu_trace(const char *exr, int part, size_t n, const float *r, float *T, double *secs,
                     size_t *bytes, char *renderer, size_t rsz, char *err, size_t errsz) {
    gpuh *g = NULL;
    int o = gpuh_open(&g, renderer, rsz, err, errsz);
    if (o == GPUH_NO_GPU) return 3; /* told apart from a failure, for scripts */
    int rc = o != GPUH_OK || gpuh_load_exr(g, exr, part, bytes, err, errsz) ||
             gpuh_build(g, VXT_SHADER_PATH, err, errsz) || gpuh_run(g, n, r, T, secs, err, errsz) ||
             gpuh_run(g, n, r, T, secs, err, errsz);
    gpuh_close(g);
    return rc;
}

/* GPU and CPU rays per second on n isotropic random lines through the box
 * (every one a lookup), and their largest difference. */
static int lines_throughput(const char *exr, const char *ref, size_t n) {
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_open_file(ref, NULL, &t, &d) != VXT_OK) {
        fprintf(stderr, "vxt_gpu_render: %s\n", d.message);
        return 1;
    }
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    vxt_texture_free(t);
    float *r = malloc(n * 6 * sizeof *r), *T = malloc(n * sizeof *T);
    if (!r || !T) return 1;
    uint64_t rng = 1;
    for (size_t i = 0; i < n; i++) {
        double o[3], dir[3], wo[3], wd[3];
        vxt_random_line(&rng, in.box_min, in.box_max, o, dir);
        tool_xform(in.object_to_world, o, dir, wo, wd);
        for (int k = 0; k < 3; k++) {
            r[6 * i + k] = (float)wo[k];
            r[6 * i + 3 + k] = (float)wd[k];
        }
    }
    char err[1024], renderer[256];
    size_t bytes = 0;
    double secs = 0;
    int rc = gpu_trace(exr, 0, n, r, T, &secs, &bytes, renderer, sizeof renderer, err, sizeof err);
    if (rc) {
        fprintf(stderr, "vxt_gpu_render: %s\n", err);
    } else {
        printf("GPU %s: %zu random lines in %.3f s, %.0f rays/s; %zu texture bytes\n", renderer, n, secs,
               (double)n / secs, bytes);
        rc = compare(ref, r, T, n);
    }
    free(r);
    free(T);
    return rc;
}

static void vec3_arg(char **argv, int *i, int argc, double v[3]) {
    if (*i + 3 >= argc) {
        fprintf(stderr, "vxt_gpu_render: %s needs three numbers\n", argv[*i]);
        exit(2);
    }
    for (int k = 0; k < 3; k++)
        v[k] = atof(argv[++*i]);
}

typedef struct args {
    cam c;
    const char *exr, *out, *ref;
} args;

/* The command line; exits 2 on a bad one. */
static void parse(int argc, char **argv, args *A) {
    cam *c = &A->c;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "-o") && more)
            A->out = argv[++i];
        else if (!strcmp(a, "--size") && i + 2 < argc)
            c->w = atoi(argv[++i]), c->h = atoi(argv[++i]);
        else if (!strcmp(a, "--eye") || !strcmp(a, "--at"))
            vec3_arg(argv, &i, argc, a[2] == 'e' ? c->eye : c->at);
        else if (!strcmp(a, "--fov") && more)
            c->fov = atof(argv[++i]);
        else if (!strcmp(a, "--part") && more)
            c->part = atoi(argv[++i]);
        else if (!strcmp(a, "--lines") && more)
            c->lines = atol(argv[++i]);
        else if (!strcmp(a, "--compare") && more)
            A->ref = argv[++i];
        else if (!A->exr && a[0] != '-')
            A->exr = a;
        else {
            fprintf(stderr, "vxt_gpu_render: unknown argument '%s'\n", a);
            exit(2);
        }
    }
    int image_ok =
        A->out && c->w >= 1 && c->h >= 1 && c->w <= 8192 && c->h <= 8192 && c->fov > 0 && c->fov < 180;
    if (!A->exr || (c->lines > 0 ? !A->ref : !image_ok)) {
        fprintf(stderr, "usage: vxt_gpu_render TABLES.exr -o IMG.png|IMG.exr [--size W H] [--eye x y z] "
                        "[--at x y z] [--fov DEG] [--part P] [--compare FILE.vxt]\n"
                        "       vxt_gpu_render TABLES.exr --lines N --compare FILE.vxt\n");
        exit(2);
    }
}

int main(int argc, char **argv) {
    args A = {{512, 512, 0, 0, {2.2, 1.3, -1.6}, {0.5, 0.5, 0.5}, 40}, NULL, NULL, NULL};
    parse(argc, argv, &A);
    const cam c = A.c;
    if (c.lines > 0) return lines_throughput(A.exr, A.ref, (size_t)c.lines);
    char err[1024], renderer[256];
    if (vxt_tool_check_image_path(A.out, err, sizeof err) != 0) {
        fprintf(stderr, "vxt_gpu_render: %s\n", err);
        return 1;
    }
    size_t bytes = 0, n = (size_t)c.w * c.h;
    float *r = malloc(n * 6 * sizeof *r), *T = malloc(n * sizeof *T);
    if (!r || !T) return 1;
    camera_rays(&c, r);
    double secs = 0;
    int rc = gpu_trace(A.exr, c.part, n, r, T, &secs, &bytes, renderer, sizeof renderer, err, sizeof err);
    if (rc == 0) {
        printf("GPU %s: %d x %d rays in %.3f s, %.0f rays/s; %zu texture bytes\n", renderer, c.w, c.h, secs,
               (double)n / secs, bytes);
        rc = vxt_tool_write_image(A.out, c.w, c.h, T, err, sizeof err);
    }
    if (rc != 0) fprintf(stderr, "vxt_gpu_render: %s\n", err);
    if (rc == 3) return 3;
    if (rc == 0 && A.ref) rc = compare(A.ref, r, T, n);
    free(r);
    free(T);
    return rc ? 1 : 0;
}
