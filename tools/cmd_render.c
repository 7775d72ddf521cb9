/* vxt render: a pinhole camera's image of a texture, beside the exact answer. */
#include "image.h"
#include "parallel.h"
#include "render_lit.h"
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

typedef struct camera {
    double eye[3], fwd[3], right[3], up[3], tanh;
    int w, h;
} camera;

static void normalize3(double v[3]) {
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0)
        for (int i = 0; i < 3; i++)
            v[i] /= l;
}

static int camera_setup(camera *c, const double eye[3], const double at[3], const double up[3], double fov,
                        int w, int h) {
    memcpy(c->eye, eye, sizeof c->eye);
    for (int i = 0; i < 3; i++)
        c->fwd[i] = at[i] - eye[i];
    normalize3(c->fwd);
    const double *f = c->fwd;
    double r[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
    if (sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) < 1e-9) return -1;
    normalize3(r);
    memcpy(c->right, r, sizeof r);
    double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
    memcpy(c->up, u, sizeof u);
    c->tanh = tan(0.5 * fov * 3.14159265358979323846 / 180);
    c->w = w;
    c->h = h;
    return 0;
}

static void camera_ray(const camera *c, double px, double py, double d[3]) {
    double sx = (2 * px / c->w - 1) * c->tanh * c->w / c->h, sy = (1 - 2 * py / c->h) * c->tanh;
    for (int i = 0; i < 3; i++)
        d[i] = c->fwd[i] + sx * c->right[i] + sy * c->up[i];
    normalize3(d);
}

static char *suffixed(const char *path, const char *suffix) {
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash)) dot = path + strlen(path);
    size_t n = (size_t)(dot - path);
    char *s = malloc(n + strlen(suffix) + strlen(dot) + 1);
    if (!s) exit(1);
    memcpy(s, path, n);
    strcpy(s + n, suffix);
    strcat(s, dot);
    return s;
}

/* The camera rays that render_reference needs. */
typedef struct view {
    const camera *cam;
    const double *eye;
    int w, h;
    const double *dirs;  /* one per pixel centre */
    const double *w2o;   /* world to the reference's (the texture's object) space, or NULL */
    const double *plane; /* geometry the rays stop at: n.x = plane[3] (world), or NULL */
    const float *zbuf;   /* or a depth image: camera-space z (along the view axis) a pixel, or NULL */
} view;

/* Where pixel i's ray from eye along unit d (world) meets the geometry in
 * front of the camera, as a ray parameter; INFINITY if nothing is there. */
static double ray_limit(const view *v, size_t i, const double d[3]) {
    const double *eye = v->eye;
    double t = -1;
    if (v->plane) {
        const double *n = v->plane;
        double nd = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
        if (nd != 0) t = (n[3] - (n[0] * eye[0] + n[1] * eye[1] + n[2] * eye[2])) / nd;
    } else if (v->zbuf) {
        const double *f = v->cam->fwd;
        double z = v->zbuf[i], df = d[0] * f[0] + d[1] * f[1] + d[2] * f[2];
        if (z > 0 && isfinite(z) && df > 0) t = z / df;
    }
    return t > 0 ? t : INFINITY;
}

/* IMG-ref (the exact answer, spp x spp stratified rays a pixel) and IMG-err
 * beside the rendered image, and the image's error statistics. */
static int render_reference(const view *v, const float *img, const char *out, const input *refin, int spp) {
    int w = v->w, h = v->h, rc = 0;
    size_t n = (size_t)w * h;
    char err[512];
    float *rimg = malloc(n * sizeof(float)), *eimg = malloc(n * sizeof(float));
    double *errs = malloc(n * sizeof(double));
    if (!rimg || !eimg || !errs) exit(1);
    double t0 = tool_now_s();
    for (int y = 0; y < h; y++) /* the pixel's mean transmittance over spp x spp stratified rays */
        for (int x = 0; x < w; x++) {
            double sum = 0, d[3];
            for (int sy = 0; sy < spp; sy++)
                for (int sx = 0; sx < spp; sx++) {
                    if (spp == 1)
                        memcpy(d, v->dirs + 3 * ((size_t)y * w + x), sizeof d);
                    else
                        camera_ray(v->cam, x + (sx + 0.5) / spp, y + (sy + 0.5) / spp, d);
                    double e[3], q[3], tmax = ray_limit(v, (size_t)y * w + x, d);
                    double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                    if (v->w2o) { /* the reference lives in the texture's object space */
                        tool_xform(v->w2o, v->eye, d, e, q);
                        double l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]); /* object lengths */
                        for (int r = 0; r < 3; r++)
                            q[r] /= l;
                        tmax *= l;
                    } else {
                        memcpy(e, v->eye, sizeof e);
                        for (int r = 0; r < 3; r++)
                            q[r] = d[r] / dl;
                        tmax *= dl;
                    }
                    sum += exp(-vxt_source_integrate(&refin->src, e, q, 0, tmax));
                }
            rimg[(size_t)y * w + x] = (float)(sum / (spp * spp));
        }
    double tr = tool_now_s() - t0;
    double se = 0;
    for (size_t i = 0; i < n; i++) {
        errs[i] = (double)img[i] - rimg[i];
        se += errs[i] * errs[i];
        eimg[i] = (float)fabs(errs[i]);
    }
    tool_errstats es;
    tool_errstats_compute(errs, n, &es);
    double mse = se / (double)n;
    double psnr = mse > 0 ? 10 * log10(1 / mse) : INFINITY;
    char *rp = suffixed(out, "-ref"), *ep = suffixed(out, "-err");
    /* the error image is scaled x10 in the PNG so small errors show */
    if (strstr(out, ".png"))
        for (size_t i = 0; i < n; i++)
            eimg[i] = eimg[i] * 10 > 1 ? 1 : eimg[i] * 10;
    if (vxt_tool_write_image(rp, w, h, rimg, err, sizeof err) != 0 ||
        vxt_tool_write_image(ep, w, h, eimg, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        rc = 1;
    }
    printf("reference %s (exact, %d spp, %.1f ns/ray), error %s%s\n", rp, spp * spp,
           1e9 * tr / ((double)n * spp * spp), ep, strstr(out, ".png") ? " (|dT| x 10)" : " (|dT|)");
    printf("image |dT|: mean %.3g, p99 %.3g, max %.3g, PSNR %.2f dB\n", es.mean, es.p99, es.max, psnr);
    free(rp);
    free(ep);
    free(rimg);
    free(eimg);
    free(errs);
    return rc;
}

static int parse_level(const char *s, void *dst) {
    char *e;
    double v = strtod(s, &e);
    if (*e || e == s || !(v >= 0) || !isfinite(v)) return -1;
    *(double *)dst = v;
    return 0;
}

/* What can be checked before any work: the image path and the view; 0 if
 * fine, else the exit code (after a message). */
static int check_render_args(const char *out, int have_both, const double eye[3], const double at[3]) {
    char err[512];
    if (vxt_tool_check_image_path(out, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        return 1;
    }
    if (have_both && eye[0] == at[0] && eye[1] == at[1] && eye[2] == at[2]) {
        fprintf(stderr, "%s: render: --eye and --at are the same point: no view direction\n", prog);
        return EXIT_USAGE;
    }
    return 0;
}

typedef struct trace_job {
    const vxt_texture *t;
    const view *v;
    const double *origins, *dirs;
    int footprint;
    double level, *taus;
} trace_job;

/* tau of pixels [b, e): footprint lookups, a fixed level, the batch, or with
 * geometry (a depth plane or image) the segments from the eye to it. */
static void trace_range(void *ctx, size_t b, size_t e) {
    const trace_job *J = ctx;
    const vxt_texture *t = J->t;
    const view *v = J->v;
    const double *origins = J->origins, *dirs = J->dirs;
    double *taus = J->taus;
    if (v->plane || v->zbuf) {
        for (size_t i = b; i < e; i++) {
            const double *o = origins + 3 * i, *d = dirs + 3 * i;
            double tm = ray_limit(v, i, d), q[3];
            for (int k = 0; k < 3; k++)
                q[k] = o[k] + tm * d[k];
            taus[i] = isfinite(tm) ? vxt_trace_segment(t, o, q, NULL) : vxt_trace(t, o, d, NULL);
        }
        return;
    }
    /* a pixel's cone: its width grows by the pixel's size at unit focal distance */
    double spread = 2 * v->cam->tanh / v->cam->h;
    if (J->footprint)
        for (size_t i = b; i < e; i++)
            taus[i] = vxt_trace_footprint(t, origins + 3 * i, dirs + 3 * i, 0, spread, NULL);
    else if (J->level >= 0)
        for (size_t i = b; i < e; i++)
            taus[i] = vxt_trace_level(t, origins + 3 * i, dirs + 3 * i, J->level, NULL);
    else /* a batch answers each ray as vxt_trace does: any split gives the same bits */
        vxt_trace_batch(t, e - b, origins + 3 * b, dirs + 3 * b, taus + b, NULL);
}

/* Every pixel's tau, on `threads` threads, 4 rows a chunk: on 512^2 against the 20-cell
 * demo file, 2 threads 1.72-1.74x one (16 rows: 1.65-1.69x, the last chunks ran alone). */
static void trace_pixels(const vxt_texture *t, const view *v, size_t np, const double *origins,
                         const double *dirs, int footprint, double level, double *taus, int threads) {
    trace_job J = {t, v, origins, dirs, footprint, level, taus};
    tool_parallel(threads, np, 4 * (size_t)v->w, trace_range, &J);
}

/* Geometry the rays stop at: at most one kind, with level-0 lookups. */
static void check_geometry_args(int have_plane, const double plane[4], const char *depth, int footprint,
                                double level) {
    if ((have_plane || depth) && (footprint || level >= 0))
        die_usage("%s",
                  "--depth-plane and --depth stop rays at geometry: they read level 0, not --footprint or "
                  "--level");
    if (have_plane && depth) die_usage("%s", "--depth-plane or --depth: one kind of geometry");
    if (have_plane && !(plane[0] != 0 || plane[1] != 0 || plane[2] != 0))
        die_usage("%s", "--depth-plane expects a plane normal (nx ny nz) that is not zero");
}

/* Unset --at: the box centre; unset --eye: a three-quarter view that frames the box. */
static void default_view(const vxt_info *in, int have_eye, double eye[3], int have_at, double at[3]) {
    double c[3], ext = 0;
    for (int i = 0; i < 3; i++) {
        c[i] = 0.5 * (in->box_min[i] + in->box_max[i]);
        double e = in->box_max[i] - in->box_min[i];
        ext = e > ext ? e : ext;
    }
    if (!have_at) memcpy(at, c, sizeof c);
    if (!have_eye) {
        double dir[3] = {0.45, 0.35, 1};
        normalize3(dir);
        for (int i = 0; i < 3; i++)
            eye[i] = c[i] + 2.2 * ext * dir[i];
    }
}

/* The --depth image, w x h, or NULL (with a message) if it cannot be read. */
static float *read_depth(const char *depth, int w, int h) {
    char err[512];
    float *z = malloc((size_t)w * h * sizeof(float));
    if (!z || vxt_tool_read_exr_depth(depth, w, h, z, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, z ? err : "out of memory");
        free(z);
        return NULL;
    }
    return z;
}

/* Every pixel centre's ray from the eye (a failed allocation ends the tool). */
static void pixel_rays(const camera *cam, const double eye[3], double **dirs, double **origins) {
    size_t np = (size_t)cam->w * cam->h;
    *dirs = malloc(np * 3 * sizeof(double));
    *origins = malloc(np * 3 * sizeof(double));
    if (!*dirs || !*origins) {
        fprintf(stderr, "%s: out of memory\n", prog);
        exit(1);
    }
    for (int y = 0; y < cam->h; y++)
        for (int x = 0; x < cam->w; x++) {
            size_t i = (size_t)y * cam->w + x;
            camera_ray(cam, x + 0.5, y + 0.5, *dirs + 3 * i);
            memcpy(*origins + 3 * i, eye, 3 * sizeof *eye);
        }
}

/* What the transmittance image's pixels are traced with. */
typedef struct pixel_job {
    const vxt_texture *t;
    const view *v;
    const double *origins;
    int footprint;
    double level;
    int threads;
} pixel_job;

/* The transmittance image to out, timed, and with refin its reference and
 * error images (spp^2 rays a pixel); 0, or 1 after a message. */
static int render_tau(const pixel_job *P, const char *out, const input *refin, int spp) {
    const view *v = P->v;
    size_t np = (size_t)v->w * v->h;
    float *img = malloc(np * sizeof(float));
    double *taus = malloc(np * sizeof(double));
    if (!img || !taus) {
        fprintf(stderr, "%s: out of memory\n", prog);
        exit(1);
    }
    double t0 = tool_now_s();
    trace_pixels(P->t, v, np, P->origins, v->dirs, P->footprint, P->level, taus, P->threads);
    double tv = tool_now_s() - t0;
    for (size_t i = 0; i < np; i++)
        img[i] = (float)exp(-taus[i]);
    char err[512];
    int rc = 0;
    if (vxt_tool_write_image(out, v->w, v->h, img, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        rc = 1;
    }
    int nt = P->threads > 0 ? P->threads : tool_cores();
    printf("rendered %s: %d x %d, vxt %.1f ns/ray%s (wall time over %d thread%s)\n", out, v->w, v->h,
           1e9 * tv / (double)np, P->footprint ? " (footprint lookups)" : "", nt, nt == 1 ? "" : "s");
    if (refin && rc == 0) rc = render_reference(v, img, out, refin, spp);
    free(img);
    free(taus);
    return rc;
}

/* --lit: the lit image (and its reference) from the pixel directions; frees
 * what it is given. */
static int lit_and_free(vxt_texture *t, const vxt_info *in, const double eye[3], double *dirs, int w, int h,
                        const char *out, input *refin, const vxt_lighting *L, int threads) {
    lit_view lv = {eye, dirs, in->has_transform ? in->world_to_object : NULL, w, h, threads};
    char *rp = suffixed(out, "-ref"), *ep = suffixed(out, "-err");
    int rc = render_lit(t, &lv, out, refin, L, rp, ep);
    free(rp);
    free(ep);
    if (refin) free_input(refin);
    free(dirs);
    vxt_texture_free(t);
    return rc;
}

/* --lit's conflicts, and a file without radiance tables: 0, or the exit code. */
static int check_lit(int lit, int geometry, const vxt_info *in, const char *path) {
    if (lit && geometry)
        die_usage("%s",
                  "--lit renders whole rays at level 0: no --depth-plane, --depth, --footprint, --level or "
                  "--reference-spp");
    if (lit && !in->radiance) {
        fprintf(stderr,
                "%s: render --lit: %s has no radiance tables (bake it with --light DX DY DZ --radiance)\n",
                prog, path);
        return EXIT_USAGE;
    }
    return 0;
}

int cmd_render(int argc, char **argv) {
    const char *path = NULL, *out = NULL, *ref = NULL;
    int w = 512, h = 512, have_eye = 0, have_at = 0, footprint = 0, spp = 1, have_plane = 0, resident = 0,
        lit = 0, threads = 0;
    const char *depth = NULL;
    double plane[4], level = -1, eye[3], at[3], up[3] = {0, 1, 0}, fov = 40;
    volume_args va;
    volume_args_init(&va);
    int size[2] = {w, h};
    const opt opts[] = {
        {"-o", "--output", OPT_STRING, &out, 0, 0, 0, NULL, NULL, NULL},
        {"--size", NULL, OPT_PAIR, size, 1, 16384, 0, NULL, NULL, NULL},
        {"--eye", NULL, OPT_VEC3, eye, 0, 0, 0, &have_eye, NULL, NULL},
        {"--at", NULL, OPT_VEC3, at, 0, 0, 0, &have_at, NULL, NULL},
        {"--up", NULL, OPT_VEC3, up, 0, 0, 0, NULL, NULL, NULL},
        {"--fov", NULL, OPT_DOUBLE, &fov, 0, 0, 0, NULL, NULL, NULL},
        {"--reference", NULL, OPT_STRING, &ref, 0, 0, 0, NULL, NULL, NULL},
        {"--reference-spp", NULL, OPT_INT, &spp, 1, 64, 0, NULL, NULL, NULL},
        {"--footprint", NULL, OPT_SET, &footprint, 0, 0, 1, NULL, NULL, NULL},
        {"--depth-plane", NULL, OPT_VEC4, plane, 0, 0, 0, &have_plane, NULL, NULL},
        {"--depth", NULL, OPT_STRING, &depth, 0, 0, 0, NULL, NULL, NULL},
        {"--level", NULL, OPT_CHOICE, &level, 0, 0, 0, NULL, parse_level, "a level >= 0"},
        {"--half", NULL, OPT_SET, &resident, 0, 0, VXT_RESIDENT_F16, NULL, NULL, NULL},
        {"--resident", NULL, OPT_CHOICE, &resident, 0, 0, 0, NULL, parse_resident, "'f32', 'f16' or 'q8'"},
        {"--lit", NULL, OPT_SET, &lit, 0, 0, 1, NULL, NULL, NULL},
        {"--threads", NULL, OPT_INT, &threads, 1, 64, 0, NULL, NULL, NULL}};
    parse_args("render", argc, argv, opts, sizeof opts / sizeof *opts, &va, &path, 1);
    w = size[0];
    h = size[1];
    if (!path || !out)
        die_usage(
            "%s",
            "usage: vxt render FILE -o IMG.exr|IMG.png [--size W H] [--eye x y z] [--at x y z] "
            "[--up x y z] [--fov DEG] [--footprint | --level L] [--depth-plane nx ny nz d | --depth Z.exr] "
            "[--reference SCENE|VOLUME [--reference-spp N]] [--half | --resident f32|f16|q8] [--lit] "
            "[--threads N]");
    check_geometry_args(have_plane, plane, depth, footprint, level);
    if (!(fov > 0 && fov < 180)) {
        fprintf(stderr, "%s: --fov expects degrees in (0, 180), got %g\n", prog, fov);
        return EXIT_USAGE;
    }
    int bad = check_render_args(out, have_eye && have_at, eye, at);
    if (bad) return bad;
    vxt_texture *t = open_or_die(path, resident);
    input refin; /* the reference is read before anything is rendered */
    memset(&refin, 0, sizeof refin);
    if (ref) load_input(ref, &va, &refin);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    int bad_lit = check_lit(lit, have_plane || depth || footprint || level >= 0 || spp > 1, &in, path);
    if (bad_lit) return bad_lit;
    vxt_lighting L; /* the lit reference's light and emission, its sources checked before any work */
    if (lit && ref) lit_lighting(&in, &refin, ref, &L);
    default_view(&in, have_eye, eye, have_at, at);
    camera cam;
    if (camera_setup(&cam, eye, at, up, fov, w, h) != 0) {
        fprintf(stderr, "%s: render: --up is parallel to the view direction\n", prog);
        return EXIT_USAGE;
    }
    float *zbuf = depth ? read_depth(depth, w, h) : NULL; /* read and checked before rendering */
    if (depth && !zbuf) {
        vxt_texture_free(t);
        if (ref) free_input(&refin);
        return 1;
    }
    double *dirs, *origins;
    pixel_rays(&cam, eye, &dirs, &origins);
    if (lit) {
        free(origins);
        return lit_and_free(t, &in, eye, dirs, w, h, out, ref ? &refin : NULL, &L, threads);
    }
    view v = {&cam, eye, w, h, dirs, in.has_transform ? in.world_to_object : NULL, have_plane ? plane : NULL,
              zbuf};
    pixel_job pj = {t, &v, origins, footprint, level, threads};
    int rc = render_tau(&pj, out, ref ? &refin : NULL, spp);
    if (ref) free_input(&refin);
    free(dirs);
    free(origins);
    free(zbuf);
    vxt_texture_free(t);
    return rc;
}

/* ---------------------------------------------------------------- eval */
