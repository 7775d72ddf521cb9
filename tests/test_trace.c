/* World-space traces: accuracy against the closed form for both direction
 * maps, convergence with resolution, misses, rays from inside, box edges and
 * corners, grazing rays, batches, many threads on one texture, and the box
 * clip's entry and exit faces. */
#include "../src/base/model.h" /* vxt__clip_box_axes */
#include "testutil.h"

#include <pthread.h>

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}
static void tool_sort(double *v, size_t n) {
    qsort(v, n, sizeof *v, cmp_double);
}

typedef struct err {
    double max_tau, rms_tau, max_T, rms_T;
} err;

static err measure(const vxt_texture *t, const vxt_scene *s, int n, uint64_t seed) {
    err e = {0, 0, 0, 0};
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int i = 0; i < n; i++) {
        double o[3], d[3];
        vxt_random_line(&seed, lo, hi, o, d);
        double a = vxt_trace(t, o, d, NULL), b = vxt_scene_integrate(s, o, d, 0, INFINITY);
        double et = fabs(a - b), eT = fabs(exp(-a) - exp(-b));
        e.max_tau = fmax(e.max_tau, et);
        e.max_T = fmax(e.max_T, eT);
        e.rms_tau += et * et;
        e.rms_T += eT * eT;
    }
    e.rms_tau = sqrt(e.rms_tau / n);
    e.rms_T = sqrt(e.rms_T / n);
    return e;
}

static void test_accuracy(void) {
    vxt_scene *s = test_cloud_scene();
    for (int p = 0; p < 2; p++) {
        vxt_texture *a = test_bake(s, 12, 12, (vxt_param)p, VXT_SAMPLE_F32, 2);
        vxt_texture *b = test_bake(s, 24, 24, (vxt_param)p, VXT_SAMPLE_F32, 2);
        err ea = measure(a, s, 20000, 11), eb = measure(b, s, 20000, 11);
        printf("param %d: 12/12 rms dT %.4f max %.3f; 24/24 rms dT %.4f max %.3f\n", p, ea.rms_T, ea.max_T,
               eb.rms_T, eb.max_T);
        /* measured: about 0.03 and 0.011 rms; a wrong face, frame or weight gives > 0.1 */
        CHECK(ea.rms_T < 0.05);
        CHECK(eb.rms_T < 0.02);
        CHECK(eb.rms_T < 0.6 * ea.rms_T); /* doubling resolution must pay */
        CHECK(eb.rms_tau < 0.6 * ea.rms_tau);
        CHECK(eb.max_T < 0.3);
        vxt_texture_free(a);
        vxt_texture_free(b);
    }
    vxt_scene_free(s);
}

static void test_miss_and_degenerate(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake(s, 4, 5, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    vxt_hit h = {.struct_size = sizeof h};
    double o[3] = {-1, 2, 0.5}, d[3] = {1, 0, 0};
    CHECK(vxt_trace(t, o, d, &h) == 0 && (h.flags & VXT_HIT_MISS) && h.face == -1 && h.transmittance == 1);
    double away[3] = {-1, 0, 0}, o2[3] = {-1, 0.5, 0.5};
    CHECK(vxt_trace(t, o2, away, &h) == 0 && (h.flags & VXT_HIT_MISS)); /* box behind the ray */
    double zero[3] = {0, 0, 0}, nan3[3] = {NAN, 0, 1};
    CHECK(vxt_trace(t, o2, zero, &h) == 0 && (h.flags & VXT_HIT_MISS));
    CHECK(vxt_trace(t, o2, nan3, &h) == 0 && (h.flags & VXT_HIT_MISS));
    double inf3[3] = {INFINITY, 0.5, 0.5};
    CHECK(vxt_trace(t, inf3, d, &h) == 0 && (h.flags & VXT_HIT_MISS));
    /* a NaN origin component once clipped as if on the box and answered a line's tau */
    double nan_o[3][3] = {{NAN, 0.5, -2}, {0.5, NAN, 0.5}, {0.5, 0.5, -INFINITY}}, up[3] = {0, 0, 1};
    for (int i = 0; i < 3; i++) {
        CHECK(vxt_trace(t, nan_o[i], up, &h) == 0 && (h.flags & VXT_HIT_MISS) && h.face == -1);
        CHECK(vxt_trace_segment(t, nan_o[i], o2, &h) == 0 && (h.flags & VXT_HIT_MISS));
    }
    vxt_texture_free(t);
    vxt_scene_free(s);
}

static void test_inside(void) {
    /* Uniform medium: the length-fraction estimate is exact. */
    vxt_scene *s;
    vxt_scene_create(NULL, &s);
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_sphere(s, c, 5, 2.0);
    vxt_texture *t = test_bake(s, 8, 9, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    vxt_hit h = {.struct_size = sizeof h};
    double o[3] = {0.3, 0.5, 0.5}, d[3] = {1, 0, 0};
    double tau = vxt_trace(t, o, d, &h);
    CHECK(h.flags & VXT_HIT_INSIDE);
    CHECK_NEAR(h.tau_chord, 2.0, 1e-5);
    CHECK_NEAR(tau, 2.0 * 0.7, 1e-5);
    CHECK_NEAR(h.t_in, 0.0, 0);
    CHECK_NEAR(h.t_out, 0.7, 1e-12);
    /* a ray from outside is not flagged */
    double o2[3] = {-0.5, 0.5, 0.5};
    vxt_trace(t, o2, d, &h);
    CHECK(!(h.flags & VXT_HIT_INSIDE) && h.face == 0);
    CHECK_NEAR(h.tau, 2.0, 1e-5);
    CHECK_NEAR(h.t_in, 0.5, 1e-12);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

static void test_edges_corners_grazing(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake(s, 16, 17, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 2);
    vxt_hit h = {.struct_size = sizeof h};
    /* through the corner (0,0,0) along the main diagonal: the three faces
     * that meet there agree (rays entering each a hair from the corner) and
     * the value is right, once the direction table is fine enough to resolve
     * the diagonal's crease (the chord is longest exactly there) */
    vxt_texture *fine = test_bake(s, 4, 65, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 2);
    double o[3] = {-1, -1, -1}, d[3] = {1, 1, 1};
    double tau = vxt_trace(fine, o, d, &h);
    double ex = vxt_scene_integrate(s, o, (double[3]){1 / sqrt(3), 1 / sqrt(3), 1 / sqrt(3)}, 0, INFINITY);
    CHECK(isfinite(tau) && (h.flags & VXT_HIT_EDGE));
    CHECK_NEAR(tau, ex, 0.1);
    for (int axis = 0; axis < 3; axis++) {
        double on[3] = {-1, -1, -1};
        for (int k = 0; k < 3; k++)
            if (k != axis) on[k] += 1e-7;
        vxt_hit hn = {.struct_size = sizeof hn};
        double tn = vxt_trace(fine, on, d, &hn);
        CHECK(hn.face == 2 * axis);
        CHECK_NEAR(tn, tau, 0.05);
    }
    vxt_texture_free(fine);
    /* along an edge line of the box, within the face plane y = 0, z = 0 */
    double oe[3] = {-1, 0, 0}, de[3] = {1, 0, 0};
    tau = vxt_trace(t, oe, de, &h);
    CHECK(isfinite(tau) && tau >= 0);
    CHECK_NEAR(tau, vxt_scene_integrate(s, oe, de, 0, INFINITY), 0.05);
    /* grazing: almost parallel to face z = 0, entering it at x = 0.3 */
    for (int i = 1; i <= 6; i++) {
        double eps = pow(10, -i);
        double og[3] = {-0.2, 0.5, -0.5 * eps}, dg[3] = {1, 0, eps};
        double a = vxt_trace(t, og, dg, &h);
        double n = sqrt(1 + eps * eps);
        double b = vxt_scene_integrate(s, og, (double[3]){1 / n, 0, eps / n}, 0, INFINITY);
        CHECK(isfinite(a) && a >= 0);
        CHECK_NEAR(a, b, 0.02 + 0.05 * b);
    }
    /* entry exactly on a cell border and on the face border */
    double ob[3] = {0.5, 0.25, -1}, db[3] = {0, 0, 1};
    double a = vxt_trace(t, ob, db, &h), b = vxt_scene_integrate(s, ob, db, 0, INFINITY);
    CHECK(h.face == 4);
    CHECK_NEAR(a, b, 0.02 * b + 1e-3);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

static void test_batch_matches_single(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake(s, 6, 7, VXT_PARAM_PAPER, VXT_SAMPLE_F32, 1);
    enum { N = 500 };
    double o[3 * N], d[3 * N], tau[N], tr[N];
    uint64_t rng = 21;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int i = 0; i < N; i++)
        vxt_random_line(&rng, lo, hi, o + 3 * i, d + 3 * i);
    vxt_trace_batch(t, N, o, d, tau, tr);
    int same = 1;
    for (int i = 0; i < N; i++) {
        vxt_hit h = {.struct_size = sizeof h};
        double x = vxt_trace(t, o + 3 * i, d + 3 * i, &h);
        if (x != tau[i] || h.tau != x || tr[i] != exp(-x)) same = 0;
    }
    CHECK(same);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

typedef struct job {
    const vxt_texture *t;
    const double *o, *d;
    double *out;
    int n;
} job;

static void *run(void *arg) {
    job *j = arg;
    for (int rep = 0; rep < 3; rep++)
        vxt_trace_batch(j->t, (size_t)j->n, j->o, j->d, j->out, NULL);
    return NULL;
}

static void threads_on(const vxt_texture *t) {
    enum { N = 4000, T = 8 };
    static double o[3 * N], d[3 * N], ref[N], out[T][N];
    uint64_t rng = 4;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int i = 0; i < N; i++)
        vxt_random_line(&rng, lo, hi, o + 3 * i, d + 3 * i);
    for (int i = 0; i < N; i++)
        ref[i] = vxt_trace(t, o + 3 * i, d + 3 * i, NULL);
    pthread_t th[T];
    job jobs[T];
    for (int i = 0; i < T; i++) {
        jobs[i] = (job){t, o, d, out[i], N};
        CHECK(pthread_create(&th[i], NULL, run, &jobs[i]) == 0);
    }
    for (int i = 0; i < T; i++)
        pthread_join(th[i], NULL);
    for (int i = 0; i < T; i++)
        CHECK(memcmp(out[i], ref, sizeof ref) == 0);
}

/* Batches on many threads at once: per-face tables (prefetched) and face
 * pairs above 1 MiB (sorted, each call with its own scratch). */
static void test_threads(void) {
    vxt_scene *s = test_cloud_scene();
    for (int kind = 0; kind < 2; kind++) {
        vxt_texture *t = kind ? test_bake(s, 12, 0, VXT_PARAM_PAIRS, VXT_SAMPLE_F32, 2)
                              : test_bake(s, 8, 9, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 2);
        CHECK(!kind || vxt_batch_scratch_size(t, 4000) > 0); /* the pair batches do sort */
        threads_on(t);
        vxt_texture_free(t);
    }
    vxt_scene_free(s);
}

static void test_corner_uniform(void) {
    /* uniform medium: the corner-to-corner diagonal is sigma * sqrt(3); linear
     * interpolation over directions cuts the crease, first order in the step */
    vxt_scene *s;
    vxt_scene_create(NULL, &s);
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_sphere(s, c, 5, 1.5);
    double prev = INFINITY;
    for (int n = 9; n <= 65; n = 2 * n - 1) {
        vxt_texture *t = test_bake(s, 2, n, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
        double o[3] = {-1, -1, -1}, d[3] = {1, 1, 1};
        double e = fabs(vxt_trace(t, o, d, NULL) - 1.5 * sqrt(3));
        printf("corner diagonal, %d directions: |dtau| %.4f\n", n, e);
        CHECK(e < 0.7 * prev); /* measured 0.64, 0.53, 0.54 */
        prev = e;
        vxt_texture_free(t);
    }
    CHECK(prev < 0.1);
    vxt_scene_free(s);
}

/* Per-face tables read a ray leaving within 10 degrees of its exit face's
 * plane, more obliquely than it entered, at its exit end (format-spec 7.3):
 * on an off-centre, non-cubic box that lowers the error on random lines
 * against the exact integral (measured: p99 |dT| 0.172 -> 0.160 at 16 cells /
 * 17^2 directions; at 32 / 33^2, max 0.49 -> 0.24 over 1e5 lines).  The flag is the bake's default, kept
 * by the file, and off it gives the entry-end answers of earlier readers. */
static void test_oblique_exits(void) {
    vxt_scene *s = NULL;
    double lo[3] = {0, 0, 0}, hi[3] = {2, 1, 0.6};
    double c[4][3] = {{0.3, 0.25, 0.15}, {1.6, 0.7, 0.45}, {1.1, 0.2, 0.5}, {0.6, 0.8, 0.3}};
    double sg[4] = {0.12, 0.1, 0.08, 0.15}, dn[4] = {8, 10, 12, 6};
    CHECK_RC(vxt_scene_create(NULL, &s), VXT_OK);
    CHECK_RC(vxt_scene_set_box(s, lo, hi), VXT_OK);
    for (int i = 0; i < 4; i++)
        CHECK_RC(vxt_scene_add_gaussian(s, c[i], sg[i], dn[i]), VXT_OK);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_HEMIOCT;
    o.cells = 16;
    o.angles = 17;
    o.levels = 1;
    vxt_texture *t = test_bake_with(s, &o);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.oblique_exits == 1);
    void *buf = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &buf, &n, NULL), VXT_OK);
    vxt_texture *back = NULL;
    CHECK_RC(vxt_open_memory(buf, n, NULL, &back, NULL), VXT_OK);
    vxt_texture_info(back, &in);
    CHECK(in.oblique_exits == 1); /* kept by the file (optional_features bit 0) */
    enum { LINES = 20000 };
    double p99[2], mx[2], mean[2];
    static double line_err[LINES];
    for (int on = 0; on < 2; on++) {
        CHECK_RC(vxt_texture_set_oblique_exits(back, on), VXT_OK);
        uint64_t rng = 3;
        mx[on] = mean[on] = 0;
        for (int i = 0; i < LINES; i++) {
            double org[3], d[3];
            vxt_random_line(&rng, lo, hi, org, d);
            double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), du[3] = {d[0] / l, d[1] / l, d[2] / l};
            double exact = vxt_scene_integrate(s, org, du, -INFINITY, INFINITY);
            line_err[i] = fabs(exp(-vxt_trace(back, org, d, NULL)) - exp(-exact));
            mx[on] = line_err[i] > mx[on] ? line_err[i] : mx[on];
            mean[on] += line_err[i] / LINES;
        }
        tool_sort(line_err, LINES);
        p99[on] = line_err[(int)(0.99 * LINES)];
    }
    printf("oblique exits: |dT| p99 %.4f (entry end always) -> %.4f, mean %.5f -> %.5f, max %.3f -> %.3f\n",
           p99[0], p99[1], mean[0], mean[1], mx[0], mx[1]);
    CHECK(p99[1] < 0.97 * p99[0]);
    CHECK(mean[1] < mean[0]);
    CHECK(mx[1] <= mx[0]);
    /* lines stored once keep their own rule; face pairs have none */
    vxt_texture *lo1 = NULL;
    o.lines_once = 1;
    lo1 = test_bake_with(s, &o);
    vxt_texture_info(lo1, &in);
    CHECK(in.oblique_exits == 0);
    CHECK_RC(vxt_texture_set_oblique_exits(lo1, 1), VXT_ERR_INVALID_ARG);
    vxt_texture_free(lo1);
    free(buf);
    vxt_texture_free(back);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* The branch-free clip against testutil's independent one, on lines of every
 * sort through an off-centre, non-cubic box (axis-parallel, -0 components,
 * origins on face planes, misses): the same interval, and faces named for the
 * ends -- the entry point on the entry face's plane, the direction crossing
 * it inward, no slab crossed later; the exit likewise. */
static void test_clip_faces(void) {
    const double lo[3] = {-2, 0.5, 3}, hi[3] = {1, 0.75, 10};
    uint64_t r = 31337;
    int lines = 0, bad = 0;
    for (int i = 0; i < 200000; i++) {
        double o[3], d[3];
        for (int k = 0; k < 3; k++) {
            o[k] = lo[k] + (hi[k] - lo[k]) * (3 * test_uniform(&r) - 1);
            d[k] = 2 * test_uniform(&r) - 1;
        }
        if (i % 5 == 1) d[i % 3] = 0;
        if (i % 7 == 2) d[(i + 1) % 3] = -0.0;
        if (i % 11 == 3) o[i % 3] = (i & 1) ? hi[i % 3] : lo[i % 3];
        if (d[0] == 0 && d[1] == 0 && d[2] == 0) continue;
        double t0 = 0, t1 = 0, r0, r1;
        int in = -9, out = -9;
        int got = vxt__clip_box_axes(lo, hi, o, d, &t0, &t1, &in, &out),
            want = test_clip(lo, hi, o, d, &r0, &r1);
        if (want &&
            !(got && fabs(t0 - r0) <= 1e-12 * (1 + fabs(r0)) && fabs(t1 - r1) <= 1e-12 * (1 + fabs(r1)))) {
            bad++;
            continue;
        }
        if (!got || !(t1 > t0)) continue;
        lines++;
        for (int end = 0; end < 2; end++) {
            int f = end ? out : in, a = f / 2;
            double t = end ? t1 : t0, plane = (f & 1) ? hi[a] : lo[a];
            int inward = (f & 1) ? d[a] < 0 : d[a] > 0;
            int ok = f >= 0 && f < 6 && d[a] != 0 && inward != end &&
                     fabs(o[a] + t * d[a] - plane) <= 1e-12 * (hi[a] - lo[a] + fabs(plane));
            for (int k = 0; k < 3 && ok; k++) /* no slab crossed after the entry, or before the exit */
                if (d[k] != 0) {
                    double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
                    double near = ta < tb ? ta : tb, far = ta < tb ? tb : ta;
                    ok = end ? far >= t1 - 1e-12 * (1 + fabs(t1)) : near <= t0 + 1e-12 * (1 + fabs(t0));
                }
            bad += !ok;
        }
    }
    printf("clip: %d lines through the box, %d wrong intervals or faces\n", lines, bad);
    CHECK(lines > 20000);
    CHECK(bad == 0);
}

int main(int argc, char **argv) {
    TEST_CASE("accuracy", test_accuracy());
    TEST_CASE("corner_uniform", test_corner_uniform());
    TEST_CASE("miss_and_degenerate", test_miss_and_degenerate());
    TEST_CASE("inside", test_inside());
    TEST_CASE("edges_corners_grazing", test_edges_corners_grazing());
    TEST_CASE("batch_matches_single", test_batch_matches_single());
    TEST_CASE("threads", test_threads());
    TEST_CASE("oblique_exits", test_oblique_exits());
    TEST_CASE("clip_faces", test_clip_faces());
    return test_report("test_trace");
}
