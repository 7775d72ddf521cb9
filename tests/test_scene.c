/* Closed-form line integrals against fine numerical quadrature, and the scene
 * text format (values, defaults, diagnostics). */
#include "testutil.h"

/* Composite Simpson with many panels on the density alone: independent of the
 * closed forms under test. */
static double simpson(const vxt_scene *s, const double o[3], const double d[3], double a, double b, int n) {
    double h = (b - a) / n, sum = 0;
    for (int i = 0; i <= n; i++) {
        double t = a + i * h, p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
        double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * vxt_scene_density(s, p);
    }
    return sum * h / 3;
}

static void test_gaussian_closed_form(void) {
    vxt_scene *s = test_cloud_scene();
    uint64_t rng = 7;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    double worst = 0;
    for (int i = 0; i < 200; i++) {
        double o[3], d[3], a, b;
        vxt_random_line(&rng, lo, hi, o, d);
        double exact = vxt_scene_integrate(s, o, d, 0, INFINITY);
        /* clip by hand: the Simpson reference must see the same segment */
        if (!test_clip(lo, hi, o, d, &a, &b)) a = b = 0;
        /* stay a hair inside the box: the density is clipped to it */
        double in = 1e-12 * (b - a);
        double ref = b > a ? simpson(s, o, d, a + in, b - in, 20000) : 0;
        double e = fabs(exact - ref) / (1e-3 + ref);
        worst = e > worst ? e : worst;
    }
    printf("gaussian mixture: worst relative error vs Simpson %.3g\n", worst);
    CHECK(worst < 1e-7);
    /* partial segments add up */
    double o[3] = {-0.5, 0.47, 0.52}, d[3] = {1, 0, 0};
    double whole = vxt_scene_integrate(s, o, d, 0, 10);
    double parts = vxt_scene_integrate(s, o, d, 0, 0.9) + vxt_scene_integrate(s, o, d, 0.9, 10);
    CHECK_NEAR(whole, parts, 1e-12 * whole);
    CHECK(whole > 0.5);
    vxt_scene_free(s);
}

static void test_single_gaussian_through_centre(void) {
    /* A line through the centre of an unclipped Gaussian: A s sqrt(2 pi). */
    vxt_scene *s;
    CHECK_RC(vxt_scene_create(NULL, &s), VXT_OK);
    double lo[3] = {-10, -10, -10}, hi[3] = {10, 10, 10}, c[3] = {0.3, -0.2, 0.1};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_gaussian(s, c, 0.5, 2.0);
    double o[3] = {0.3, -0.2, -9.5}, d[3] = {0, 0, 1};
    CHECK_NEAR(vxt_scene_integrate(s, o, d, 0, INFINITY), 2.0 * 0.5 * sqrt(2 * M_PI), 1e-12);
    /* far tail: erfc form keeps relative precision */
    double o2[3] = {0.3, -0.2, 4.0};
    double tail = vxt_scene_integrate(s, o2, d, 0, INFINITY);
    double expect = 2.0 * 0.5 * sqrt(M_PI / 2) * erfc((4.0 - 0.1) / (0.5 * sqrt(2)));
    CHECK(tail > 0);
    CHECK_NEAR(tail / expect, 1.0, 1e-9);
    vxt_scene_free(s);
}

static void test_sphere_chord(void) {
    vxt_scene *s;
    CHECK_RC(vxt_scene_create(NULL, &s), VXT_OK);
    double lo[3] = {0, 0, 0}, hi[3] = {2, 2, 2}, c[3] = {1, 1, 1};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_sphere(s, c, 0.5, 3.0);
    double o[3] = {-1, 1.3, 1}, d[3] = {1, 0, 0};
    /* chord at distance 0.3 from the centre: 2 sqrt(0.25 - 0.09) = 0.8 */
    CHECK_NEAR(vxt_scene_integrate(s, o, d, 0, INFINITY), 3.0 * 0.8, 1e-12);
    /* the segment stops inside the sphere */
    CHECK_NEAR(vxt_scene_integrate(s, o, d, 0, 2.0), 3.0 * (1.0 - 0.6), 1e-12);
    /* a miss */
    double o3[3] = {-1, 1.6, 1};
    CHECK(vxt_scene_integrate(s, o3, d, 0, INFINITY) == 0);
    /* a sphere larger than the box is clipped: uniform box */
    vxt_scene *u;
    vxt_scene_create(NULL, &u);
    vxt_scene_set_box(u, lo, hi);
    vxt_scene_add_sphere(u, c, 10, 0.25);
    double od[3] = {-1, -1, -1}, dd[3] = {1 / sqrt(3), 1 / sqrt(3), 1 / sqrt(3)};
    CHECK_NEAR(vxt_scene_integrate(u, od, dd, 0, INFINITY), 0.25 * 2 * sqrt(3), 1e-12);
    vxt_scene_free(u);
    vxt_scene_free(s);
}

static void test_numeric_source(void) {
    /* The numeric integrator (no exact callback) agrees with the closed form. */
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_source num = src;
    num.integrate = NULL;
    num.step = 1.0 / 512;
    uint64_t rng = 99;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int i = 0; i < 50; i++) {
        double o[3], d[3];
        vxt_random_line(&rng, lo, hi, o, d);
        double e = vxt_source_integrate(&src, o, d, 0, 20), n = vxt_source_integrate(&num, o, d, 0, 20);
        /* the box clip is a discontinuity: panel-limited, absolute near corners */
        CHECK_NEAR(n, e, 2e-3 * e + 1e-5);
        /* the panels cover the part inside the box, so a segment to infinity is the same segment */
        CHECK(vxt_source_integrate(&num, o, d, 0, INFINITY) == n);
    }
    /* with no step, panels a 256th of the box's least edge: through the centre, as the closed form */
    num.step = 0;
    double oc[3] = {-1, 0.5, 0.5}, dc[3] = {1, 0, 0};
    double e = vxt_source_integrate(&src, oc, dc, 0, 3);
    CHECK(e > 0.1);
    CHECK_NEAR(vxt_source_integrate(&num, oc, dc, 0, INFINITY), e, 1e-4 * e);
    vxt_scene_free(s);
}

static void test_parse(void) {
    vxt_scene *s;
    vxt_diag d;
    vxt_scene_create(NULL, &s);
    const char *ok =
        "# comment\n  box -1 -2 -3 1 2 3  # trailing\n\ngaussian 0 0 0 0.5 1\r\nsphere 0 0 0 1 2\n";
    CHECK_RC(vxt_scene_parse(s, ok, strlen(ok), "ok.scene", &d), VXT_OK);
    double lo[3], hi[3];
    vxt_scene_box(s, lo, hi);
    CHECK(lo[0] == -1 && lo[1] == -2 && lo[2] == -3 && hi[0] == 1 && hi[1] == 2 && hi[2] == 3);
    double p[3] = {0, 0, 0};
    CHECK_NEAR(vxt_scene_density(s, p), 3.0, 1e-15);
    double far[3] = {5, 0, 0};
    CHECK(vxt_scene_density(s, far) == 0);
    vxt_scene_free(s);

    struct {
        const char *text, *needle;
    } bad[] = {
        {"box 0 0 0 1 1\n", "bad.scene:1: expected 6 numbers"},
        {"\n\ncloud 1 2 3\n", "bad.scene:3: unknown item 'cloud'"},
        {"gaussian 0 0 0 -1 1\n", "bad.scene:1: gaussian needs sigma > 0"},
        {"sphere 0 0 0 1 nan\n", "bad.scene:1: sphere density is 'nan', not a finite number"},
        {"box 0 0 0 1 1 1\nbox 0 0 0 2 2 2\n", "bad.scene:2: a second 'box' line (the first is on line 1)"},
        {"box 1 0 0 0 1 1\n", "bad.scene:1: box needs min < max"},
        {"gaussian 0 0 0 1 1 7\n", "bad.scene:1: expected 5 numbers"},
        {"gaussian 0 0 0 1x 1\n", "gaussian sigma is '1x', not a finite number"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        vxt_scene_create(NULL, &s);
        vxt_result r = vxt_scene_parse(s, bad[i].text, strlen(bad[i].text), "bad.scene", &d);
        CHECK(r == VXT_ERR_PARSE);
        if (!strstr(d.message, bad[i].needle)) {
            fprintf(stderr, "message '%s' lacks '%s'\n", d.message, bad[i].needle);
            test_failures++;
        }
        vxt_scene_free(s);
    }
    /* without a box line the box bounds the items (Gaussians to 4 sigma) */
    vxt_scene_create(NULL, &s);
    const char *nobox = "gaussian 1 1 1 0.25 1\nsphere 3 1 1 0.5 1\n";
    CHECK_RC(vxt_scene_parse(s, nobox, strlen(nobox), "nobox", &d), VXT_OK);
    vxt_scene_box(s, lo, hi);
    CHECK(lo[0] == 0 && hi[0] == 3.5 && lo[1] == 0 && hi[1] == 2);
    vxt_scene_free(s);
    vxt_scene_create(NULL, &s);
    CHECK_RC(vxt_scene_load(s, "/nonexistent/x.scene", &d), VXT_ERR_IO);
    CHECK(strstr(d.message, "/nonexistent/x.scene") != NULL);
    CHECK_RC(vxt_scene_load(s, VXT_SOURCE_DIR "/examples", &d), VXT_ERR_IO); /* a directory */
    CHECK(strstr(d.message, "not a regular file") != NULL);
    vxt_scene_free(s);
}

static void test_noise_cloud(void) {
    vxt_scene *s;
    vxt_diag d;
    vxt_scene_create(NULL, &s);
    const char *txt = "box 0 0 0 1 1 1\nnoise 0.5 0.5 0.5 0.45 0.35 0.4 6 4 7\n";
    CHECK_RC(vxt_scene_parse(s, txt, strlen(txt), "noise.scene", &d), VXT_OK);
    double out[3] = {0.5, 0.5, 0.92}, in[3] = {0.5, 0.5, 0.5};
    CHECK(vxt_scene_density(s, out) == 0); /* outside the ellipsoid (rz = 0.4) */
    CHECK(vxt_scene_density(s, in) > 0);
    /* the numeric integral against an independent fine Simpson rule */
    uint64_t rng = 17;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, worst = 0, total = 0;
    for (int i = 0; i < 40; i++) {
        double o[3], dd[3];
        vxt_random_line(&rng, lo, hi, o, dd);
        double a = -INFINITY, b = INFINITY;
        for (int k = 0; k < 3; k++) {
            double ta = (lo[k] - o[k]) / dd[k], tb = (hi[k] - o[k]) / dd[k];
            a = fmax(a, fmin(ta, tb));
            b = fmin(b, fmax(ta, tb));
        }
        double got = vxt_scene_integrate(s, o, dd, 0, INFINITY);
        double ref = b > a ? simpson(s, o, dd, a, b, 200000) : 0;
        worst = fmax(worst, fabs(got - ref) / (ref + 1e-2));
        total += got;
    }
    printf("noise cloud: numeric integral vs 2e5-panel Simpson, worst relative %.3g\n", worst);
    CHECK(worst < 1e-4);
    CHECK(total > 1);
    vxt_scene_free(s);
    /* the same seed gives the same cloud; another seed another one */
    vxt_scene *a, *b;
    vxt_scene_create(NULL, &a);
    vxt_scene_create(NULL, &b);
    double c[3] = {0.5, 0.5, 0.5}, r[3] = {0.4, 0.4, 0.4}, p[3] = {0.45, 0.52, 0.47};
    CHECK_RC(vxt_scene_add_noise(a, c, r, 1, 3, 1), VXT_OK);
    CHECK_RC(vxt_scene_add_noise(b, c, r, 1, 3, 2), VXT_OK);
    CHECK(vxt_scene_density(a, p) != vxt_scene_density(b, p));
    CHECK_RC(vxt_scene_add_noise(a, c, r, 1, 13, 1), VXT_ERR_INVALID_ARG);
    vxt_scene_free(a);
    vxt_scene_free(b);
    /* an extent whose square overflows (fuzz_scene found one: NaN integrals) */
    double far[3] = {0, 0, 0};
    vxt_scene *e;
    vxt_scene_create(NULL, &e);
    CHECK_RC(vxt_scene_add_gaussian(e, far, 6e307, 1), VXT_ERR_INVALID_ARG);
    far[0] = 1e151;
    CHECK_RC(vxt_scene_add_sphere(e, far, 1, 1), VXT_ERR_INVALID_ARG);
    CHECK(vxt_scene_item_count(e) == 0);
    vxt_scene_free(e);
    const char *huge = "gaussian 83E68 11111111111111111111 88 06E307 1\n";
    vxt_scene_create(NULL, &s);
    CHECK_RC(vxt_scene_parse(s, huge, strlen(huge), "huge", &d), VXT_ERR_PARSE);
    CHECK(strstr(d.message, "huge:1: gaussian needs sigma > 0") != NULL &&
          strstr(d.message, "1e150") != NULL);
    vxt_scene_free(s);
    /* a radius of 6.7e43 (fuzz_scene found it): a chord of ~1e43 needs more panels than a
     * long holds, counted in double and capped (float-cast-overflow under the sanitizers) */
    const char *wide = "noise 0.11 0 0.332 6.7e43 1 0.332 1 1 4\n";
    vxt_scene_create(NULL, &s);
    CHECK_RC(vxt_scene_parse(s, wide, strlen(wide), "wide", &d), VXT_OK);
    double wo[3] = {0.11, 0, -1}, wd[3] = {0, 0, 1}, wx[3] = {-1, 0, 0.332}, wdx[3] = {1, 0, 0};
    double tz = vxt_scene_integrate(s, wo, wd, 0, INFINITY), tx = vxt_scene_integrate(s, wx, wdx, 0, 1e44);
    CHECK(tz > 0 && isfinite(tz) && tx >= 0 && isfinite(tx));
    vxt_scene_free(s);
    const char *bad = "noise 0.5 0.5 0.5 0.4 0.4 0.4 1 2.5 7\n";
    vxt_scene_create(NULL, &s);
    CHECK_RC(vxt_scene_parse(s, bad, strlen(bad), "bad", &d), VXT_ERR_PARSE);
    CHECK(strstr(d.message, "integer octaves") != NULL);
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    TEST_CASE("noise_cloud", test_noise_cloud());
    TEST_CASE("gaussian_closed_form", test_gaussian_closed_form());
    TEST_CASE("single_gaussian_through_centre", test_single_gaussian_through_centre());
    TEST_CASE("sphere_chord", test_sphere_chord());
    TEST_CASE("numeric_source", test_numeric_source());
    TEST_CASE("parse", test_parse());
    return test_report("test_scene");
}
