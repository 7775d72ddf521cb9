/* Face-pair tables held as binary16 (vxt_texture_hold_half, the open option
 * half_tables): every held value the nearest binary16 of the float32 one
 * (flushed below 2^-14), lookups of every kind within the rounding's bound of
 * the float32 answers, batches bit for bit as single calls, both widening
 * paths alike, and what a held texture refuses. */
#include "../src/base/model.h" /* t->half: which widening path lookups take */
#include "testutil.h"

#include <pthread.h>

static vxt_texture *bake_pairs(const vxt_scene *s, int cells, int profiles, int sketch) {
    return test_bake_pairs(s, cells, profiles, sketch);
}

/* t written and read back (its float32 tables exactly), held as binary16 if half. */
static vxt_texture *reopen(const vxt_texture *t, int half) {
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.half_tables = half;
    return test_reopen(t, &oo);
}

/* Is v a binary16 value: at most 11 significant bits, exponent in range? */
static int is_binary16(double v) {
    if (v == 0) return 1;
    int e;
    double m = frexp(v, &e);
    return e >= -13 && e <= 16 && ldexp(m, 11) == floor(ldexp(m, 11));
}

static void test_values(const vxt_scene *s) {
    vxt_texture *t = bake_pairs(s, 8, 0, 0), *h = reopen(t, 1);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(h, &in);
    CHECK(in.half_tables == 1);
    uint64_t n = 0, flushed = 0, bad = 0, far = 0;
    for (int l = 0; l < in.level_count; l++) {
        vxt_level_info li = {.struct_size = sizeof li};
        CHECK(vxt_texture_level(t, l, &li) == VXT_OK);
        for (int f = 0; f < VXT_FACES; f++)
            for (uint32_t k = 0; k < li.grid[f][1]; k++)
                for (uint32_t j = 0; j < li.grid[f][0]; j++)
                    for (uint32_t a = 0; a < li.values_per_sample[f]; a++) {
                        double v = vxt_sample_at(t, l, f, j, k, a, 0), w = vxt_sample_at(h, l, f, j, k, a, 0);
                        n++;
                        if (v < 0x1p-14) {
                            flushed += v > 0;
                            bad += w != 0;
                            continue;
                        }
                        bad += !is_binary16(w);
                        far += !(fabs(w - v) <= ldexp(v, -11)); /* half an ulp of binary16 */
                    }
    }
    printf("values: %llu held (%llu flushed to 0), %llu not binary16, %llu beyond half an ulp\n",
           (unsigned long long)n, (unsigned long long)flushed, (unsigned long long)bad,
           (unsigned long long)far);
    CHECK(n > 100000 && in.level_count > 1);
    CHECK(bad == 0 && far == 0);
    vxt_texture_free(t);
    vxt_texture_free(h);
}

/* Largest |tau_h - tau_f| over n random lines in units of what rounding one
 * value of tau_f may move it (2^-11 tau_f + 2^-14, the flush), and how many differ. */
static double compare(const vxt_texture *tf, const vxt_texture *th, int n, double width, size_t *differ) {
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(tf, &in);
    uint64_t rng = 77;
    double worst = 0;
    *differ = 0;
    for (int i = 0; i < n; i++) {
        double o[3], d[3];
        vxt_random_line(&rng, in.box_min, in.box_max, o, d);
        double a = vxt_trace_footprint(tf, o, d, width, width, NULL),
               b = vxt_trace_footprint(th, o, d, width, width, NULL);
        double e = fabs(a - b) / (0x1p-11 * a + 0x1p-14);
        worst = e > worst ? e : worst;
        *differ += a != b;
    }
    return worst;
}

/* Single calls against one sorted batch on the same lines: bit for bit. */
static size_t batch_mismatches(const vxt_texture *t, int n, double *tau_single) {
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    double *o = malloc(sizeof(double) * 3 * n), *d = malloc(sizeof(double) * 3 * n),
           *tau = malloc(sizeof(double) * n);
    uint64_t rng = 5;
    for (int i = 0; i < n; i++)
        vxt_random_line(&rng, in.box_min, in.box_max, o + 3 * i, d + 3 * i);
    vxt_trace_batch(t, (size_t)n, o, d, tau, NULL);
    size_t bad = 0;
    for (int i = 0; i < n; i++) {
        tau_single[i] = vxt_trace(t, o + 3 * i, d + 3 * i, NULL);
        bad += memcmp(&tau_single[i], &tau[i], sizeof tau[i]) != 0;
    }
    free(o);
    free(d);
    free(tau);
    return bad;
}

/* The box scene at 32 cells: 686 k values, 1.4 MB held, so batches sort. */
static void test_lookups(void) {
    vxt_scene *s = test_box_scene();
    vxt_texture *tf = bake_pairs(s, 32, 0, 0), *th = reopen(tf, 1);
    const int n = 20000;
    CHECK(vxt_batch_scratch_size(th, (size_t)n) > 0); /* the sorted path */
    /* each value moves by at most that; the kernel's weights sum to 1, their
     * magnitudes (extrapolated borders, Catmull-Rom lobes) to a few */
    const double bound = 2;
    for (int interp = 0; interp < 2; interp++) {
        vxt_interp ip = interp ? VXT_INTERP_BILINEAR : VXT_INTERP_CUBIC;
        CHECK_RC(vxt_texture_set_interp(tf, ip), VXT_OK);
        CHECK_RC(vxt_texture_set_interp(th, ip), VXT_OK);
        size_t differ, foot_differ;
        double worst = compare(tf, th, n, 0, &differ), foot = compare(tf, th, n / 4, 0.05, &foot_differ);
        double *single = malloc(sizeof(double) * n), *soft = malloc(sizeof(double) * n);
        size_t mism = batch_mismatches(th, n, single), path_mism = 0;
        if (th->half == VXT__HALF_F16C) { /* the same answers widened without F16C */
            th->half = VXT__HALF_SOFT;
            mism += batch_mismatches(th, n, soft);
            th->half = VXT__HALF_F16C;
            for (int i = 0; i < n; i++)
                path_mism += memcmp(&single[i], &soft[i], sizeof soft[i]) != 0;
        } else {
            printf("lookups: this CPU has no F16C; the integer widening path alone\n");
        }
        printf("lookups (%s): worst |dtau| %.3g roundings on %zu of %d lines that differ; footprint "
               "%.3g (%zu differ); batch mismatches %zu; F16C against integer widening %zu\n",
               interp ? "quadrilinear" : "Catmull-Rom", worst, differ, n, foot, foot_differ, mism, path_mism);
        CHECK(worst <= bound && foot <= bound);
        CHECK(differ > (size_t)n / 10); /* the held values are read */
        CHECK(mism == 0 && path_mism == 0);
        free(single);
        free(soft);
    }
    vxt_texture_free(tf);
    vxt_texture_free(th);
    vxt_scene_free(s);
}

/* Segments read the chord from the held tables and the share from the depth
 * profiles (which read the held values too) or the sketch. */
static void test_segments(const vxt_scene *s) {
    for (int with = 0; with < 2; with++) {
        vxt_texture *tf = bake_pairs(s, 8, !with, with ? 16 : 0), *th = reopen(tf, 0);
        CHECK_RC(vxt_texture_hold_half(th, NULL), VXT_OK);
        uint64_t rng = 9;
        double worst = 0;
        size_t differ = 0;
        for (int i = 0; i < 5000; i++) {
            double a[3], b[3];
            for (int k = 0; k < 3; k++) {
                a[k] = test_uniform(&rng);
                b[k] = test_uniform(&rng);
            }
            double x = vxt_trace_segment(tf, a, b, NULL), y = vxt_trace_segment(th, a, b, NULL);
            double e = fabs(x - y) / (0x1p-11 * x + 0x1p-14);
            worst = e > worst ? e : worst;
            differ += x != y;
        }
        printf("segments (%s): worst |dtau| %.3g roundings, %zu of 5000 differ\n",
               with ? "sketch" : "profiles", worst, differ);
        CHECK(worst <= 4 && differ > 500);
        vxt_texture_free(tf);
        vxt_texture_free(th);
    }
}

typedef struct job {
    const vxt_texture *t;
    const double *o, *d;
    double *tau;
    int n, batch;
} job;

static void *run(void *arg) {
    job *J = arg;
    if (J->batch)
        vxt_trace_batch(J->t, (size_t)J->n, J->o, J->d, J->tau, NULL);
    else
        for (int i = 0; i < J->n; i++)
            J->tau[i] = vxt_trace(J->t, J->o + 3 * i, J->d + 3 * i, NULL);
    return NULL;
}

/* Four threads on one held texture, two tracing one at a time, two in sorted
 * batches: every answer the one-thread answer (ThreadSanitizer runs it). */
static void test_threads(void) {
    vxt_scene *s = test_box_scene();
    vxt_texture *tf = bake_pairs(s, 32, 0, 0), *th = reopen(tf, 0);
    vxt_texture_free(tf);
    CHECK_RC(vxt_texture_hold_half(th, NULL), VXT_OK);
    enum { N = 4096, T = 4 };
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(th, &in);
    double *o = malloc(sizeof(double) * 3 * N), *d = malloc(sizeof(double) * 3 * N);
    double *want = malloc(sizeof(double) * N), *got = malloc(sizeof(double) * N * T);
    uint64_t rng = 21;
    for (int i = 0; i < N; i++) {
        vxt_random_line(&rng, in.box_min, in.box_max, o + 3 * i, d + 3 * i);
        want[i] = vxt_trace(th, o + 3 * i, d + 3 * i, NULL);
    }
    pthread_t tid[T];
    job jobs[T];
    for (int k = 0; k < T; k++) {
        jobs[k] = (job){th, o, d, got + (size_t)k * N, N, k & 1};
        CHECK(pthread_create(&tid[k], NULL, run, &jobs[k]) == 0);
    }
    size_t bad = 0;
    for (int k = 0; k < T; k++) {
        pthread_join(tid[k], NULL);
        for (int i = 0; i < N; i++)
            bad += memcmp(&want[i], &got[(size_t)k * N + i], sizeof want[i]) != 0;
    }
    printf("threads: %zu of %d answers differ from one thread's\n", bad, N * T);
    CHECK(bad == 0);
    free(o);
    free(d);
    free(want);
    free(got);
    vxt_texture_free(th);
    vxt_scene_free(s);
}

static void test_refusals(const vxt_scene *s) {
    vxt_diag d;
    vxt_texture *pf = test_bake(s, 4, 5, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    CHECK_RC(vxt_texture_hold_half(pf, &d), VXT_ERR_UNSUPPORTED);
    CHECK(strstr(d.message, "face-pair") != NULL);
    vxt_texture *po = reopen(pf, 1); /* the open option leaves per-face files float32 */
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(po, &in);
    CHECK(in.half_tables == 0 && vxt_trace(po, (double[3]){-1, 0.5, 0.5}, (double[3]){1, 0, 0}, NULL) > 0);
    vxt_texture *t = bake_pairs(s, 6, 0, 0), *lz = NULL;
    void *buf = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &buf, &n, &d), VXT_OK);
    vxt_open_options lo;
    vxt_open_options_init(&lo);
    lo.lazy = lo.half_tables = 1;
    CHECK_RC(vxt_open_memory(buf, n, &lo, &lz, &d), VXT_ERR_INVALID_ARG);
    CHECK(lz == NULL && strstr(d.message, "half_tables") != NULL);
    lo.half_tables = 0; /* lazy: buf outlives the texture */
    CHECK_RC(vxt_open_memory(buf, n, &lo, &lz, &d), VXT_OK);
    CHECK_RC(vxt_texture_hold_half(lz, &d), VXT_ERR_UNSUPPORTED);
    CHECK(strstr(d.message, "lazy") != NULL);
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.half_tables = 1;
    vxt_stream *st = NULL;
    CHECK_RC(vxt_stream_create(&oo, &st, &d), VXT_ERR_INVALID_ARG);
    CHECK(st == NULL && strstr(d.message, "vxt_texture_hold ") != NULL);
    /* a stream's texture once complete */
    CHECK_RC(vxt_stream_create(NULL, &st, &d), VXT_OK);
    CHECK_RC(vxt_stream_feed(st, buf, n, &d), VXT_OK);
    CHECK_RC(vxt_stream_finish(st, &d), VXT_OK);
    vxt_texture *ts = vxt_stream_take(st);
    vxt_stream_free(st);
    CHECK_RC(vxt_texture_hold_half(ts, &d), VXT_OK);
    CHECK_RC(vxt_texture_hold_half(ts, &d), VXT_OK); /* once held, a no-op */
    /* what needs the float32 tables */
    void *out = NULL;
    size_t on = 0;
    CHECK_RC(vxt_write_memory(ts, &out, &on, &d), VXT_ERR_UNSUPPORTED);
    CHECK(out == NULL && strstr(d.message, "binary16") != NULL);
    CHECK_RC(vxt_texture_build_levels(ts, 2, &d), VXT_ERR_UNSUPPORTED);
    float fbuf[16];
    CHECK_RC(vxt_export_tables(ts, 0, VXT_SAMPLE_F32, fbuf, sizeof fbuf, &d), VXT_ERR_UNSUPPORTED);
    CHECK(strstr(d.message, "export") != NULL);
    CHECK_RC(vxt_texture_hold_half(NULL, &d), VXT_ERR_INVALID_ARG);
    /* the held stream texture answers as one opened with the option */
    vxt_texture *th = reopen(t, 1);
    uint64_t rng = 3;
    size_t same = 0;
    for (int i = 0; i < 2000; i++) {
        double o[3], dd[3], box_lo[3] = {0, 0, 0}, box_hi[3] = {1, 1, 1};
        vxt_random_line(&rng, box_lo, box_hi, o, dd);
        double a = vxt_trace(ts, o, dd, NULL), b = vxt_trace(th, o, dd, NULL);
        same += memcmp(&a, &b, sizeof a) == 0;
    }
    CHECK(same == 2000);
    vxt_texture_free(th);
    vxt_texture_free(ts);
    vxt_texture_free(lz);
    free(buf);
    vxt_texture_free(t);
    vxt_texture_free(po);
    vxt_texture_free(pf);
}

int main(int argc, char **argv) {
    vxt_scene *s = test_cloud_scene();
    TEST_CASE("values", test_values(s));
    TEST_CASE("lookups", test_lookups());
    TEST_CASE("segments", test_segments(s));
    TEST_CASE("threads", test_threads());
    TEST_CASE("refusals", test_refusals(s));
    vxt_scene_free(s);
    return test_report("test_half");
}
