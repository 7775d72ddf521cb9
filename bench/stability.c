/* vxt_stability: where the method fails (DESIGN.md's list), measured.
 *
 * Grazing angles and the paper map's corner, convergence as resolution doubles
 * for both direction maps, box edges / corners / cell borders, thin structures,
 * optical depths from 1e-6 to 1e3, and viewers on, near and inside the box.
 * Every case also checks for NaN/Inf and negative values.  Writes Markdown.
 *
 * usage: vxt_stability OUT.md */
#include "vxt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static uint64_t rng_state = 99;
static double uni(void) {
    return vxt_random_uniform(&rng_state);
}

/* The demo scene (examples/cloud.scene) */
static vxt_scene *cloud(void) {
    vxt_scene *s;
    vxt_diag d;
    if (vxt_scene_create(NULL, &s) != VXT_OK ||
        vxt_scene_load(s, VXT_SOURCE_DIR "/examples/cloud.scene", &d) != VXT_OK) {
        fprintf(stderr, "vxt_stability: %s\n", d.message);
        exit(1);
    }
    return s;
}

/* A source whose density is a scene's times `scale` (optical depth scales with it). */
typedef struct scaled {
    vxt_source src;
    double scale;
} scaled;
static double scaled_density(void *u, const double p[3]) {
    scaled *z = u;
    return z->scale * z->src.density(z->src.user, p);
}
static double scaled_integrate(void *u, const double o[3], const double d[3], double t0, double t1) {
    scaled *z = u;
    return z->scale * z->src.integrate(z->src.user, o, d, t0, t1);
}

static vxt_texture *bake_source(const vxt_source *src, int cells, int angles, vxt_param p) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = cells;
    o.angles = angles;
    o.param = p;
    vxt_texture *t = NULL;
    if (vxt_bake(src, &o, &t, NULL) != VXT_OK) abort();
    return t;
}

static vxt_texture *bake(const vxt_scene *s, int cells, int angles, vxt_param p) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    return bake_source(&src, cells, angles, p);
}

/* A random line (vxt_random_line: isotropic uniform) through the unit box. */
static void random_line(double o[3], double d[3]) {
    static const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    vxt_random_line(&rng_state, lo, hi, o, d);
}

typedef struct acc {
    double max, sum2;
    long n, bad; /* bad: NaN, Inf or negative */
} acc;

static void add(acc *a, double got, double want) {
    if (!isfinite(got) || got < 0) {
        a->bad++;
        return;
    }
    double e = fabs(exp(-got) - exp(-want));
    a->max = fmax(a->max, e);
    a->sum2 += e * e;
    a->n++;
}
static double rms(const acc *a) {
    return a->n ? sqrt(a->sum2 / a->n) : 0;
}

/* A ray entering face z = 0 at a random point, `theta` from the normal. */
static void grazing_ray(double theta, double o[3], double d[3]) {
    double phi = 2 * M_PI * uni(), x = 0.05 + 0.9 * uni(), y = 0.05 + 0.9 * uni();
    d[0] = sin(theta) * cos(phi);
    d[1] = sin(theta) * sin(phi);
    d[2] = cos(theta);
    for (int i = 0; i < 3; i++)
        o[i] = (i == 0 ? x : i == 1 ? y : 0) - 1e-3 * d[i];
}

/* 1. Grazing angles, both maps at equal size, and the paper map's corner. */
static void grazing(FILE *md, const vxt_scene *s) {
    /* 1. grazing angles, both maps at equal size */
    fprintf(
        md,
        "## 1. Grazing entry, both direction maps at equal size (16 cells, 33² directions: 1.9 M values), "
        "and "
        "face pairs of about that size (18 cells: 2.0 M values)\n\n"
        "Rays enter the face z = 0 at random points, θ from its normal, random azimuth; 4000 rays a row.\n\n"
        "| θ | hemioct max / rms \\|ΔT\\| | paper max / rms \\|ΔT\\| | pairs max / rms \\|ΔT\\| | bad "
        "|\n|---|---|---|---|---|\n");
    vxt_texture *th = bake(s, 16, 33, VXT_PARAM_HEMIOCT), *tp = bake(s, 16, 33, VXT_PARAM_PAPER),
                *tq = bake(s, 18, 0, VXT_PARAM_PAIRS);
    static const double thetas[] = {0, 30, 60, 80, 85, 89, 89.9, 89.99, 89.9999};
    for (size_t i = 0; i < sizeof thetas / sizeof thetas[0]; i++) {
        acc ah = {0}, ap = {0}, aq = {0};
        for (int k = 0; k < 4000; k++) {
            double o[3], d[3];
            grazing_ray(thetas[i] * M_PI / 180, o, d);
            double want = vxt_scene_integrate(s, o, d, 0, INFINITY);
            add(&ah, vxt_trace(th, o, d, NULL), want);
            add(&ap, vxt_trace(tp, o, d, NULL), want);
            add(&aq, vxt_trace(tq, o, d, NULL), want);
        }
        fprintf(md, "| %g° | %.4f / %.4f | %.4f / %.4f | %.4f / %.4f | %ld |\n", thetas[i], ah.max, rms(&ah),
                ap.max, rms(&ap), aq.max, rms(&aq), ah.bad + ap.bad + aq.bad);
    }
    /* the paper map's corner: alpha = beta -> 90 */
    fprintf(md, "\nThe paper map's corner, α = β → 90° (d ∝ (tan α, tan α, 1)), 2000 rays a row:\n\n"
                "| α = β | hemioct max | paper max | bad |\n|---|---|---|---|\n");
    static const double corners[] = {45, 80, 85, 89, 89.9, 89.99};
    for (size_t i = 0; i < sizeof corners / sizeof corners[0]; i++) {
        acc ah = {0}, ap = {0};
        double ta = tan(corners[i] * M_PI / 180);
        for (int k = 0; k < 2000; k++) {
            double d[3] = {ta, ta, 1}, l = sqrt(2 * ta * ta + 1),
                   o[3] = {0.05 + 0.45 * uni(), 0.05 + 0.45 * uni(), 0};
            for (int a = 0; a < 3; a++)
                d[a] /= l;
            for (int a = 0; a < 3; a++)
                o[a] -= 1e-3 * d[a];
            double want = vxt_scene_integrate(s, o, d, 0, INFINITY);
            add(&ah, vxt_trace(th, o, d, NULL), want);
            add(&ap, vxt_trace(tp, o, d, NULL), want);
        }
        fprintf(md, "| %g° | %.4f | %.4f | %ld |\n", corners[i], ah.max, ap.max, ah.bad + ap.bad);
    }
    vxt_texture_free(th);
    vxt_texture_free(tp);
    vxt_texture_free(tq);
}

/* 2. Convergence as direction resolution doubles. */
static void convergence(FILE *md, const vxt_scene *s) {
    /* 2. convergence */
    fprintf(md, "\n## 2. Convergence as direction resolution doubles (32 cells; 20000 random lines, "
                "vxt_random_line)\n\n"
                "| angles | hemioct max / rms | paper max / rms | rate (rms, hemioct / paper) "
                "|\n|---|---|---|---|\n");
    double prev_h = 0, prev_p = 0;
    for (int n = 9; n <= 65; n = 2 * n - 1) {
        vxt_texture *a = bake(s, 32, n, VXT_PARAM_HEMIOCT), *b = bake(s, 32, n, VXT_PARAM_PAPER);
        acc ah = {0}, ap = {0};
        rng_state = 7;
        for (int k = 0; k < 20000; k++) {
            double o[3], d[3];
            random_line(o, d);
            double want = vxt_scene_integrate(s, o, d, 0, INFINITY);
            add(&ah, vxt_trace(a, o, d, NULL), want);
            add(&ap, vxt_trace(b, o, d, NULL), want);
        }
        char rate[64] = "";
        if (prev_h > 0)
            snprintf(rate, sizeof rate, "%.2f / %.2f", log2(prev_h / rms(&ah)), log2(prev_p / rms(&ap)));
        fprintf(md, "| %d | %.4f / %.5f | %.4f / %.5f | %s |\n", n, ah.max, rms(&ah), ap.max, rms(&ap), rate);
        prev_h = rms(&ah);
        prev_p = rms(&ap);
        vxt_texture_free(a);
        vxt_texture_free(b);
    }
}

/* 3. Box edges, corners and cell borders; 4. the viewer on, near and inside the box. */
static void edges_and_viewers(FILE *md, const vxt_scene *s) {
    /* 3. edges, corners, cell borders */
    vxt_texture *t = bake(s, 16, 33, VXT_PARAM_HEMIOCT);
    fprintf(md, "\n## 3. Box edges, corners and cell borders (16 cells, 33² directions)\n\n"
                "| case | τ exact | τ vxt | \\|ΔT\\| | \\|Δτ\\| to a ray 1e-7 away | bad "
                "|\n|---|---|---|---|---|---|\n");
    struct {
        const char *name;
        double o[3], d[3], off[3];
    } cases[] = {
        {"main diagonal through corner (0,0,0)", {-1, -1, -1}, {1, 1, 1}, {1e-7, 1e-7, 0}},
        {"along the edge y = z = 0", {-1, 0, 0}, {1, 0, 0}, {0, 1e-7, 1e-7}},
        {"through the edge x = 0, z = 0 at 45°", {-0.5, 0.5, -0.5}, {1, 0, 1}, {0, 0, 1e-7}},
        {"normal entry on a cell border (x = 0.5)", {0.5, 0.3, -1}, {0, 0, 1}, {1e-7, 0, 0}},
        {"oblique entry on a cell corner (0.5, 0.5)", {0.5, 0.5, -1}, {0.3, -0.2, 1}, {1e-7, 1e-7, 0}},
        {"tangent to the face z = 0", {-1, 0.5, 0}, {1, 0, 0}, {0, 0, 1e-7}},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double *d = cases[i].d, l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]),
               dn[3] = {d[0] / l, d[1] / l, d[2] / l};
        double o2[3];
        for (int a = 0; a < 3; a++)
            o2[a] = cases[i].o[a] + cases[i].off[a];
        double want = vxt_scene_integrate(s, cases[i].o, dn, 0, INFINITY);
        double got = vxt_trace(t, cases[i].o, d, NULL), got2 = vxt_trace(t, o2, d, NULL);
        int bad = !isfinite(got) || got < 0 || !isfinite(got2) || got2 < 0;
        fprintf(md, "| %s | %.4f | %.4f | %.4f | %.2g | %d |\n", cases[i].name, want, got,
                fabs(exp(-got) - exp(-want)), fabs(got2 - got), bad);
    }

    /* 4. viewer on, near and inside the box */
    fprintf(md, "\n## 4. Viewer on, near and inside the box (16 cells, 33² directions)\n\n"
                "Rays toward +x from x = x0 at (y, z) = (0.47, 0.52); inside, vxt returns the chord's τ "
                "times the share "
                "of the chord ahead of the viewer.\n\n| x0 | τ exact (ahead) | τ vxt | \\|ΔT\\| | flags "
                "|\n|---|---|---|---|---|\n");
    static const double xs[] = {-1, -0.1, -1e-6, 0, 1e-6, 0.1, 0.3, 0.5, 0.9, 0.999999};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        double o[3] = {xs[i], 0.47, 0.52}, d[3] = {1, 0, 0};
        vxt_hit h = {.struct_size = sizeof h};
        double got = vxt_trace(t, o, d, &h), want = vxt_scene_integrate(s, o, d, 0, INFINITY);
        fprintf(md, "| %g | %.4f | %.4f | %.4f | %s%s%s |\n", xs[i], want, got, fabs(exp(-got) - exp(-want)),
                h.flags & VXT_HIT_INSIDE ? "inside " : "", h.flags & VXT_HIT_EDGE ? "edge " : "",
                h.flags & VXT_HIT_MISS ? "miss" : "");
    }
    vxt_texture_free(t);
}

/* 5. Optical depth from 1e-6 to 1e3. */
static void depth_range(FILE *md, const vxt_scene *s) {
    /* 5. optical depth from 1e-6 to 1e3 */
    fprintf(md,
            "\n## 5. Optical depth from 1e-6 to 1e3 (the cloud's density scaled; 16 cells, 33² directions; "
            "5000 random lines)\n\n| scale | mean τ | max \\|Δτ\\| / τ_max | max \\|ΔT\\| | bad "
            "|\n|---|---|---|---|---|\n");
    for (double sc = 1e-6; sc <= 1e3 * 1.01; sc *= 10) {
        scaled z;
        vxt_source_from_scene(s, &z.src);
        z.scale = sc;
        vxt_source src = z.src;
        src.density = scaled_density;
        src.integrate = scaled_integrate;
        src.user = &z;
        vxt_texture *tt = bake_source(&src, 16, 33, VXT_PARAM_HEMIOCT);
        acc a = {0};
        double maxrel = 0, tmax = 0, mean = 0;
        rng_state = 3;
        for (int k = 0; k < 5000; k++) {
            double o[3], d[3];
            random_line(o, d);
            double want = sc * vxt_scene_integrate(s, o, d, 0, INFINITY), got = vxt_trace(tt, o, d, NULL);
            add(&a, got, want);
            maxrel = fmax(maxrel, fabs(got - want));
            tmax = fmax(tmax, want);
            mean += want / 5000;
        }
        fprintf(md, "| %g | %.3g | %.3g | %.3g | %ld |\n", sc, mean, tmax > 0 ? maxrel / tmax : 0, a.max,
                a.bad);
        vxt_texture_free(tt);
    }
}

/* 6. Thin sharp structures. */
static void thin(FILE *md) {
    /* 6. thin structures */
    fprintf(
        md,
        "\n## 6. Thin sharp structures: one Gaussian of width σ at the centre (τ through it ≈ 1; 16 cells, "
        "33² "
        "directions; 5000 random lines)\n\n| σ | max \\|ΔT\\| | rms \\|ΔT\\| | bad |\n|---|---|---|---|\n");
    for (double sg = 0.2; sg > 0.004; sg /= 2) {
        vxt_scene *c;
        vxt_scene_create(NULL, &c);
        double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, ctr[3] = {0.5, 0.5, 0.5};
        vxt_scene_set_box(c, lo, hi);
        vxt_scene_add_gaussian(c, ctr, sg, 1 / (sg * sqrt(2 * M_PI)));
        vxt_texture *tt = bake(c, 16, 33, VXT_PARAM_HEMIOCT);
        acc a = {0};
        rng_state = 5;
        for (int k = 0; k < 5000; k++) {
            double o[3], d[3];
            random_line(o, d);
            add(&a, vxt_trace(tt, o, d, NULL), vxt_scene_integrate(c, o, d, 0, INFINITY));
        }
        fprintf(md, "| %g | %.4f | %.4f | %ld |\n", sg, a.max, rms(&a), a.bad);
        vxt_texture_free(tt);
        vxt_scene_free(c);
    }
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: vxt_stability OUT.md\n");
        return 2;
    }
    FILE *md = fopen(argv[1], "w");
    if (!md) return 1;
    vxt_scene *s = cloud();
    fprintf(md,
            "# Stability where the method fails\n\nReproduce: `scripts/bench.sh` (this file is bench/results/"
            "stability.md). Scene: the 12-Gaussian cloud in a unit box unless said otherwise; error is "
            "\\|ΔT\\| against "
            "the closed form; *bad* counts NaN, Inf or negative answers (all zero means it degrades "
            "gracefully).\n\n");

    grazing(md, s);
    convergence(md, s);
    edges_and_viewers(md, s);
    depth_range(md, s);
    vxt_scene_free(s);
    thin(md);
    fclose(md);
    return 0;
}
