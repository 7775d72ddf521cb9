/* Segments and rays from inside (vxt_trace_segment; depth profiles,
 * format-spec 13): clipping and degenerate segments, additivity and reversal,
 * profiles against the closed-form integral of the demo cloud and the exact
 * voxel integral of the Disney cloud, values on stored lines within the knot
 * budget, write / read / stream / skip / lazy agreement, and the reader's
 * refusals of damaged or forged profile data. */
#include "testutil.h"
/* the forged profile chunks are range-coded as the library codes them */
#include "rangecoder.h"

#include <pthread.h>
#include <zlib.h>

static vxt_texture *bake_src(const vxt_source *src, int cells, int profiles, double perr) {
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_PAIRS, cells, 0, 8);
    o.levels = 1;
    o.interp = VXT_INTERP_CUBIC;
    o.profiles = profiles;
    o.profile_error = perr;
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_bake(src, &o, &t, &d) != VXT_OK) {
        fprintf(stderr, "bake: %s\n", d.message);
        abort();
    }
    return t;
}

static vxt_texture *bake_cloud(const vxt_scene *s, int cells, int profiles) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    return bake_src(&src, cells, profiles, 0);
}

static double seg_exact(const vxt_source *src, const double a[3], const double b[3]) {
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(l > 0)) return 0;
    double u[3] = {d[0] / l, d[1] / l, d[2] / l};
    return vxt_source_integrate(src, a, u, 0, l);
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double p99(double *e, int n) {
    qsort(e, (size_t)n, sizeof *e, cmp_double);
    return e[n * 99 / 100];
}

static void inside_point(uint64_t *r, const double lo[3], const double hi[3], double p[3]) {
    for (int i = 0; i < 3; i++)
        p[i] = lo[i] + (hi[i] - lo[i]) * test_uniform(r);
}

/* Without profiles: geometry, flags and the chord's share. */
static void test_geometry(const vxt_scene *s) {
    vxt_texture *t = bake_cloud(s, 8, 0);
    vxt_hit h = {.struct_size = sizeof h};
    double a[3] = {0.3, 0.4, 0.5}, far[3] = {2, 3, 4}, b[3] = {0.7, 0.6, 0.45};
    CHECK(vxt_trace_segment(t, a, a, &h) == 0 && (h.flags & VXT_HIT_MISS));
    double o1[3] = {2, 2, 2}, o2[3] = {3, 2, 2}; /* a segment off the box on a line that misses */
    CHECK(vxt_trace_segment(t, o1, o2, &h) == 0 && (h.flags & VXT_HIT_MISS));
    double q1[3] = {-1, 0.5, 0.5}, q2[3] = {-0.5, 0.5, 0.5}; /* on a line that meets the box, before it */
    CHECK(vxt_trace_segment(t, q1, q2, &h) == 0 && (h.flags & VXT_HIT_MISS));
    /* a segment past both ends of the chord is the ray */
    double out_a[3] = {-1, 0.3, 0.4}, out_b[3] = {2, 0.6, 0.55}, dir[3];
    for (int i = 0; i < 3; i++)
        dir[i] = out_b[i] - out_a[i];
    vxt_hit hr = {.struct_size = sizeof hr};
    CHECK(vxt_trace_segment(t, out_a, out_b, &h) == vxt_trace(t, out_a, dir, &hr));
    CHECK(!(h.flags & (VXT_HIT_ESTIMATE | VXT_HIT_PROFILE)) && h.tau > 0);
    CHECK(h.t_in > 0 && h.t_out < 1 && h.t_in < h.t_out);
    /* parts: the chord's share, additive, flagged */
    double m[3];
    for (int i = 0; i < 3; i++)
        m[i] = 0.5 * (a[i] + b[i]);
    double ab = vxt_trace_segment(t, a, b, &h);
    CHECK(h.flags & VXT_HIT_ESTIMATE);
    CHECK(h.t_in == 0 && h.t_out == 1);
    CHECK_NEAR(vxt_trace_segment(t, a, m, NULL) + vxt_trace_segment(t, m, b, NULL), ab, 1e-6 * ab + 1e-9);
    CHECK_NEAR(vxt_trace_segment(t, b, a, NULL), ab, 1e-6 * ab + 1e-9);
    /* a ray from inside is the segment to far beyond the box */
    double d2[3] = {far[0] - a[0], far[1] - a[1], far[2] - a[2]};
    CHECK_NEAR(vxt_trace(t, a, d2, &h), vxt_trace_segment(t, a, far, NULL), 1e-9);
    CHECK((h.flags & VXT_HIT_INSIDE) && (h.flags & VXT_HIT_ESTIMATE));
    double tau[2], T[2], A[6] = {a[0], a[1], a[2], a[0], a[1], a[2]},
                         B[6] = {b[0], b[1], b[2], m[0], m[1], m[2]};
    vxt_trace_segment_batch(t, 2, A, B, tau, T);
    CHECK(tau[0] == ab && T[0] == exp(-ab) && tau[1] == vxt_trace_segment(t, a, m, NULL));
    vxt_texture_free(t);
}

/* Segments of every length down to a hair, through the dense core, and in
 * a face plane: finite, >= 0, and no more than the exact value allows. */
static void test_lengths(const vxt_scene *s) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_texture *t = bake_cloud(s, 8, 1);
    double a[3] = {0.5, 0.5, 0.5}, dir[3] = {0.48, 0.6, 0.64};
    int bad = 0;
    for (double len = 1; len > 1e-14; len /= 10) {
        double b[3] = {a[0] + len * dir[0], a[1] + len * dir[1], a[2] + len * dir[2]};
        double v = vxt_trace_segment(t, a, b, NULL), x = seg_exact(&src, a, b);
        if (!(v >= 0) || !isfinite(v) || fabs(exp(-v) - exp(-x)) > 0.05) bad++;
    }
    CHECK(bad == 0);
    double p[3] = {0, 0.2, 0.3}, q[3] = {0, 0.8, 0.7}; /* in the x = 0 face plane */
    vxt_hit h = {.struct_size = sizeof h};
    double v = vxt_trace_segment(t, p, q, &h), x = seg_exact(&src, p, q);
    CHECK(v >= 0 && isfinite(v) && fabs(exp(-v) - exp(-x)) < 0.05);
    vxt_texture_free(t);
}

/* Segments and rays from inside the demo cloud against the closed form:
 * profiles at 16 cells are near the p99 0.01, 20 times better than
 * the chord's share. */
static void test_cloud_accuracy(const vxt_scene *s) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_texture *t = bake_cloud(s, 16, 1), *flat = bake_cloud(s, 16, 0);
    enum { N = 4000 };
    static double ep[N], ee[N], ip[N], ie[N], A[3 * N], B[3 * N], D[3 * N], one[2][N], many[2][N];
    uint64_t r = 0x5e65;
    unsigned flags_all = ~0u;
    for (int i = 0; i < N; i++) {
        double *a = A + 3 * i, *b = B + 3 * i;
        inside_point(&r, src.box_min, src.box_max, a);
        inside_point(&r, src.box_min, src.box_max, b);
        double ex = seg_exact(&src, a, b);
        vxt_hit h = {.struct_size = sizeof h};
        one[0][i] = vxt_trace_segment(t, a, b, &h);
        ep[i] = fabs(exp(-one[0][i]) - exp(-ex));
        flags_all &= h.flags;
        ee[i] = fabs(exp(-vxt_trace_segment(flat, a, b, NULL)) - exp(-ex));
        /* from inside point a in the direction of b, to the box */
        double far[3];
        for (int q = 0; q < 3; q++)
            far[q] = a[q] + 4 * (b[q] - a[q]) /
                                sqrt(1e-300 + (b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                                     (b[2] - a[2]) * (b[2] - a[2]));
        double exr = seg_exact(&src, a, far), *d = D + 3 * i;
        for (int q = 0; q < 3; q++)
            d[q] = far[q] - a[q];
        one[1][i] = vxt_trace(t, a, d, &h);
        ip[i] = fabs(exp(-one[1][i]) - exp(-exr));
        CHECK((h.flags & VXT_HIT_INSIDE) && (h.flags & VXT_HIT_PROFILE));
        ie[i] = fabs(exp(-vxt_trace(flat, a, d, NULL)) - exp(-exr));
    }
    CHECK(flags_all & VXT_HIT_PROFILE);
    double seg = p99(ep, N), seg_est = p99(ee, N), in = p99(ip, N), in_est = p99(ie, N);
    printf(
        "demo cloud, 16 cells: segments p99 |dT| %.4f (share of the chord %.4f), from inside %.4f (%.4f)\n",
        seg, seg_est, in, in_est);
    /* measured 0.0114 and 0.0096; the 0.01 on both holds from 20 cells
     * (0.0090, 0.0095: bench/segments.c) */
    CHECK(seg <= 0.0125 && in <= 0.0105);
    CHECK(seg * 10 < seg_est && in * 10 < in_est);
    /* batches of this size over these tables run sorted (batch.c): the single
     * calls' answers bit for bit */
    CHECK(vxt_batch_scratch_size(t, N) > 0);
    vxt_trace_segment_batch(t, N, A, B, many[0], NULL);
    vxt_trace_batch(t, N, A, D, many[1], NULL);
    CHECK(memcmp(one, many, sizeof one) == 0);
    vxt_texture_free(t);
    vxt_texture_free(flat);
}

/* On a stored line (node to node) at grid fractions, a segment reads one
 * line's knots: within the knot budget of the exact partial integral. */
static void test_on_lines(const vxt_scene *s) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_texture *t = bake_cloud(s, 8, 1);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.profiles && in.profiles_ready && in.profile_error == 0.005);
    uint64_t r = 77;
    double worst = 0;
    enum { N = 400 };
    static double err[N];
    int within = 0, thin = 0;
    for (int i = 0; i < N; i++) {
        int f = (int)(test_uniform(&r) * 5), g = f + 1 + (int)(test_uniform(&r) * (5 - f));
        if (g / 2 == f / 2 && g != (f ^ 1)) g = f ^ 1;
        double uv[2], P[3], Q[3];
        const vxt_face_info *F = &in.faces[f], *G = &in.faces[g];
        vxt_sample_position(t, f, 1 + (uint32_t)(test_uniform(&r) * 7), 1 + (uint32_t)(test_uniform(&r) * 7),
                            uv);
        for (int q = 0; q < 3; q++)
            P[q] = F->origin[q] + uv[0] * F->S[q] + uv[1] * F->Up[q];
        vxt_sample_position(t, g, 1 + (uint32_t)(test_uniform(&r) * 7), 1 + (uint32_t)(test_uniform(&r) * 7),
                            uv);
        for (int q = 0; q < 3; q++)
            Q[q] = G->origin[q] + uv[0] * G->S[q] + uv[1] * G->Up[q];
        int ia = (int)(test_uniform(&r) * 64), ib = ia + 1 + (int)(test_uniform(&r) * (64 - ia));
        double a[3], b[3];
        for (int q = 0; q < 3; q++) {
            a[q] = P[q] + (Q[q] - P[q]) * ia / 64.0;
            b[q] = P[q] + (Q[q] - P[q]) * ib / 64.0;
        }
        double v = vxt_trace_segment(t, a, b, NULL), x = seg_exact(&src, a, b);
        double e = fabs(exp(-v) - exp(-x));
        if (e > worst) worst = e;
        err[i] = e;
        if (v == 0 && x == 0) thin++;
        if (fabs(v - x) <= 2 * 0.005 + 1e-4) within++;
    }
    double q = p99(err, N);
    printf("on stored lines at grid fractions: p99 |dT| %.3g, max %.3g; %d of %d within twice the knot "
           "budget in tau (%d empty)\n",
           q, worst, within, N, thin);
    /* eight straight pieces cannot follow every thick line within 0.005 in tau
     * (a broad bump of tau 1.6 measured 0.017): most lines, and T, hold */
    CHECK(q <= 0.015 && worst <= 0.03 && within >= N * 3 / 4); /* measured 0.0105, 0.014, 374 */
    vxt_texture_free(t);
}

/* A real cloud on its voxels: profiles against the exact cell-by-cell
 * integral, and better than the chord's share by a margin. */
static void test_voxels(void) {
    vxt_source src;
    vxt_volume *v = test_load_wdas(&src);
    if (!v) return;
    vxt_texture *t = bake_src(&src, 16, 1, 0), *flat = bake_src(&src, 16, 0, 0);
    enum { N = 2000 };
    static double ep[N], ee[N];
    uint64_t r = 0xd15e;
    for (int i = 0; i < N; i++) {
        double a[3], b[3];
        inside_point(&r, src.box_min, src.box_max, a);
        inside_point(&r, src.box_min, src.box_max, b);
        double ex = seg_exact(&src, a, b);
        ep[i] = fabs(exp(-vxt_trace_segment(t, a, b, NULL)) - exp(-ex));
        ee[i] = fabs(exp(-vxt_trace_segment(flat, a, b, NULL)) - exp(-ex));
    }
    double seg = p99(ep, N), est = p99(ee, N);
    printf("Disney cloud, 16 cells: segments p99 |dT| %.4f (share of the chord %.4f)\n", seg, est);
    CHECK(seg < 0.6 * est);
    vxt_texture_free(t);
    vxt_texture_free(flat);
    vxt_volume_free(v);
}

/* Written, read whole, streamed in pieces, lazy (a cache of one chunk too),
 * profiles skipped: the same answers where the profiles are in, the chord's
 * share where they are not. */
static void test_roundtrip(const vxt_scene *s) {
    vxt_texture *t = bake_cloud(s, 8, 1), *flat = bake_cloud(s, 8, 0);
    void *buf = NULL, *buf2 = NULL, *fbuf = NULL;
    size_t n = 0, n2 = 0, fn = 0;
    vxt_diag d;
    CHECK_RC(vxt_write_memory(t, &buf, &n, &d), VXT_OK);
    CHECK_RC(vxt_write_memory(flat, &fbuf, &fn, &d), VXT_OK);
    vxt_texture *rd = NULL, *skip = NULL, *lazy = NULL;
    CHECK_RC(vxt_open_memory(buf, n, NULL, &rd, &d), VXT_OK);
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.skip_profiles = 1;
    CHECK_RC(vxt_open_memory(buf, n, &oo, &skip, &d), VXT_OK);
    vxt_open_options_init(&oo);
    oo.lazy = 1;
    CHECK_RC(vxt_open_memory(buf, n, &oo, &lazy, &d), VXT_OK);
    vxt_texture *tiny = NULL, *lazy_skip = NULL; /* a cache of one chunk; a lazy read without profiles */
    oo.cache_bytes = 1;
    CHECK_RC(vxt_open_memory(buf, n, &oo, &tiny, &d), VXT_OK);
    oo.cache_bytes = 0;
    oo.skip_profiles = 1;
    CHECK_RC(vxt_open_memory(buf, n, &oo, &lazy_skip, &d), VXT_OK);
    if (!rd || !skip || !lazy || !tiny || !lazy_skip) return;
    CHECK_RC(vxt_write_memory(rd, &buf2, &n2, &d), VXT_OK);
    CHECK(n2 == n && !memcmp(buf, buf2, n)); /* rewriting what was read gives the same bytes */
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(rd, &in);
    CHECK(in.format_minor == 3 && in.profiles && in.profiles_ready && in.profile_bytes > 0 &&
          in.profile_bytes < n - fn + 64);
    printf("8 cells: %zu bytes, %zu without profiles (profile chunks %llu)\n", n, fn,
           (unsigned long long)in.profile_bytes);
    vxt_texture_info(skip, &in);
    CHECK(in.profiles && !in.profiles_ready);
    void *nb = NULL;
    size_t nn = 0;
    CHECK_RC(vxt_write_memory(skip, &nb, &nn, &d), VXT_ERR_INVALID_ARG); /* it would lose the profiles */
    CHECK(strstr(d.message, "depth profiles") != NULL);
    /* a stream: before the profile chunks the chord's share, after them the same answers */
    vxt_stream *st = NULL;
    CHECK_RC(vxt_stream_create(NULL, &st, &d), VXT_OK);
    size_t tables_end = n - (size_t)in.profile_bytes;
    CHECK_RC(vxt_stream_feed(st, buf, tables_end, &d), VXT_OK);
    const vxt_texture *ts = vxt_stream_texture(st);
    uint64_t r = 5;
    int same = 0, share_same = 0, estimates = 0;
    for (int i = 0; i < 300; i++) {
        double a[3], b[3], lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
        inside_point(&r, lo, hi, a);
        inside_point(&r, lo, hi, b);
        vxt_hit h = {.struct_size = sizeof h};
        double v = vxt_trace_segment(ts, a, b, &h);
        estimates += (h.flags & VXT_HIT_ESTIMATE) != 0;
        share_same += v == vxt_trace_segment(flat, a, b, NULL) && vxt_trace_segment(skip, a, b, NULL) == v &&
                      vxt_trace_segment(lazy_skip, a, b, NULL) == v;
    }
    CHECK(estimates == 300 && share_same == 300);
    for (size_t at = tables_end; at < n; at += 1000)
        CHECK_RC(vxt_stream_feed(st, (const char *)buf + at, n - at < 1000 ? n - at : 1000, &d), VXT_OK);
    CHECK_RC(vxt_stream_finish(st, &d), VXT_OK);
    r = 5;
    for (int i = 0; i < 300; i++) {
        double a[3], b[3], lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
        inside_point(&r, lo, hi, a);
        inside_point(&r, lo, hi, b);
        vxt_hit h = {.struct_size = sizeof h};
        double v = vxt_trace_segment(t, a, b, &h);
        vxt_hit hl = {.struct_size = sizeof hl};
        same += (h.flags & VXT_HIT_PROFILE) && v == vxt_trace_segment(rd, a, b, NULL) &&
                v == vxt_trace_segment(ts, a, b, NULL) && v == vxt_trace_segment(lazy, a, b, &hl) &&
                (hl.flags & VXT_HIT_PROFILE) && v == vxt_trace_segment(tiny, a, b, NULL);
    }
    CHECK(same == 300);
    vxt_io_stats io = {.struct_size = sizeof io};
    vxt_texture_io_stats(lazy, &io);
    CHECK(io.bytes_read < n && io.chunks_fetched > 0); /* what the segments needed, not the file */
    CHECK_RC(vxt_texture_status(lazy, &d), VXT_OK);
    CHECK_RC(vxt_texture_status(tiny, &d), VXT_OK);
    vxt_stream_free(st);
    free(buf);
    free(buf2);
    free(fbuf);
    vxt_texture_free(t);
    vxt_texture_free(flat);
    vxt_texture_free(rd);
    vxt_texture_free(skip);
    vxt_texture_free(lazy);
    vxt_texture_free(tiny);
    vxt_texture_free(lazy_skip);
}

typedef struct seg_job {
    const vxt_texture *t, *want;
    uint64_t seed;
    int same, n;
} seg_job;

static void *seg_worker(void *arg) {
    seg_job *j = arg;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int i = 0; i < j->n; i++) {
        double a[3], b[3];
        inside_point(&j->seed, lo, hi, a);
        inside_point(&j->seed, lo, hi, b);
        j->same += vxt_trace_segment(j->t, a, b, NULL) == vxt_trace_segment(j->want, a, b, NULL);
    }
    return NULL;
}

/* Four threads on one lazy texture whose cache holds a few chunks: every
 * answer as the resident texture's (and no race under ThreadSanitizer). */
static void test_threads(const vxt_scene *s) {
    vxt_texture *t = bake_cloud(s, 4, 1); /* small: this case runs under ThreadSanitizer too */
    void *buf = NULL;
    size_t n = 0;
    vxt_diag d;
    CHECK_RC(vxt_write_memory(t, &buf, &n, &d), VXT_OK);
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.lazy = 1;
    oo.cache_bytes = 100000;
    vxt_texture *lz = NULL;
    CHECK_RC(vxt_open_memory(buf, n, &oo, &lz, &d), VXT_OK);
    if (!lz) return;
    pthread_t th[4];
    seg_job jobs[4];
    for (int i = 0; i < 4; i++) {
        jobs[i] = (seg_job){lz, t, 100 + (uint64_t)i, 0, 250};
        pthread_create(&th[i], NULL, seg_worker, &jobs[i]);
    }
    int same = 0;
    for (int i = 0; i < 4; i++) {
        pthread_join(th[i], NULL);
        same += jobs[i].same;
    }
    CHECK(same == 1000);
    vxt_io_stats io = {.struct_size = sizeof io};
    vxt_texture_io_stats(lz, &io);
    CHECK(io.evictions > 0); /* the cache was too small to keep everything */
    vxt_texture_free(lz);
    vxt_texture_free(t);
    free(buf);
}

static uint32_t rd32(const uint8_t *p) {
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}
static uint64_t rd64(const uint8_t *p) {
    return rd32(p) | (uint64_t)rd32(p + 4) << 32;
}
static void wr32(uint8_t *p, uint32_t v) {
    for (int i = 0; i < 4; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}
static void wr64(uint8_t *p, uint64_t v) {
    wr32(p, (uint32_t)v);
    wr32(p + 4, (uint32_t)(v >> 32));
}

/* Where the prof block sits (its header offset), or 0. */
static size_t find_prof(const uint8_t *b, size_t n) {
    size_t at = 76;
    while (at + 16 <= n) {
        uint64_t len = rd64(b + at + 8);
        if (!memcmp(b + at, "prof", 4)) return at;
        if (!memcmp(b + at, "END ", 4)) return 0;
        at += 16 + (size_t)len + 4;
    }
    return 0;
}

/* b with profile chunk k's payload replaced by data (n bytes), every later
 * offset, the sizes and the CRCs rewritten; its size in *m. */
static uint8_t *replace_prof_chunk(const uint8_t *b, size_t n, size_t pa, uint32_t k, const uint8_t *data,
                                   size_t len, size_t *m) {
    uint32_t count = rd32(b + pa + 16);
    const uint8_t *e = b + pa + 16 + 24 + 64 * (size_t)k;
    uint64_t off = rd64(e + 32), cs = rd64(e + 40);
    *m = n - (size_t)cs + len;
    uint8_t *f = malloc(*m);
    memcpy(f, b, (size_t)off + 32);
    memcpy(f + off + 32, data, len);
    memcpy(f + off + 32 + len, b + off + 32 + cs, n - (size_t)(off + 32 + cs));
    wr64(f + off + 24, len); /* the leader's stored size */
    int64_t shift = (int64_t)len - (int64_t)cs;
    for (uint32_t q = k; q < count; q++) {
        uint8_t *eq = f + pa + 16 + 24 + 64 * (size_t)q;
        if (q == k) {
            wr64(eq + 40, len);
            wr64(eq + 48, len);
            wr32(eq + 56, (uint32_t)crc32(0L, data, (uInt)len));
        } else {
            wr64(eq + 32, rd64(eq + 32) + (uint64_t)shift);
        }
    }
    uint64_t plen = rd64(f + pa + 8);
    wr32(f + pa + 16 + plen, (uint32_t)crc32(0L, f + pa, (uInt)(16 + plen)));
    wr64(f + 12 + 48, rd64(f + 12 + 48) + (uint64_t)shift); /* data_size */
    wr32(f + 12 + 60, (uint32_t)crc32(0L, f, 12 + 60));
    return f;
}

static void expect_refused(const void *b, size_t n, vxt_result want, const char *needle, const char *what) {
    vxt_texture *t = NULL;
    vxt_diag d;
    vxt_result r = vxt_open_memory(b, n, NULL, &t, &d);
    if (r != want || (needle && !strstr(d.message, needle))) {
        fprintf(stderr, "%s: got %d (%s), expected %d with '%s'\n", what, (int)r, r ? d.message : "ok",
                (int)want, needle ? needle : "");
        test_failures++;
    }
    vxt_texture_free(t);
}

/* Damage anywhere in the profile data is refused (CRC), a forged knot with
 * valid CRCs is refused by the knot rules, and so are inconsistent headers. */
static void test_hostile(const vxt_scene *s) {
    vxt_texture *t = bake_cloud(s, 4, 1);
    void *vb = NULL;
    size_t n = 0;
    vxt_diag d;
    CHECK_RC(vxt_write_memory(t, &vb, &n, &d), VXT_OK);
    uint8_t *b = vb, *c = malloc(n);
    size_t pa = find_prof(b, n);
    CHECK(pa > 0);
    if (!pa || !c) return;
    const uint8_t *e0 = b + pa + 16 + 24;
    size_t pdata = (size_t)rd64(e0 + 32); /* the first profile chunk */
    int refused = 0, tried = 0;
#ifdef VXT_SANITIZED /* a sparser sample: each open costs more there */
    const size_t step = 29;
#else
    const size_t step = 7;
#endif
    for (size_t i = pa; i < n; i += (i < pa + 200 || i >= pdata ? step : 61)) {
        memcpy(c, b, n);
        c[i] ^= 0x5a;
        vxt_texture *x = NULL;
        tried++;
        refused += vxt_open_memory(c, n, NULL, &x, &d) != VXT_OK;
        vxt_texture_free(x);
    }
    printf("profile data: %d of %d damaged copies refused\n", refused, tried);
    CHECK(refused == tried);
    for (size_t cut = pdata; cut < n; cut += 97)
        expect_refused(b, cut, VXT_ERR_TRUNCATED, NULL, "truncated profiles");
    /* forged chunks with every CRC recomputed: the knot rules refuse them */
    vxt__buf fb = {NULL, 0, 0, NULL, 0};
    vxt__rc_model *model = malloc(sizeof *model);
    vxt__rc_enc rc;
    vxt__rc_enc_init(&rc, &fb);
    vxt__rc_model_init(model);
    vxt__rc_put(&rc, model, 0, 18); /* the first line's knot count: zigzag 9, past the 8 a line holds */
    vxt__rc_enc_flush(&rc);
    free(model);
    size_t m = 0;
    CHECK(!fb.failed);
    uint8_t *f = replace_prof_chunk(b, n, pa, 0, fb.p, fb.len, &m);
    free(fb.p);
    expect_refused(f, m, VXT_ERR_CORRUPT, "cell 0, line 0: knot count = 9 (expected 0 .. 8)",
                   "forged knot count");
    free(f);
    /* a valid chunk with one byte after its stream */
    uint64_t cs0 = rd64(e0 + 40);
    uint8_t *longer = calloc(1, (size_t)cs0 + 1);
    memcpy(longer, b + pdata + 32, (size_t)cs0);
    f = replace_prof_chunk(b, n, pa, 0, longer, (size_t)cs0 + 1, &m);
    expect_refused(f, m, VXT_ERR_CORRUPT, "has bytes left after its last line", "a byte after the stream");
    free(f);
    free(longer);
    /* the optional-feature bit cleared while the prof block stays */
    memcpy(c, b, n);
    wr64(c + 12 + 16, rd64(c + 12 + 16) & ~(uint64_t)2);
    wr32(c + 12 + 60, (uint32_t)crc32(0L, c, 12 + 60));
    expect_refused(c, n, VXT_ERR_CORRUPT, "optional_features bit 1", "bit cleared");
    free(c);
    free(vb);
    vxt_texture_free(t);
}

static void test_refused_options(const vxt_scene *s) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = 4;
    o.angles = 5;
    o.profiles = 1;
    o.param = VXT_PARAM_HEMIOCT;
    vxt_texture *t = NULL;
    vxt_diag d;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "face-pair") != NULL);
    o.param = VXT_PARAM_PAIRS;
    o.profile_error = -1;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
    o.profile_error = 0;
    vxt_part *p = NULL; /* parts store profiles (test_parts.profiles), of face pairs only */
    o.param = VXT_PARAM_HEMIOCT;
    CHECK_RC(vxt_bake_part(&src, &o, 0, 2, &p, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "face-pair") != NULL);
    CHECK(p == NULL);
}

int main(int argc, char **argv) {
    vxt_scene *s = test_cloud_scene();
    TEST_CASE("geometry", test_geometry(s));
    TEST_CASE("lengths", test_lengths(s));
    TEST_CASE("cloud_accuracy", test_cloud_accuracy(s));
    TEST_CASE("on_lines", test_on_lines(s));
    TEST_CASE("roundtrip", test_roundtrip(s));
    TEST_CASE("threads", test_threads(s));
    TEST_CASE("hostile", test_hostile(s));
    TEST_CASE("refused_options", test_refused_options(s));
    TEST_CASE("voxels", test_voxels());
    vxt_scene_free(s);
    return test_report("test_segments");
}
