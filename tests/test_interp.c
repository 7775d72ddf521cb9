/* Catmull-Rom interpolation over directions: it reproduces the stored samples,
 * is continuous with a continuous slope across direction samples, never
 * answers below zero, beats bilinear on the same table of a smooth scene, is
 * recorded in the file, and answers the same through the stream and lazy
 * readers as through a whole-file open. */
#include "testutil.h"

static vxt_texture *bake(const vxt_scene *s, int cells, int angles, vxt_interp interp, double max_error) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_HEMIOCT; /* per-face tables */
    o.cells = cells;
    o.angles = angles;
    o.interp = interp;
    o.levels = 2;
    o.tile_cells = 4;
    o.max_error = max_error;
    return test_bake_with(s, &o);
}

static vxt_scene *blob_scene(void) {
    vxt_scene *s = NULL;
    if (vxt_scene_create(NULL, &s) != VXT_OK) abort();
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.48, 0.52};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_gaussian(s, c, 0.18, 3.0);
    return s;
}

/* Lookup at a spatial sample of face f with fractional direction coordinates. */
static double at(const vxt_texture *t, int f, uint32_t j, uint32_t k, double fa, double fb) {
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    double uv[2], d[3];
    vxt_sample_position(t, f, j, k, uv);
    vxt_param_to_dir(in.param, in.angles[0], fa, fb, d);
    return vxt_lookup_dir(t, f, uv[0], uv[1], d);
}

static void test_reproduces_samples(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = bake(s, 6, 9, VXT_INTERP_CUBIC, 0);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.interp == VXT_INTERP_CUBIC);
    double worst = 0;
    for (int f = 0; f < 6; f++)
        for (uint32_t k = 0; k < in.faces[f].grid[1]; k += 2)
            for (uint32_t j = 0; j < in.faces[f].grid[0]; j += 3)
                for (uint32_t b = 0; b < in.angles[1]; b++)
                    for (uint32_t a = 0; a < in.angles[0]; a++) {
                        double want = vxt_sample(t, f, j, k, a, b), got = at(t, f, j, k, a, b);
                        worst = fmax(worst, fabs(got - want) / (1 + want));
                    }
    printf("cubic at the samples: worst relative difference %.2e\n", worst);
    CHECK(worst < 1e-5);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Across every direction sample line of a few cells: no jump in value and no
 * jump in slope (Catmull-Rom is C1); bilinear on the same table has slope
 * jumps, which shows the probe can see one. */
static void test_continuity(void) {
    vxt_scene *s = blob_scene();
    vxt_texture *t = bake(s, 4, 9, VXT_INTERP_CUBIC, 0);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    const double h = 1e-3;
    double jump[2] = {0, 0}, kink[2] = {0, 0}, scale = 0;
    for (int mode = 0; mode < 2; mode++) {
        vxt_texture_set_interp(t, mode ? VXT_INTERP_BILINEAR : VXT_INTERP_CUBIC);
        for (int f = 0; f < 6; f++)
            for (uint32_t j = 1; j < 4; j++)
                for (double fb = 0.25; fb < in.angles[1] - 1; fb += 1.0)
                    for (uint32_t a = 1; a + 1 < in.angles[0]; a++) {
                        double l2 = at(t, f, j, 2, a - 2 * h, fb), l1 = at(t, f, j, 2, a - h, fb);
                        double r1 = at(t, f, j, 2, a + h, fb), r2 = at(t, f, j, 2, a + 2 * h, fb);
                        /* each side extrapolated to the sample line: a step shows as a gap */
                        jump[mode] = fmax(jump[mode], fabs((2 * l1 - l2) - (2 * r1 - r2)));
                        /* one-sided slopes on either side of the sample line */
                        kink[mode] = fmax(kink[mode], fabs((r2 - r1) / h - (l1 - l2) / h));
                        scale = fmax(scale, fabs(r2 - r1) / h);
                    }
    }
    printf("across direction samples: jump %.2e cubic, %.2e bilinear; slope jump %.3f cubic, %.3f bilinear "
           "(largest slope %.3f)\n",
           jump[0], jump[1], kink[0], kink[1], scale);
    CHECK(jump[0] < 0.05 * h * scale);
    CHECK(kink[0] < 0.02 * scale);
    CHECK(kink[1] > 0.1 * scale);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* A hard-edged sphere makes the cubic overshoot; the answer stays >= 0. */
static void test_nonnegative(void) {
    vxt_scene *s = NULL;
    if (vxt_scene_create(NULL, &s) != VXT_OK) abort();
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_sphere(s, c, 0.2, 8.0);
    vxt_texture *t = bake(s, 6, 9, VXT_INTERP_CUBIC, 0);
    uint64_t rng = 5;
    double low = INFINITY;
    int bad = 0;
    for (int i = 0; i < 50000; i++) {
        double o[3], d[3];
        vxt_random_line(&rng, lo, hi, o, d);
        double tau = vxt_trace(t, o, d, NULL);
        if (!isfinite(tau)) bad++;
        low = fmin(low, tau);
    }
    printf("sphere, cubic: lowest tau %.3g over 5e4 rays, %d non-finite\n", low, bad);
    CHECK(bad == 0);
    CHECK(low >= 0);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median and p99 of |dT| over n random rays against the closed form. */
static void ray_error(const vxt_texture *t, const vxt_scene *s, int n, double *med, double *p99) {
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    double *e = malloc(sizeof *e * (size_t)n);
    uint64_t rng = 17;
    for (int i = 0; i < n; i++) {
        double o[3], d[3];
        vxt_random_line(&rng, lo, hi, o, d);
        e[i] = fabs(exp(-vxt_trace(t, o, d, NULL)) - exp(-vxt_scene_integrate(s, o, d, 0, INFINITY)));
    }
    qsort(e, (size_t)n, sizeof *e, cmp_double);
    *med = e[n / 2];
    *p99 = e[n * 99 / 100];
    free(e);
}

/* The same table read both ways: fine cells and coarse directions, where the
 * direction error dominates and the cubic should cut it. */
static void test_accuracy(void) {
    vxt_scene *s = blob_scene();
    vxt_texture *t = bake(s, 24, 9, VXT_INTERP_BILINEAR, 0);
    double m[2], p[2];
    ray_error(t, s, 40000, &m[0], &p[0]);
    vxt_texture_set_interp(t, VXT_INTERP_CUBIC);
    ray_error(t, s, 40000, &m[1], &p[1]);
    printf("blob, 24 cells, 9 x 9 directions: median |dT| %.2e bilinear, %.2e cubic (%.2fx); p99 %.2e, %.2e "
           "(%.2fx)\n",
           m[0], m[1], m[0] / m[1], p[0], p[1], p[0] / p[1]);
    CHECK(m[1] < 0.7 * m[0]);
    CHECK(p[1] < p[0]);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Written and read back: the choice survives, and the whole-file, lazy and
 * streamed readers answer the same, also for quadtree tables and coarse levels. */
static void test_file_and_readers(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = bake(s, 8, 9, VXT_INTERP_CUBIC, 0.01);
    void *buf = NULL;
    size_t size = 0;
    vxt_diag d;
    CHECK_RC(vxt_write_memory(t, &buf, &size, &d), VXT_OK);
    vxt_texture *whole = NULL, *lazy = NULL;
    CHECK_RC(vxt_open_memory(buf, size, NULL, &whole, &d), VXT_OK);
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.lazy = 1;
    CHECK_RC(vxt_open_memory(buf, size, &oo, &lazy, &d), VXT_OK);
    vxt_stream *st = NULL;
    CHECK_RC(vxt_stream_create(NULL, &st, &d), VXT_OK);
    for (size_t off = 0; off < size; off += 777)
        CHECK_RC(vxt_stream_feed(st, (const char *)buf + off, size - off < 777 ? size - off : 777, &d),
                 VXT_OK);
    CHECK_RC(vxt_stream_finish(st, &d), VXT_OK);
    const vxt_texture *streamed = vxt_stream_texture(st);
    if (whole && lazy && streamed) {
        vxt_info in = {.struct_size = sizeof in};
        vxt_texture_info(whole, &in);
        CHECK(in.interp == VXT_INTERP_CUBIC);
        double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
        uint64_t rng = 3;
        int differ = 0;
        for (int i = 0; i < 5000; i++) {
            double o[3], dir[3];
            vxt_random_line(&rng, lo, hi, o, dir);
            double a = vxt_trace(whole, o, dir, NULL);
            if (vxt_trace(lazy, o, dir, NULL) != a || vxt_trace(streamed, o, dir, NULL) != a) differ++;
            if (vxt_trace_level(lazy, o, dir, 1, NULL) != vxt_trace_level(whole, o, dir, 1, NULL)) differ++;
        }
        printf("cubic quadtree file: %zu bytes; lazy and streamed readers differ on %d of 5000 rays\n", size,
               differ);
        CHECK(differ == 0);
    }
    vxt_stream_free(st);
    vxt_texture_free(whole);
    vxt_texture_free(lazy);
    free(buf);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    TEST_CASE("reproduces_samples", test_reproduces_samples());
    TEST_CASE("continuity", test_continuity());
    TEST_CASE("nonnegative", test_nonnegative());
    TEST_CASE("accuracy", test_accuracy());
    TEST_CASE("file_and_readers", test_file_and_readers());
    return test_report("test_interp");
}
