/* Direction parameterizations: round trips, boundary = tangent directions,
 * the paper's corner, and half-float conversion through the container. */
#include "testutil.h"

static void random_hemi(uint64_t *rng, double d[3]) {
    double z = test_uniform(rng), ph = 2 * M_PI * test_uniform(rng), r = sqrt(1 - z * z);
    d[0] = r * cos(ph);
    d[1] = r * sin(ph);
    d[2] = z;
}

static void test_round_trip(vxt_param p) {
    uint64_t rng = 3;
    double worst = 0;
    for (int i = 0; i < 20000; i++) {
        double d[3], back[3], fa, fb;
        random_hemi(&rng, d);
        vxt_param_from_dir(p, 33, d, &fa, &fb);
        CHECK(fa >= 0 && fa <= 32 && fb >= 0 && fb <= 32);
        vxt_param_to_dir(p, 33, fa, fb, back);
        double e = fabs(back[0] - d[0]) + fabs(back[1] - d[1]) + fabs(back[2] - d[2]);
        worst = e > worst ? e : worst;
    }
    printf("param %d: worst round-trip error %.3g\n", (int)p, worst);
    CHECK(worst < 1e-9);
}

static void test_boundary_is_tangent(vxt_param p) {
    uint32_t n = 9;
    for (uint32_t a = 0; a < n; a++)
        for (uint32_t b = 0; b < n; b++) {
            double d[3];
            vxt_param_to_dir(p, n, a, b, d);
            CHECK_NEAR(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1.0, 1e-12);
            CHECK(d[2] >= 0);
            int edge = a == 0 || b == 0 || a == n - 1 || b == n - 1;
            if (edge)
                CHECK(fabs(d[2]) < 1e-12);
            else
                CHECK(d[2] > 1e-3);
        }
    /* the centre sample is the normal */
    double c[3];
    vxt_param_to_dir(p, n, 4, 4, c);
    CHECK_NEAR(c[2], 1.0, 1e-15);
}

static void test_paper_angles(void) {
    /* alpha = atan(dS/dN), beta = atan(dUp/dN), regular in angle: n = 7 is 30 deg */
    double d[3];
    vxt_param_to_dir(VXT_PARAM_PAPER, 7, 4, 3, d); /* alpha = +30, beta = 0 */
    CHECK_NEAR(atan2(d[0], d[2]) * 180 / M_PI, 30.0, 1e-12);
    CHECK_NEAR(d[1], 0.0, 1e-15);
    vxt_param_to_dir(VXT_PARAM_PAPER, 7, 5, 1, d); /* alpha = 60, beta = -60 */
    CHECK_NEAR(atan2(d[0], d[2]) * 180 / M_PI, 60.0, 1e-12);
    CHECK_NEAR(atan2(d[1], d[2]) * 180 / M_PI, -60.0, 1e-12);
    /* an alpha = 90 edge sample (beta finite) is the limit direction +S */
    vxt_param_to_dir(VXT_PARAM_PAPER, 7, 6, 2, d);
    CHECK_NEAR(d[0], 1.0, 1e-15);
    /* the corner alpha = beta = 90 is the diagonal of the horizon quadrant */
    vxt_param_to_dir(VXT_PARAM_PAPER, 7, 6, 6, d);
    CHECK_NEAR(d[0], sqrt(0.5), 1e-15);
    CHECK_NEAR(d[1], sqrt(0.5), 1e-15);
    CHECK(d[2] == 0);
}

static void test_hemioct_formula(void) {
    /* p = (x, y)/(|x|+|y|+z); (s, t) = (px + py, px - py) */
    double d[3] = {0.3, -0.5, 0.8}, fa, fb;
    vxt_param_from_dir(VXT_PARAM_HEMIOCT, 3, d, &fa, &fb);
    double l1 = 0.3 + 0.5 + 0.8, s = (0.3 - 0.5) / l1, t = (0.3 + 0.5) / l1;
    CHECK_NEAR(fa, s + 1, 1e-15); /* n = 3: coordinate = (s + 1) / 2 * 2 */
    CHECK_NEAR(fb, t + 1, 1e-15);
}

int main(int argc, char **argv) {
    TEST_CASE("round_trip_hemioct", test_round_trip(VXT_PARAM_HEMIOCT));
    TEST_CASE("round_trip_paper", test_round_trip(VXT_PARAM_PAPER));
    TEST_CASE("boundary_is_tangent_hemioct", test_boundary_is_tangent(VXT_PARAM_HEMIOCT));
    TEST_CASE("boundary_is_tangent_paper", test_boundary_is_tangent(VXT_PARAM_PAPER));
    TEST_CASE("paper_angles", test_paper_angles());
    TEST_CASE("hemioct_formula", test_hemioct_formula());
    return test_report("test_param");
}
