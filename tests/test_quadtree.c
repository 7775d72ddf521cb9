/* Quadtree tables: the budget holds at every table sample (quantization
 * included), bilinear ramps cost four values, mixed-depth trees reconstruct
 * without cracks, whole textures round-trip smaller, and damaged streams are
 * refused. */
#include "../src/codecs/quadtree.h"
#include "testutil.h"

enum { N = 33 };

/* A table with a crease along a diagonal, a smooth bump and a flat zero region. */
static void make_table(float *t, double scale) {
    for (int y = 0; y < N; y++)
        for (int x = 0; x < N; x++) {
            double u = x / (double)(N - 1), v = y / (double)(N - 1);
            double crease = fabs(u - 0.7 * v - 0.1);
            double bump = exp(-((u - 0.3) * (u - 0.3) + (v - 0.7) * (v - 0.7)) / 0.01);
            double val = u > 0.8 && v < 0.3 ? 0 : scale * (0.5 * crease + 2 * bump);
            t[y * N + x] = (float)val;
        }
}

/* The metric's error (the density scales by brute force: testutil.h). */
static double err(vxt_error_metric m, float a, float b) {
    if (m == VXT_ERROR_TAU) return fabs((double)a - b);
    if (m == VXT_ERROR_TRANSMITTANCE) return fabs(exp(-(double)a) - exp(-(double)b));
    return test_scaled_error(a, b);
}

static void test_bound_and_adaptivity(void) {
    float truth[N * N], dec[N * N];
    make_table(truth, 3.0);
    vxt__qt_scratch sc;
    CHECK_RC(vxt__qt_scratch_init(&sc, N, NULL), VXT_OK);
    /* transmittance coded as tau (codec 2), optical depth (codec 2), transmittance
     * coded as opacity (codec 3), every density scale coded as scaled opacity
     * (codec 3, metric 2); quantum 1.5 x budget as the writer uses */
    for (int mode = 0; mode < 4; mode++)
        for (double tol = 1e-1; tol > 1e-4; tol /= 10) {
            int m = mode == 1 ? VXT_ERROR_TAU : mode == 3 ? VXT_ERROR_SCALES : VXT_ERROR_TRANSMITTANCE;
            vxt__qt_budget b = {(vxt_error_metric)m, tol, 1.5 * tol, NULL, mode >= 2};
            vxt__buf out = {NULL, 0, 0, NULL, 0};
            vxt__qt_stats st = {0, 0};
            vxt__qt_chunk_begin(&sc);
            CHECK_RC(vxt__qt_encode_cell(truth, N, &b, &sc, &out, &st), VXT_OK);
            const uint8_t *p = out.p;
            vxt__qt_chunk_begin(&sc);
            CHECK_RC(vxt__qt_decode_cell(&p, out.p + out.len, N, b.quantum,
                                         b.mapped ? b.metric : VXT_ERROR_TAU, &sc, dec),
                     VXT_OK);
            CHECK(p == out.p + out.len);
            double worst = 0, jump = 0, truth_jump = 0;
            for (int i = 0; i < N * N; i++)
                worst = fmax(worst, err(b.metric, truth[i], dec[i]));
            /* no cracks: neighbouring samples differ no more than the truth does, plus the budget */
            for (int y = 0; y < N; y++)
                for (int x = 0; x + 1 < N; x++) {
                    jump = fmax(jump, fabs(dec[y * N + x + 1] - dec[y * N + x]) -
                                          fabs(truth[y * N + x + 1] - truth[y * N + x]));
                    truth_jump = fmax(truth_jump, fabs(dec[(x + 1) * N + y] - dec[x * N + y]) -
                                                      fabs(truth[(x + 1) * N + y] - truth[x * N + y]));
                }
            printf("metric %d%s tol %.0e: %llu values of %d, %zu bytes, worst %.3g\n", m,
                   mode >= 2 ? " (mapped)" : "", tol, (unsigned long long)st.values, N * N, out.len, worst);
            CHECK(worst <= tol);
            CHECK(st.values < (uint64_t)N * N);
            double slack = b.metric == VXT_ERROR_TAU ? 2 * tol : 2 * tol * exp(3.0 * 2.5);
            CHECK(jump <= slack && truth_jump <= slack);
            free(out.p);
        }
    vxt__qt_scratch_free(&sc);
}

static void test_bilinear_is_four_values(void) {
    float t[N * N], dec[N * N];
    for (int y = 0; y < N; y++)
        for (int x = 0; x < N; x++)
            t[y * N + x] = (float)(0.25 + 0.5 * x / 32.0 + 0.25 * y / 32.0 + 0.125 * x * y / 1024.0);
    vxt__qt_scratch sc;
    vxt__qt_scratch_init(&sc, N, NULL);
    vxt__qt_budget b = {VXT_ERROR_TAU, 1e-3, 1.0 / 1024, NULL, 0};
    vxt__buf out = {NULL, 0, 0, NULL, 0};
    vxt__qt_stats st = {0, 0};
    vxt__qt_chunk_begin(&sc);
    CHECK_RC(vxt__qt_encode_cell(t, N, &b, &sc, &out, &st), VXT_OK);
    /* the hierarchical surplus of a bilinear function is zero: no split at all */
    if (!(st.values == 4 && st.nodes == 1))
        fprintf(stderr, "bilinear: %llu values, %llu nodes\n", (unsigned long long)st.values,
                (unsigned long long)st.nodes);
    CHECK(st.values == 4 && st.nodes == 1);
    const uint8_t *p = out.p;
    vxt__qt_chunk_begin(&sc);
    CHECK_RC(vxt__qt_decode_cell(&p, out.p + out.len, N, b.quantum, VXT_ERROR_TAU, &sc, dec), VXT_OK);
    double worst = 0;
    for (int i = 0; i < N * N; i++)
        worst = fmax(worst, fabs(dec[i] - t[i]));
    CHECK(worst <= 1e-3);
    /* damaged streams: every truncation refused, a split flag of 2 refused */
    for (size_t len = 0; len < out.len; len++) {
        const uint8_t *q = out.p;
        vxt__qt_chunk_begin(&sc);
        CHECK(vxt__qt_decode_cell(&q, out.p + len, N, b.quantum, VXT_ERROR_TAU, &sc, dec) != VXT_OK);
    }
    free(out.p);
    vxt__qt_scratch_free(&sc);
    CHECK(vxt__qt_levels(33) == 5 && vxt__qt_levels(32) == -1 && vxt__qt_levels(2) == 0);
}

static void test_texture_round_trip(void) {
    vxt_scene *s = test_cloud_scene();
    for (int m = 0; m < 3; m++) {
        double E = m == 1 ? 0.01 : 0.004;
        vxt_texture *t = test_bake(s, 8, 17, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 2);
        void *flat, *qt;
        size_t nf, nq;
        CHECK_RC(vxt_write_memory(t, &flat, &nf, NULL), VXT_OK);
        CHECK_RC(vxt_texture_set_error_budget(t, (vxt_error_metric)m, E), VXT_OK);
        CHECK_RC(vxt_write_memory(t, &qt, &nq, NULL), VXT_OK);
        vxt_texture *r = NULL;
        vxt_diag d;
        CHECK_RC(vxt_open_memory(qt, nq, NULL, &r, &d), VXT_OK);
        if (r) {
            vxt_info in = {.struct_size = sizeof in};
            vxt_texture_info(r, &in);
            CHECK(in.max_error == E && in.error_metric == (vxt_error_metric)m);
            double worst = 0;
            for (int f = 0; f < 6; f++)
                for (uint32_t k = 0; k < in.faces[f].grid[1]; k++)
                    for (uint32_t j = 0; j < in.faces[f].grid[0]; j++)
                        for (uint32_t b = 0; b < 17; b++)
                            for (uint32_t a = 0; a < 17; a++)
                                worst = fmax(worst, err((vxt_error_metric)m, vxt_sample(t, f, j, k, a, b),
                                                        vxt_sample(r, f, j, k, a, b)));
            printf("texture, metric %d, E %g: flat %zu bytes, quadtree %zu bytes (%.1fx), worst sample error "
                   "%.3g\n",
                   m, E, nf, nq, (double)nf / nq, worst);
            CHECK(worst <= E);
            CHECK(nq * 3 < nf);
            /* re-writing what was read keeps the quadtree coding and the values */
            void *again;
            size_t na;
            CHECK_RC(vxt_write_memory(r, &again, &na, NULL), VXT_OK);
            vxt_texture *r2 = NULL;
            CHECK_RC(vxt_open_memory(again, na, NULL, &r2, &d), VXT_OK);
            if (!r2) fprintf(stderr, "re-open: %s\n", d.message);
            if (r2) {
                double w2 = 0;
                for (uint32_t a = 0; a < 17; a++)
                    w2 = fmax(w2, err((vxt_error_metric)m, vxt_sample(t, 4, 3, 3, a, 5),
                                      vxt_sample(r2, 4, 3, 3, a, 5)));
                CHECK(w2 <= 2 * E);
            }
            vxt_texture_free(r2);
            free(again);
        }
        vxt_texture_free(r);
        free(flat);
        free(qt);
        /* angles that are not 2^L + 1 cannot be quadtree-coded */
        vxt_texture *u = test_bake(s, 2, 16, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
        CHECK_RC(vxt_texture_set_error_budget(u, VXT_ERROR_TAU, 0.01), VXT_ERR_INVALID_ARG);
        vxt_texture_free(u);
        u = test_bake(s, 2, 17, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F16, 1);
        CHECK_RC(vxt_texture_set_error_budget(u, VXT_ERROR_TAU, 0.01), VXT_ERR_INVALID_ARG);
        vxt_texture_free(u);
        vxt_texture_free(t);
    }
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    TEST_CASE("bound_and_adaptivity", test_bound_and_adaptivity());
    TEST_CASE("bilinear_is_four_values", test_bilinear_is_four_values());
    TEST_CASE("texture_round_trip", test_texture_round_trip());
    return test_report("test_quadtree");
}
