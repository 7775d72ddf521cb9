/* The two line sets the library measures on, checked for where they land:
 * IUR lines against Cauchy-Crofton (a line meeting a convex body K meets a
 * convex B inside it with probability area(B) / area(K)), view rays against
 * an independent generator of the same definition (the eye uniform on the
 * sphere of radius twice the diagonal, by normalised Gaussians; the aim
 * uniform in the box), sub-box by sub-box. */
#include "testutil.h"

enum { N = 200000 };

static const double lo[3] = {-1, 0, 0}, hi[3] = {2, 1, 0.5};

/* The 8 octant sub-boxes of the box and one off-centre slab. */
static void sub_box(int b, double blo[3], double bhi[3]) {
    for (int k = 0; k < 3; k++) {
        double mid = 0.5 * (lo[k] + hi[k]);
        if (b < 8) {
            blo[k] = (b >> k) & 1 ? mid : lo[k];
            bhi[k] = (b >> k) & 1 ? hi[k] : mid;
        } else { /* x in [1.4, 1.9]: away from the centre */
            blo[k] = k == 0 ? 1.4 : lo[k];
            bhi[k] = k == 0 ? 1.9 : hi[k];
        }
    }
}

static int hits(const double blo[3], const double bhi[3], const double o[3], const double d[3]) {
    double t0, t1;
    return test_clip(blo, bhi, o, d, &t0, &t1) && t1 > t0;
}

static double area(const double a[3], const double b[3]) {
    double x = b[0] - a[0], y = b[1] - a[1], z = b[2] - a[2];
    return 2 * (x * y + y * z + x * z);
}

static void test_iur_lines(void) {
    uint64_t rng = 11;
    static double o[N][3], d[N][3];
    for (int i = 0; i < N; i++)
        vxt_random_line(&rng, lo, hi, o[i], d[i]);
    double worst = 0;
    for (int b = 0; b < 9; b++) {
        double blo[3], bhi[3];
        sub_box(b, blo, bhi);
        long c = 0;
        for (int i = 0; i < N; i++)
            c += hits(blo, bhi, o[i], d[i]);
        double p = area(blo, bhi) / area(lo, hi), sd = sqrt(p * (1 - p) / N),
               z = fabs(c / (double)N - p) / sd;
        worst = fmax(worst, z);
        CHECK(z < 4.5);
    }
    printf("IUR lines: hit fractions of 9 sub-boxes within %.2f standard deviations of area ratios\n", worst);
}

/* The reference: the same definition drawn another way. */
static void reference_view_ray(uint64_t *rng, double o[3], double d[3]) {
    double g[3], len = 0, diag = 0, l2 = 0;
    for (int k = 0; k < 3; k++) { /* Box-Muller: a direction uniform on the sphere */
        double u1 = vxt_random_uniform(rng) + 1e-300, u2 = vxt_random_uniform(rng);
        g[k] = sqrt(-2 * log(u1)) * cos(6.283185307179586 * u2);
        len += g[k] * g[k];
        diag += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    }
    for (int k = 0; k < 3; k++) {
        o[k] = 0.5 * (lo[k] + hi[k]) + 2 * sqrt(diag) * g[k] / sqrt(len);
        d[k] = lo[k] + (hi[k] - lo[k]) * vxt_random_uniform(rng) - o[k];
        l2 += d[k] * d[k];
    }
    for (int k = 0; k < 3; k++)
        d[k] /= sqrt(l2);
}

static void test_view_rays(void) {
    uint64_t rng = 12, ref = 99;
    static double o[N][3], d[N][3], ro[N][3], rd[N][3];
    double diag = sqrt(9 + 1 + 0.25), mean[3] = {0, 0, 0}, worst_r = 0, worst_d = 0;
    for (int i = 0; i < N; i++) {
        vxt_random_view_ray(&rng, lo, hi, o[i], d[i]);
        reference_view_ray(&ref, ro[i], rd[i]);
        double r = 0, dl = 0;
        for (int k = 0; k < 3; k++) {
            double c = o[i][k] - 0.5 * (lo[k] + hi[k]);
            r += c * c;
            dl += d[i][k] * d[i][k];
            mean[k] += c / (2 * diag) / N;
        }
        worst_r = fmax(worst_r, fabs(sqrt(r) - 2 * diag));
        worst_d = fmax(worst_d, fabs(sqrt(dl) - 1));
        CHECK(hits(lo, hi, o[i], d[i])); /* aimed inside: every ray meets the box */
    }
    CHECK(worst_r < 1e-9 * diag && worst_d < 1e-12);
    /* the eye's direction: mean of a uniform unit vector is 0, sd 1/sqrt(3N) a component */
    for (int k = 0; k < 3; k++)
        CHECK(fabs(mean[k]) < 4.5 / sqrt(3.0 * N));
    double worst = 0;
    for (int b = 0; b < 9; b++) {
        double blo[3], bhi[3];
        sub_box(b, blo, bhi);
        long c = 0, cr = 0;
        for (int i = 0; i < N; i++) {
            c += hits(blo, bhi, o[i], d[i]);
            cr += hits(blo, bhi, ro[i], rd[i]);
        }
        double p = 0.5 * (c + cr) / N, sd = sqrt(2 * p * (1 - p) / N), z = fabs((c - cr) / (double)N) / sd;
        worst = fmax(worst, z);
        CHECK(z < 4.5);
        CHECK(c / (double)N >= 0.125 * (b < 8) - 0.01); /* at least the rays aimed into the octant */
    }
    printf("view rays: eyes at 2 diagonals within %.1e, hit fractions of 9 sub-boxes within %.2f standard "
           "deviations of the reference generator's\n",
           worst_r, worst);
}

int main(int argc, char **argv) {
    TEST_CASE("iur_lines", test_iur_lines());
    TEST_CASE("view_rays", test_view_rays());
    return test_report("test_random");
}
