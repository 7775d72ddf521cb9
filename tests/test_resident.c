/* Face-pair tables held in 8 bits (vxt_texture_hold(VXT_RESIDENT_Q8), the open
 * option resident): every held value within the error the texture reports,
 * that error within the quantizer's bound, lookups within the kernel's weight
 * sum times it, batches bit for bit as single calls, and what a held texture
 * refuses. */
#include "testutil.h"

static vxt_texture *bake_pairs(const vxt_scene *s, int cells, int profiles) {
    return test_bake_pairs(s, cells, profiles, 0);
}

/* t written and read back (its float32 tables exactly), held as `form`. */
static vxt_texture *reopen(const vxt_texture *t, vxt_resident form) {
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.resident = (int)form;
    return test_reopen(t, &oo);
}

/* The largest sum of |weights| of the extrapolated Catmull-Rom kernel along
 * one axis (interior and both borders, sampled finely): a lookup blends four
 * such axes, so it moves by at most this to the fourth times a value's change. */
static double axis_weight_bound(void) {
    double worst = 0;
    for (int i = 0; i <= 1000; i++) {
        double x = i / 1000.0, x2 = x * x, x3 = x2 * x;
        double wm = 0.5 * (-x3 + 2 * x2 - x), w0 = 0.5 * (3 * x3 - 5 * x2 + 2),
               w1 = 0.5 * (-3 * x3 + 4 * x2 + x), w2 = 0.5 * (x3 - x2);
        double in = fabs(wm) + fabs(w0) + fabs(w1) + fabs(w2);
        double lo = fabs(w0 + 3 * wm) + fabs(w1 - 3 * wm) + fabs(w2 + wm);
        double hi = fabs(wm + w2) + fabs(w0 - 3 * w2) + fabs(w1 + 3 * w2);
        worst = fmax(worst, fmax(in, fmax(lo, hi)));
    }
    return worst;
}

static void test_values(const vxt_scene *s) {
    vxt_texture *t = bake_pairs(s, 8, 0), *q = reopen(t, VXT_RESIDENT_Q8);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(q, &in);
    CHECK(in.resident == VXT_RESIDENT_Q8 && in.half_tables == 0);
    double dtau = 0, dt = 0, tau_max = 0;
    uint64_t n = 0, moved = 0;
    for (int l = 0; l < in.level_count; l++) {
        vxt_level_info li = {.struct_size = sizeof li};
        CHECK(vxt_texture_level(t, l, &li) == VXT_OK);
        for (int f = 0; f < 6; f++)
            for (uint32_t k = 0; k < li.grid[f][1]; k++)
                for (uint32_t j = 0; j < li.grid[f][0]; j++)
                    for (uint32_t a = 0; a < li.values_per_sample[f]; a++) {
                        double v = vxt_sample_at(t, l, f, j, k, a, 0), w = vxt_sample_at(q, l, f, j, k, a, 0);
                        n++;
                        moved += v != w;
                        tau_max = fmax(tau_max, v);
                        dtau = fmax(dtau, fabs(w - v));
                        dt = fmax(dt, fabs(exp(-w) - exp(-v)));
                    }
    }
    /* a value's step is at most sqrt(tau_max) / 255 in sqrt(tau); T moves by at most 0.43 of it */
    double step = sqrt(tau_max) / 255;
    printf("values: %llu held, %llu moved; max |dtau| %.3g (reported %.3g), max |dT| %.3g (reported %.3g, "
           "bound %.3g)\n",
           (unsigned long long)n, (unsigned long long)moved, dtau, in.resident_max_dtau, dt,
           in.resident_max_dt, 0.43 * step);
    CHECK(n > 100000 && in.level_count > 1 && moved > n / 2);
    CHECK(dtau > 0 && fabs(dtau - in.resident_max_dtau) <= 1e-6 * dtau);
    CHECK(dt > 0 && fabs(dt - in.resident_max_dt) <= 1e-6 * dt);
    CHECK(dt <= 0.43 * step * (1 + 1e-5) + 1e-7);
    vxt_texture_free(t);
    vxt_texture_free(q);
}

/* Lookups on the demo cloud (Catmull-Rom and quadrilinear, single, batch and
 * footprints) and on a flat box whose side faces have 3 nodes (kernels of
 * fewer than four taps on the entry axes): within the weight bound. */
static void test_lookups(const vxt_scene *s, int cells) {
    vxt_texture *tf = bake_pairs(s, cells, 0), *tq = reopen(tf, VXT_RESIDENT_Q8);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(tq, &in);
    double w = axis_weight_bound(), bound = w * w * w * w * in.resident_max_dtau;
    enum { N = 20000 };
    double *o3 = malloc(sizeof(double) * 3 * N), *d3 = malloc(sizeof(double) * 3 * N),
           *tb = malloc(sizeof(double) * N);
    uint64_t rng = 17;
    for (int i = 0; i < N; i++)
        vxt_random_line(&rng, in.box_min, in.box_max, o3 + 3 * i, d3 + 3 * i);
    for (int interp = 0; interp < 2; interp++) {
        vxt_interp ip = interp ? VXT_INTERP_BILINEAR : VXT_INTERP_CUBIC;
        CHECK_RC(vxt_texture_set_interp(tf, ip), VXT_OK);
        CHECK_RC(vxt_texture_set_interp(tq, ip), VXT_OK);
        vxt_trace_batch(tq, N, o3, d3, tb, NULL);
        double worst = 0, foot = 0, worst_t = 0;
        size_t mism = 0, differ = 0;
        for (int i = 0; i < N; i++) {
            double a = vxt_trace(tf, o3 + 3 * i, d3 + 3 * i, NULL),
                   b = vxt_trace(tq, o3 + 3 * i, d3 + 3 * i, NULL);
            worst = fmax(worst, fabs(a - b));
            worst_t = fmax(worst_t, fabs(exp(-a) - exp(-b)));
            differ += a != b;
            mism += memcmp(&b, &tb[i], sizeof b) != 0;
            if (i % 8 == 0)
                foot = fmax(foot, fabs(vxt_trace_footprint(tf, o3 + 3 * i, d3 + 3 * i, 0.05, 0.05, NULL) -
                                       vxt_trace_footprint(tq, o3 + 3 * i, d3 + 3 * i, 0.05, 0.05, NULL)));
        }
        printf("lookups (box z %g, %s): max |dtau| %.3g (footprints %.3g), bound %.3g; max |dT| %.3g; "
               "%zu of %d differ; batch mismatches %zu\n",
               in.box_max[2], interp ? "quadrilinear" : "Catmull-Rom", worst, foot, bound, worst_t, differ, N,
               mism);
        CHECK(worst <= bound && foot <= bound);
        CHECK(differ > N / 10 && mism == 0);
    }
    free(o3);
    free(d3);
    free(tb);
    vxt_texture_free(tf);
    vxt_texture_free(tq);
}

/* Segments read the chord from the held tables and the share from the depth
 * profiles, which weigh held values too. */
static void test_segments(const vxt_scene *s) {
    vxt_texture *tf = bake_pairs(s, 8, 1), *tq = reopen(tf, VXT_RESIDENT_F32);
    CHECK_RC(vxt_texture_hold(tq, VXT_RESIDENT_Q8, NULL), VXT_OK);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(tq, &in);
    uint64_t rng = 9;
    double worst = 0;
    size_t differ = 0;
    for (int i = 0; i < 5000; i++) {
        double a[3], b[3];
        for (int k = 0; k < 3; k++) {
            a[k] = test_uniform(&rng);
            b[k] = test_uniform(&rng);
        }
        double x = vxt_trace_segment(tf, a, b, NULL), y = vxt_trace_segment(tq, a, b, NULL);
        worst = fmax(worst, fabs(x - y));
        differ += x != y;
    }
    printf("segments: max |dtau| %.3g (%.3g a held value), %zu of 5000 differ\n", worst, in.resident_max_dtau,
           differ);
    CHECK(worst <= 4 * in.resident_max_dtau && differ > 500);
    vxt_texture_free(tf);
    vxt_texture_free(tq);
}

static void test_refusals(const vxt_scene *s) {
    vxt_diag d;
    vxt_texture *pf = test_bake(s, 4, 5, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    CHECK_RC(vxt_texture_hold(pf, VXT_RESIDENT_Q8, &d), VXT_ERR_UNSUPPORTED);
    CHECK(strstr(d.message, "face-pair") != NULL);
    CHECK_RC(vxt_texture_hold(pf, VXT_RESIDENT_F32, &d), VXT_OK); /* float32 already */
    CHECK_RC(vxt_texture_hold(pf, (vxt_resident)7, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "form 7") != NULL);
    vxt_texture *po = reopen(pf, VXT_RESIDENT_Q8); /* the open option leaves per-face files float32 */
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(po, &in);
    CHECK(in.resident == VXT_RESIDENT_F32 && in.resident_max_dt == 0);
    vxt_texture *t = bake_pairs(s, 6, 0), *lz = NULL;
    void *buf = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &buf, &n, &d), VXT_OK);
    vxt_open_options lo;
    vxt_open_options_init(&lo);
    lo.lazy = 1;
    lo.resident = VXT_RESIDENT_Q8;
    CHECK_RC(vxt_open_memory(buf, n, &lo, &lz, &d), VXT_ERR_INVALID_ARG);
    CHECK(lz == NULL && strstr(d.message, "resident q8") != NULL);
    lo.lazy = 0;
    lo.half_tables = 1;
    CHECK_RC(vxt_open_memory(buf, n, &lo, &lz, &d), VXT_ERR_INVALID_ARG);
    CHECK(lz == NULL && strstr(d.message, "half_tables") != NULL);
    lo.half_tables = 0;
    lo.resident = 3;
    CHECK_RC(vxt_open_memory(buf, n, &lo, &lz, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "resident 3") != NULL);
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.resident = VXT_RESIDENT_Q8;
    vxt_stream *st = NULL;
    CHECK_RC(vxt_stream_create(&oo, &st, &d), VXT_ERR_INVALID_ARG);
    CHECK(st == NULL && strstr(d.message, "resident") != NULL);
    /* held: q8 again a no-op, another form refused, and what needs float32 tables */
    vxt_texture *q = reopen(t, VXT_RESIDENT_Q8);
    CHECK_RC(vxt_texture_hold(q, VXT_RESIDENT_Q8, &d), VXT_OK);
    CHECK_RC(vxt_texture_hold(q, VXT_RESIDENT_F16, &d), VXT_ERR_UNSUPPORTED);
    CHECK(strstr(d.message, "q8 already") != NULL);
    CHECK_RC(vxt_texture_hold_half(q, &d), VXT_ERR_UNSUPPORTED);
    vxt_texture *h = reopen(t, VXT_RESIDENT_F16);
    CHECK_RC(vxt_texture_hold(h, VXT_RESIDENT_Q8, &d), VXT_ERR_UNSUPPORTED);
    CHECK(strstr(d.message, "f16 already") != NULL);
    void *out = NULL;
    size_t on = 0;
    CHECK_RC(vxt_write_memory(q, &out, &on, &d), VXT_ERR_UNSUPPORTED);
    CHECK(out == NULL && strstr(d.message, "q8") != NULL);
    float fbuf[16];
    CHECK_RC(vxt_export_tables(q, 0, VXT_SAMPLE_F32, fbuf, sizeof fbuf, &d), VXT_ERR_UNSUPPORTED);
    CHECK(!strcmp(vxt_resident_name(VXT_RESIDENT_Q8), "q8") &&
          !strcmp(vxt_resident_name((vxt_resident)9), "?"));
    vxt_texture_free(h);
    vxt_texture_free(q);
    free(buf);
    vxt_texture_free(t);
    vxt_texture_free(po);
    vxt_texture_free(pf);
}

int main(int argc, char **argv) {
    vxt_scene *s = test_cloud_scene();
    TEST_CASE("values", test_values(s));
    const char *flat = "box 0 0 0 1 1 0.25\ngaussian 0.5 0.5 0.12 0.2 3\nsphere 0.3 0.6 0.1 0.1 2\n";
    vxt_scene *thin = NULL;
    if (vxt_scene_create(NULL, &thin) != VXT_OK ||
        vxt_scene_parse(thin, flat, strlen(flat), "thin", NULL) != VXT_OK)
        abort();
    TEST_CASE("lookups", test_lookups(s, 12));
    TEST_CASE("lookups_thin", test_lookups(thin, 6));
    vxt_scene_free(thin);
    TEST_CASE("segments", test_segments(s));
    TEST_CASE("refusals", test_refusals(s));
    vxt_scene_free(s);
    return test_report("test_resident");
}
