/* Automatic resolution: the estimator blends exactly the samples a lookup
 * blends; a texture baked for a p99 target meets it on lines the baker never
 * saw, once written and read back; a coarser grid would not have; the choice is
 * recorded; impossible targets and bad options fail with a message. */
#include "../src/kinds/kind.h"
#include "testutil.h"

static vxt_scene *blob_scene(void) {
    vxt_scene *s = NULL;
    if (vxt_scene_create(NULL, &s) != VXT_OK) abort();
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.48, 0.52}, c2[3] = {0.3, 0.6, 0.4};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_gaussian(s, c, 0.18, 2.0);
    vxt_scene_add_gaussian(s, c2, 0.08, 3.0);
    return s;
}

/* Sum of tap weights times stored samples = the lookup, for both kernels. */
static void test_taps_match_lookups(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake(s, 6, 9, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    double worst[2] = {0, 0};
    for (int mode = 0; mode < 2; mode++) {
        vxt_texture_set_interp(t, mode ? VXT_INTERP_CUBIC : VXT_INTERP_BILINEAR);
        uint64_t rng = 9;
        for (int i = 0; i < 3000; i++) {
            double o[3], d[3];
            vxt_random_line(&rng, lo, hi, o, d);
            vxt__entry e;
            if (!vxt__ray_entry(t, o, d, &e)) continue;
            vxt__tap taps[64];
            int n = vxt__lookup_taps(t, e.f, e.x[0], e.x[1], e.x[2], e.x[3], taps);
            CHECK(n == (mode ? 64 : 16));
            double sum = 0, wsum = 0;
            for (int q = 0; q < n; q++) {
                sum += taps[q].w * vxt_sample(t, e.f, taps[q].j, taps[q].k, taps[q].a, taps[q].b);
                wsum += taps[q].w;
            }
            if (sum < 0) sum = 0;
            CHECK_NEAR(wsum, 1, 1e-5);
            worst[mode] = fmax(worst[mode], fabs(sum - vxt_trace(t, o, d, NULL)));
        }
    }
    printf("taps vs lookups: worst |difference| %.2e bilinear, %.2e cubic\n", worst[0], worst[1]);
    CHECK(worst[0] < 1e-5 && worst[1] < 1e-5);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* p99 |dT| of the file as written and read back, against the closed form,
 * on lines the baker never saw -- the worse of 30000 IUR lines and 30000 view
 * rays -- or, with segs, on 60000 segments between uniform points of the unit
 * box. */
static double written_p99(const vxt_texture *t, const vxt_scene *s, int segs, size_t *bytes) {
    void *buf = NULL;
    vxt_diag d;
    if (vxt_write_memory(t, &buf, bytes, &d) != VXT_OK) abort();
    vxt_texture *r = NULL;
    if (vxt_open_memory(buf, *bytes, NULL, &r, &d) != VXT_OK) abort();
    enum { N = 60000 };
    static double e[N];
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    uint64_t rng = segs ? 4242 : 777;
    for (int i = 0; i < N; i++) {
        double o[3], dir[3], b[3], len = INFINITY;
        if (segs) {
            for (int k = 0; k < 3; k++) {
                o[k] = vxt_random_uniform(&rng);
                b[k] = vxt_random_uniform(&rng);
            }
            len = sqrt((b[0] - o[0]) * (b[0] - o[0]) + (b[1] - o[1]) * (b[1] - o[1]) +
                       (b[2] - o[2]) * (b[2] - o[2]));
            for (int k = 0; k < 3; k++)
                dir[k] = (b[k] - o[k]) / len;
        } else if (i < N / 2) {
            vxt_random_line(&rng, lo, hi, o, dir);
        } else {
            vxt_random_view_ray(&rng, lo, hi, o, dir);
        }
        double got = segs ? vxt_trace_segment(r, o, b, NULL) : vxt_trace(r, o, dir, NULL);
        e[i] = fabs(exp(-got) - exp(-vxt_scene_integrate(s, o, dir, 0, len)));
    }
    vxt_texture_free(r);
    free(buf);
    if (segs) {
        qsort(e, N, sizeof *e, cmp_double);
        return e[N * 99 / 100];
    }
    qsort(e, N / 2, sizeof *e, cmp_double);
    qsort(e + N / 2, N / 2, sizeof *e, cmp_double);
    return fmax(e[N / 2 * 99 / 100], e[N / 2 + N / 2 * 99 / 100]);
}

/* A source baked for p99 |dT| <= E (searched on `rays` held-out lines a set,
 * checked on 30000), one level; *o gets the options (NULL texture: the bake
 * failed, said on stderr). */
static vxt_texture *auto_bake_for(const vxt_source *src, vxt_param param, int profiles, double E, int rays,
                                  vxt_bake_options *o) {
    vxt_bake_options_init(o);
    o->param = param;
    o->max_error = E;
    o->auto_resolution = 1;
    o->auto_rays = rays;
    o->levels = 1;
    o->threads = 2;
    o->profiles = profiles;
    vxt_texture *t = NULL;
    vxt_diag d;
    CHECK_RC(vxt_bake(src, o, &t, &d), VXT_OK);
    if (!t) fprintf(stderr, "auto bake%s: %s\n", profiles ? " with profiles" : "", d.message);
    return t;
}

/* The blob scene's bakes: p99 |dT| <= 0.04. */
static vxt_texture *auto_bake(const vxt_source *src, vxt_param param, int profiles, vxt_bake_options *o) {
    return auto_bake_for(src, param, profiles, 0.04, 1500, o);
}

static void test_meets_target(void) {
    vxt_scene *s = blob_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    vxt_texture *t = auto_bake(&src, VXT_PARAM_HEMIOCT, 0, &o); /* per-face tables */
    if (!t) {
        vxt_scene_free(s);
        return;
    }
    vxt_diag d;
    int cells = atoi(vxt_texture_meta(t, "vxt:bake.cells")),
        angles = atoi(vxt_texture_meta(t, "vxt:bake.angles"));
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    size_t bytes = 0;
    double p = written_p99(t, s, 0, &bytes);
    printf("auto for p99 |dT| <= 0.04: %d cells, %d angles, budget %g, %zu bytes; p99 on other lines %.4f\n",
           cells, angles, in.max_error, bytes, p);
    printf("  %s\n  %s\n", vxt_texture_meta(t, "vxt:auto.choice"), vxt_texture_meta(t, "vxt:auto.measured"));
    CHECK(vxt_texture_meta(t, "vxt:auto.target") != NULL);
    CHECK(vxt_texture_meta(t, "vxt:auto.estimates") != NULL);
    CHECK((int)in.angles[0] == angles && ((angles - 1) & (angles - 2)) == 0);
    CHECK(in.max_error > 0 && in.max_error <= 0.04);
    /* lines the baker never saw: the check's 30000 lines a set put its p99
     * within a few per cent (one standard deviation 2.1 %; from 3000 lines it
     * was off by up to 15 %), and its margin keeps fresh lines within the target */
    CHECK(strstr(vxt_texture_meta(t, "vxt:auto.measured"), "on 30000 other lines and 30000 view rays") !=
          NULL);
    CHECK(p <= 0.04);
    double checked = atof(vxt_texture_meta(t, "vxt:auto.measured") + 4); /* "p99 X (..." */
    CHECK(checked <= 0.04 * (1 - 2.5 * 0.021));
    CHECK(fabs(checked - p) <= 0.08 * p);
    /* the next coarser grid at the same directions and budget misses the target */
    static const int grid[] = {2, 3, 4, 5, 6, 8, 10, 12, 14, 16, 20, 24, 28, 32};
    int coarser = 0;
    for (int i = 1; i < 14; i++)
        if (grid[i] == cells) coarser = grid[i - 1];
    if (coarser) {
        vxt_bake_options f = o;
        f.auto_resolution = 0;
        f.cells = coarser;
        f.angles = angles;
        f.max_error = in.max_error;
        vxt_texture *c = NULL;
        CHECK_RC(vxt_bake(&src, &f, &c, &d), VXT_OK);
        size_t cb = 0;
        double pc = c ? written_p99(c, s, 0, &cb) : 0;
        printf("  %d cells instead: p99 %.4f (%zu bytes)\n", coarser, pc, cb);
        CHECK(pc > 0.04 * 0.9);
        vxt_texture_free(c);
    }
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* With depth profiles the target covers segments: checked on held-out
 * segments, the knots get half of it. */
static void test_profiles_cover_segments(void) {
    vxt_scene *s = blob_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    vxt_texture *t = auto_bake(&src, VXT_PARAM_PAIRS, 1, &o);
    if (!t) {
        vxt_scene_free(s);
        return;
    }
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    const char *seg = vxt_texture_meta(t, "vxt:auto.segments");
    size_t bytes = 0;
    double p = written_p99(t, s, 1, &bytes);
    printf("auto for p99 |dT| <= 0.04 with profiles: %s cells; p99 on other segments %.4f\n  %s\n  %s\n",
           vxt_texture_meta(t, "vxt:bake.cells"), p, seg ? seg : "(no vxt:auto.segments)",
           vxt_texture_meta(t, "vxt:auto.checks"));
    CHECK(seg != NULL);
    CHECK(in.profile_error == 0.02);
    CHECK(p <= 0.04);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

static void test_refusals(void) {
    vxt_scene *s = blob_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_HEMIOCT; /* per-face tables */
    o.auto_resolution = 1;
    vxt_texture *t = NULL;
    vxt_diag d;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG); /* no target */
    CHECK(strstr(d.message, "max_error") != NULL);
    o.max_error = 0.05;
    o.auto_rays = 10;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "auto_rays") != NULL);
    o.auto_rays = 200;
    o.auto_check_rays = 99;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "auto_check_rays = 99") != NULL);
    o.auto_check_rays = 1000;
    /* a target no grid within the limit reaches: fails and says the best it saw */
    o.max_error = 1e-7;
    o.error_metric = VXT_ERROR_TAU;
    o.threads = 2;
    vxt_scene *sph = NULL;
    vxt_scene_create(NULL, &sph);
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5};
    vxt_scene_set_box(sph, lo, hi);
    vxt_scene_add_sphere(sph, c, 0.3, 5.0);
    vxt_source_from_scene(sph, &src);
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_LIMIT);
    printf("impossible target: %s\n", d.message);
    CHECK(strstr(d.message, "best estimate") != NULL);
    CHECK(t == NULL);
    vxt_scene_free(sph);
    vxt_scene_free(s);
}

/* A real cloud where the search's estimate passes coarse grids that the
 * written check refuses (the Disney cloud at p99 |dT| <= 0.3: 12 cells
 * estimated, 0.35 written): the bake goes on to finer grids until one passes
 * instead of failing, and the file meets the target on lines it never saw. */
static void test_escalates(void) {
    vxt_source src;
    vxt_volume *v = test_load_wdas(&src);
    if (!v) return;
    vxt_diag d;
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_PAIRS;
    o.max_error = 0.3;
    o.auto_resolution = 1;
    o.levels = 1;
    o.threads = 2;
    vxt_texture *t = NULL;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_OK);
    if (!t) {
        fprintf(stderr, "auto bake of the Disney cloud: %s\n", d.message);
        vxt_volume_free(v);
        return;
    }
    const char *est = vxt_texture_meta(t, "vxt:auto.estimates"),
               *checks = vxt_texture_meta(t, "vxt:auto.checks");
    int cells = atoi(vxt_texture_meta(t, "vxt:bake.cells"));
    /* the first grid the estimate passed */
    int first = 0;
    for (const char *p = est; p && *p && !first;) {
        int c = 0, a = 0;
        double e = 0;
        if (sscanf(p, "%d/%d:%lf", &c, &a, &e) == 3 && e <= 0.3) first = c;
        p = strchr(p, ' ');
        p = p ? p + 1 : NULL;
    }
    void *buf = NULL;
    size_t bytes = 0;
    vxt_texture *r = NULL; /* the codec's rounding is applied on writing */
    CHECK_RC(vxt_write_memory(t, &buf, &bytes, &d), VXT_OK);
    CHECK_RC(vxt_open_memory(buf, bytes, NULL, &r, &d), VXT_OK);
    enum { N = 30000 }; /* IUR lines, then view rays */
    static double e[2 * N];
    uint64_t rng = 0xd15e;
    for (int i = 0; i < 2 * N; i++) {
        double or [3], dir[3], t0, t1;
        if (i < N)
            vxt_random_line(&rng, src.box_min, src.box_max, or, dir);
        else
            vxt_random_view_ray(&rng, src.box_min, src.box_max, or, dir);
        double ex = vxt__clip_box(src.box_min, src.box_max, or, dir, &t0, &t1) && t1 > t0
                        ? vxt_source_integrate(&src, or, dir, t0, t1)
                        : 0;
        e[i] = r ? fabs(exp(-vxt_trace(r, or, dir, NULL)) - exp(-ex)) : INFINITY;
    }
    qsort(e, N, sizeof *e, cmp_double);
    qsort(e + N, N, sizeof *e, cmp_double);
    printf("Disney cloud, p99 |dT| <= 0.3: %d cells (the estimate passed %d first), %zu bytes, p99 on other "
           "lines %.4f, view rays %.4f\n  %s\n",
           cells, first, bytes, e[N * 99 / 100], e[N + N * 99 / 100], checks);
    /* the written check refused what the estimate passed (the first file at the
     * full budget), and the bake went on -- to smaller budgets or finer grids
     * (estimated on IUR lines alone the search passed 12 cells and this went to
     * finer grids; with view rays in the estimate it passes 18) */
    double first_written = 0;
    CHECK(checks &&
          sscanf(strstr(checks, "p99 ") ? strstr(checks, "p99 ") : "", "p99 %lf", &first_written) == 1);
    CHECK(first > 0 && cells >= first && first_written > 0.3);
    CHECK(e[N * 99 / 100] <= 0.3 && e[N + N * 99 / 100] <= 0.3);
    vxt_texture_free(r);
    free(buf);
    vxt_texture_free(t);
    vxt_volume_free(v);
}

/* The promise on a scene none of the search's constants were measured on:
 * hard-edged spheres (examples/spheres.scene), whose rims the node grid
 * cannot resolve, at p99 |dT| <= 0.05 -- before view rays were checked, IUR
 * lines passed such files while view rays missed by a third. */
static void test_untuned(void) {
    vxt_scene *s = NULL;
    vxt_diag d;
    CHECK_RC(vxt_scene_create(NULL, &s), VXT_OK);
    CHECK_RC(vxt_scene_load(s, VXT_SOURCE_DIR "/examples/spheres.scene", &d), VXT_OK);
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    vxt_texture *t = auto_bake_for(&src, VXT_PARAM_PAIRS, 0, 0.05, 3000, &o); /* the default search */
    if (t) {
        size_t bytes = 0;
        double p = written_p99(t, s, 0, &bytes);
        printf("spheres, p99 |dT| <= 0.05: %s cells, %zu bytes, worse of 30000 fresh IUR lines and view rays "
               "p99 %.4f\n  %s\n",
               vxt_texture_meta(t, "vxt:bake.cells"), bytes, p, vxt_texture_meta(t, "vxt:auto.measured"));
        CHECK(p <= 0.05);
        vxt_texture_free(t);
    }
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    TEST_CASE("taps_match_lookups", test_taps_match_lookups());
    TEST_CASE("meets_target", test_meets_target());
    TEST_CASE("profiles_cover_segments", test_profiles_cover_segments());
    TEST_CASE("refusals", test_refusals());
    TEST_CASE("escalates", test_escalates());
    TEST_CASE("untuned", test_untuned());
    return test_report("test_autores");
}
