/* The grids over the box that answer queries from inside: the density sketch
 * (format-spec 14) -- segments and rays from inside as the chord's tau times
 * the sketch's share, against the closed-form integrals of the demo cloud and
 * of a homogeneous field; the share's additivity and its exactness for
 * uniform density; write / read / stream / lazy / batch agreement; the
 * reader's refusals of damaged or forged dens blocks -- and the light volume
 * (format-spec 15): shadow rays against the closed form, which queries it
 * answers, batches, and forged lite blocks. */
#include "testutil.h"

#include <zlib.h>

static double light_dir[3] = {0.3, 0.9, 0.3};
static int light_cells; /* bake_with also bakes a light volume when > 0 */

static vxt_texture *bake_with(const vxt_scene *s, vxt_param param, int cells, int sketch) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    test_options(&o, param, cells, param == VXT_PARAM_PAIRS ? 9 : 17, 8);
    o.levels = 1;
    o.interp = VXT_INTERP_CUBIC;
    o.sketch_cells = sketch;
    o.light_cells = light_cells;
    memcpy(o.light_dir, light_dir, sizeof o.light_dir);
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_bake(&src, &o, &t, &d) != VXT_OK) {
        fprintf(stderr, "bake: %s\n", d.message);
        abort();
    }
    return t;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double p99(double *e, int n) {
    qsort(e, (size_t)n, sizeof *e, cmp_double);
    return e[n * 99 / 100];
}

static double seg_exact(const vxt_scene *s, const double a[3], const double b[3]) {
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(l > 0)) return 0;
    double u[3] = {d[0] / l, d[1] / l, d[2] / l};
    return vxt_scene_integrate(s, a, u, 0, l);
}

/* Query i of kind k: 0 segments between uniform inside points, 1 rays from an
 * inside point (b far outside along a uniform direction). */
static void query(uint64_t *r, int k, double a[3], double b[3]) {
    for (int i = 0; i < 3; i++)
        a[i] = test_uniform(r);
    if (k == 0) {
        for (int i = 0; i < 3; i++)
            b[i] = test_uniform(r);
        return;
    }
    double z = 2 * test_uniform(r) - 1, phi = 6.283185307179586 * test_uniform(r), q = sqrt(1 - z * z);
    double d[3] = {q * cos(phi), q * sin(phi), z};
    for (int i = 0; i < 3; i++)
        b[i] = a[i] + 4 * d[i];
}

/* p99 |dT| of n queries of kind k on t against the closed form; *flags_all
 * the hit flags every answer carried. */
static double segment_p99(const vxt_texture *t, const vxt_scene *s, int k, int n, unsigned *flags_all) {
    double *e = malloc(sizeof(double) * (size_t)n);
    uint64_t r = 0x5e7c4 + (uint64_t)k;
    *flags_all = ~0u;
    for (int i = 0; i < n; i++) {
        double a[3], b[3];
        query(&r, k, a, b);
        vxt_hit h = {.struct_size = sizeof h};
        double got = vxt_trace_segment(t, a, b, &h);
        *flags_all &= h.flags;
        e[i] = fabs(exp(-got) - exp(-seg_exact(s, a, b)));
    }
    double v = p99(e, n);
    free(e);
    return v;
}

/* The demo cloud at 16 cells: the sketch answers segments and rays from
 * inside within 0.01 (measured 0.0072 / 0.0063), the chord's share of its
 * length is 25x off; a per-face texture takes a sketch too. */
static void test_cloud_accuracy(const vxt_scene *s) {
    vxt_texture *t = bake_with(s, VXT_PARAM_PAIRS, 16, 32);
    vxt_texture *plain = bake_with(s, VXT_PARAM_PAIRS, 16, 0);
    unsigned fl;
    double seg = segment_p99(t, s, 0, 20000, &fl);
    CHECK(fl & VXT_HIT_SKETCH);
    double ins = segment_p99(t, s, 1, 20000, &fl);
    CHECK((fl & VXT_HIT_SKETCH) && (fl & VXT_HIT_INSIDE));
    double share = segment_p99(plain, s, 0, 20000, &fl);
    CHECK(fl & VXT_HIT_ESTIMATE);
    printf("demo cloud, 16 cells, 33^3 sketch: segments p99 %.4f, from inside %.4f; chord share %.4f\n", seg,
           ins, share);
    CHECK(seg <= 0.01);
    CHECK(ins <= 0.01);
    CHECK(share >= 10 * seg);
    /* batches large enough to be sorted (5 MB of tables) answer as single
     * calls, rays from inside (the kept lines find their chord again) and
     * segments alike */
    enum { NB = 4096 };
    static double qa[3 * NB], qb[3 * NB], qd[3 * NB], rt[NB], st[NB];
    uint64_t r = 11;
    for (int i = 0; i < NB; i++) {
        query(&r, i % 2, qa + 3 * i, qb + 3 * i);
        for (int k = 0; k < 3; k++)
            qd[3 * i + k] = qb[3 * i + k] - qa[3 * i + k];
    }
    CHECK(vxt_batch_scratch_size(t, NB) > 0);
    vxt_trace_batch(t, NB, qa, qd, rt, NULL);
    vxt_trace_segment_batch(t, NB, qa, qb, st, NULL);
    int same = 1;
    for (int i = 0; i < NB; i++) {
        same &= rt[i] == vxt_trace(t, qa + 3 * i, qd + 3 * i, NULL);
        same &= st[i] == vxt_trace_segment(t, qa + 3 * i, qb + 3 * i, NULL);
    }
    CHECK(same);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.sketch_nodes[0] == 33 && in.sketch_nodes[1] == 33 && in.sketch_nodes[2] == 33);
    CHECK(in.format_minor == 5);
    vxt_texture *pf = bake_with(s, VXT_PARAM_HEMIOCT, 16, 32), *pf0 = bake_with(s, VXT_PARAM_HEMIOCT, 16, 0);
    double pfs = segment_p99(pf, s, 0, 5000, &fl);
    CHECK(fl & VXT_HIT_SKETCH);
    double pf_share = segment_p99(pf0, s, 0, 5000, &fl);
    printf("per-face 16/17: segments p99 %.4f with the sketch, %.4f by the chord's share\n", pfs, pf_share);
    CHECK(pfs < 0.5 * pf_share);
    vxt_texture_free(pf);
    vxt_texture_free(pf0);
    vxt_texture_free(plain);
    vxt_texture_free(t);
}

/* Uniform density: the sketch is flat, so the share is the length's and a
 * segment's tau is the chord's times its fraction, exactly; the share adds
 * along a line and does not care about direction. */
static void test_uniform_field(void) {
    vxt_scene *u = NULL;
    double lo[3] = {0, 0, 0}, hi[3] = {2, 1, 0.5}, c[3] = {1, 0.5, 0.25};
    CHECK_RC(vxt_scene_create(NULL, &u), VXT_OK);
    vxt_scene_set_box(u, lo, hi);
    vxt_scene_add_sphere(u, c, 10, 1.5); /* covers the box */
    vxt_texture *t = bake_with(u, VXT_PARAM_PAIRS, 6, 7);
    uint64_t r = 99;
    double worst = 0, worst_add = 0, worst_rev = 0, worst_share = 0;
    for (int i = 0; i < 2000; i++) {
        double a[3], b[3], m[3];
        for (int k = 0; k < 3; k++) {
            a[k] = lo[k] + (hi[k] - lo[k]) * test_uniform(&r);
            b[k] = lo[k] + (hi[k] - lo[k]) * test_uniform(&r);
        }
        double f = test_uniform(&r);
        for (int k = 0; k < 3; k++)
            m[k] = a[k] + f * (b[k] - a[k]);
        vxt_hit h = {.struct_size = sizeof h};
        double ab = vxt_trace_segment(t, a, b, &h), ex = seg_exact(u, a, b);
        /* both ends inside: the share is |b - a| over the chord's length */
        double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, t0, t1;
        double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (!test_clip(lo, hi, a, d, &t0, &t1) || !(len > 0)) continue;
        double frac = 1 / (t1 - t0);
        worst_share = fmax(worst_share, fabs(ab - h.tau_chord * frac) / (1e-12 + ab));
        double am = vxt_trace_segment(t, a, m, NULL), mb = vxt_trace_segment(t, m, b, NULL);
        double ba = vxt_trace_segment(t, b, a, NULL);
        worst = fmax(worst, fabs(ab - ex) / (1e-9 + ex));
        worst_add = fmax(worst_add, fabs(am + mb - ab) / (1e-9 + ab));
        worst_rev = fmax(worst_rev, fabs(ba - ab) / (1e-9 + ab));
    }
    printf(
        "uniform field: share against the length's %.3g, error against the closed form %.3g (the chord's), "
        "additivity %.3g, reversal %.3g\n",
        worst_share, worst, worst_add, worst_rev);
    CHECK(worst_share < 1e-5);
    CHECK(worst < 0.2); /* the 6-cell chord's own error near the edges */
    CHECK(worst_add < 1e-5);
    CHECK(worst_rev < 1e-4);
    /* a segment a hair long deep inside, and one of length 0 */
    double a[3] = {1, 0.5, 0.25}, b[3] = {1 + 1e-9, 0.5, 0.25};
    double tiny = vxt_trace_segment(t, a, b, NULL);
    CHECK(tiny >= 0 && tiny < 1e-7);
    CHECK(vxt_trace_segment(t, a, a, NULL) == 0);
    vxt_texture_free(t);
    vxt_scene_free(u);
}

/* Segments that cross a face (one end outside), lie in a face plane, miss the
 * box or end on a corner: the sketch's share against the closed form. */
static void test_faces(const vxt_scene *s) {
    vxt_texture *t = bake_with(s, VXT_PARAM_PAIRS, 16, 32);
    enum { N = 4000 };
    static double e[2][N];
    uint64_t r = 21;
    int finite = 1;
    for (int i = 0; i < N; i++) {
        double a[3], b[3];
        for (int k = 0; k < 3; k++) {
            a[k] = 1.6 * test_uniform(&r) - 0.3; /* often outside */
            b[k] = test_uniform(&r);
        }
        e[0][i] = fabs(exp(-vxt_trace_segment(t, a, b, NULL)) - exp(-seg_exact(s, a, b)));
        int axis = i % 3;
        a[axis] = b[axis] = (i / 3) % 2; /* both ends on the plane x_axis = 0 or 1 */
        double got = vxt_trace_segment(t, a, b, NULL);
        finite &= isfinite(got) && got >= 0;
        e[1][i] = fabs(exp(-got) - exp(-seg_exact(s, a, b)));
    }
    double cross = p99(e[0], N), plane = p99(e[1], N);
    printf("segments crossing a face: p99 |dT| %.4f; in a face plane: %.4f\n", cross, plane);
    CHECK(finite);
    CHECK(cross <= 0.01);
    CHECK(plane <= 0.01);
    double out[3] = {2, 2, 2}, out2[3] = {3, 2, 2}, mid[3] = {0.5, 0.5, 0.5}, corner[3] = {1, 1, 1};
    vxt_hit h = {.struct_size = sizeof h};
    CHECK(vxt_trace_segment(t, out, out2, &h) == 0 && (h.flags & VXT_HIT_MISS));
    double got = vxt_trace_segment(t, mid, corner, &h);
    CHECK(fabs(exp(-got) - exp(-seg_exact(s, mid, corner))) <= 0.01);
    CHECK(h.flags & VXT_HIT_SKETCH);
    vxt_texture_free(t);
}

/* An object-to-world map (a rotation, a scale of 2, a shift) moves the
 * sketch with the box: world segments answer as their object-space ones. */
static void test_transform(void) {
    vxt_scene *b = test_box_scene();
    vxt_texture *t = bake_with(b, VXT_PARAM_PAIRS, 8, 16), *m = bake_with(b, VXT_PARAM_PAIRS, 8, 16);
    double M[12] = {0, -2, 0, 10, 2, 0, 0, 0, 0, 0, 2, -2};
    CHECK_RC(vxt_texture_set_transform(m, M), VXT_OK);
    uint64_t r = 5;
    double worst = 0;
    int sketched = 1;
    for (int i = 0; i < 2000; i++) {
        double a[3], c[3], aw[3], cw[3];
        for (int k = 0; k < 3; k++) {
            double lo[3] = {-1, 0, 0}, hi[3] = {2, 1, 0.5};
            a[k] = lo[k] + (hi[k] - lo[k]) * test_uniform(&r);
            c[k] = lo[k] + (hi[k] - lo[k]) * test_uniform(&r);
        }
        for (int k = 0; k < 3; k++) {
            aw[k] = M[4 * k] * a[0] + M[4 * k + 1] * a[1] + M[4 * k + 2] * a[2] + M[4 * k + 3];
            cw[k] = M[4 * k] * c[0] + M[4 * k + 1] * c[1] + M[4 * k + 2] * c[2] + M[4 * k + 3];
        }
        vxt_hit h = {.struct_size = sizeof h};
        double x = vxt_trace_segment(t, a, c, NULL), y = vxt_trace_segment(m, aw, cw, &h);
        sketched &= (h.flags & VXT_HIT_SKETCH) != 0;
        worst = fmax(worst, fabs(x - y) / (1e-9 + x));
    }
    printf("transformed box: worst relative difference %.3g\n", worst);
    CHECK(sketched);
    CHECK(worst < 1e-4);
    vxt_texture_free(t);
    vxt_texture_free(m);
    vxt_scene_free(b);
}

static vxt_texture *reopen(const void *p, size_t n, int lazy) {
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.lazy = lazy;
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_open_memory(p, n, &oo, &t, &d) != VXT_OK) {
        fprintf(stderr, "open: %s\n", d.message);
        return NULL;
    }
    return t;
}

/* Written and read back -- whole, lazily, streamed in pieces -- the sketch
 * answers alike bit for bit, and batches answer as single calls. */
static void test_roundtrip(const vxt_scene *s) {
    vxt_texture *t = bake_with(s, VXT_PARAM_PAIRS, 8, 20);
    void *buf = NULL;
    size_t n = 0;
    vxt_diag d;
    CHECK_RC(vxt_write_memory(t, &buf, &n, &d), VXT_OK);
    vxt_texture *w = reopen(buf, n, 0), *l = reopen(buf, n, 1), *st = NULL;
    vxt_stream *sm = NULL;
    CHECK_RC(vxt_stream_create(NULL, &sm, &d), VXT_OK);
    for (size_t at = 0; at < n; at += 777)
        CHECK_RC(vxt_stream_feed(sm, (const uint8_t *)buf + at, n - at < 777 ? n - at : 777, &d), VXT_OK);
    CHECK_RC(vxt_stream_finish(sm, &d), VXT_OK);
    st = vxt_stream_take(sm);
    CHECK(w && l && st);
    if (!w || !l || !st) return;
    enum { N = 3000 };
    static double a[3 * N], b[3 * N], tau[N];
    uint64_t r = 7;
    for (int i = 0; i < N; i++)
        query(&r, i % 2, a + 3 * i, b + 3 * i);
    vxt_trace_segment_batch(w, N, a, b, tau, NULL);
    int same = 1;
    for (int i = 0; i < N; i++) {
        double x = vxt_trace_segment(t, a + 3 * i, b + 3 * i, NULL);
        same &= x == vxt_trace_segment(w, a + 3 * i, b + 3 * i, NULL);
        same &= x == vxt_trace_segment(l, a + 3 * i, b + 3 * i, NULL);
        same &= x == vxt_trace_segment(st, a + 3 * i, b + 3 * i, NULL);
        same &= x == tau[i];
    }
    CHECK(same);
    double p[3] = {0.3, 0.6, 0.45};
    CHECK(vxt_sketch_density(t, p) == vxt_sketch_density(w, p) && vxt_sketch_density(w, p) > 0);
    CHECK(vxt_sketch_density(NULL, p) == 0);
    vxt_texture_free(w);
    vxt_texture_free(l);
    vxt_texture_free(st);
    vxt_stream_free(sm);
    free(buf);
    vxt_texture_free(t);
}

/* Where a block's payload starts in a written file (0 if none). */
static size_t find_block(const uint8_t *b, size_t n, const char *type) {
    for (size_t i = 76; i + 16 < n; i++)
        if (!memcmp(b + i, type, 4)) return i + 16;
    return 0;
}

/* t written to a new buffer (*buf, *n) and the offset of its `type` block's payload. */
static size_t written_block(const vxt_texture *t, const char *type, void **buf, size_t *n) {
    vxt_diag d;
    CHECK_RC(vxt_write_memory(t, buf, n, &d), VXT_OK);
    size_t p = find_block(*buf, *n, type);
    CHECK(p > 0);
    return p;
}

/* Recompute the CRC of the block whose payload starts at p. */
static void fix_crc(uint8_t *b, size_t p) {
    size_t at = p - 16;
    uint64_t len = 0;
    for (int i = 7; i >= 0; i--)
        len = len << 8 | b[at + 8 + i];
    uint32_t c = (uint32_t)crc32(0L, b + at, (uInt)(16 + len));
    for (int i = 0; i < 4; i++)
        b[at + 16 + len + i] = (uint8_t)(c >> (8 * i));
}

/* One forged copy: what the reader says, and that the message names the field. */
static void refused(const uint8_t *orig, size_t n, size_t off, const void *bytes, size_t count, int fix,
                    vxt_result want, const char *needle) {
    uint8_t *c = malloc(n);
    memcpy(c, orig, n);
    memcpy(c + off, bytes, count);
    size_t p = find_block(c, n, "dens");
    if (!p) p = find_block(c, n, "lite");
    if (fix && p) fix_crc(c, p);
    vxt_texture *t = NULL;
    vxt_diag d;
    vxt_result r = vxt_open_memory(c, n, NULL, &t, &d);
    if (r != want) fprintf(stderr, "forged byte %zu (expected '%s'):\n", off, needle);
    CHECK_RC(r, want);
    if (r != VXT_OK && !strstr(d.message, needle)) {
        fprintf(stderr, "message '%s' lacks '%s'\n", d.message, needle);
        CHECK(0);
    }
    vxt_texture_free(t);
    free(c);
}

/* The file with an optional-feature bit cleared (the header CRC mended): its
 * block without the bit is refused. */
static void refused_without_bit(const uint8_t *b, size_t n, uint8_t bit, const char *needle) {
    uint8_t *c = malloc(n);
    memcpy(c, b, n);
    c[12 + 16] &= (uint8_t)~bit;
    uint32_t hc = (uint32_t)crc32(0L, c, 72);
    for (int i = 0; i < 4; i++)
        c[72 + i] = (uint8_t)(hc >> (8 * i));
    refused(c, n, 0, c, 1, 0, VXT_ERR_CORRUPT, needle);
    free(c);
}

static void test_hostile(const vxt_scene *s) {
    vxt_texture *t = bake_with(s, VXT_PARAM_PAIRS, 3, 6);
    void *buf = NULL;
    size_t n = 0, p = written_block(t, "dens", &buf, &n);
    const uint8_t *b = buf;
    vxt_diag d;
    uint8_t one[4] = {1, 0, 0, 0}, big[4] = {0x01, 0x08, 0, 0}, enc[4] = {7, 0, 0, 0};
    double nan = NAN, neg = -1;
    refused(b, n, p, one, 4, 1, VXT_ERR_CORRUPT, "dens.nodes[0] = 1");
    refused(b, n, p + 8, big, 4, 1, VXT_ERR_CORRUPT, "dens.nodes[2] = 2049");
    refused(b, n, p + 12, enc, 4, 1, VXT_ERR_UNSUPPORTED, "dens.encoding = 7");
    refused(b, n, p + 16, &nan, 8, 1, VXT_ERR_CORRUPT, "dens.scale");
    refused(b, n, p + 16, &neg, 8, 1, VXT_ERR_CORRUPT, "dens.scale");
    /* more nodes than the stream holds (7 x 7 x 7): it ends short */
    uint8_t eight[4] = {8, 0, 0, 0};
    refused(b, n, p, eight, 4, 1, VXT_ERR_INFLATE, "dens");
    /* fewer: bytes left over */
    uint8_t two[4] = {2, 0, 0, 0};
    refused(b, n, p + 4, two, 4, 1, VXT_ERR_INFLATE, "dens");
    uint8_t flip = b[p + 30] ^ 0x5a;
    refused(b, n, p + 30, &flip, 1, 1, VXT_ERR_INFLATE, "dens");
    refused(b, n, p + 30, &flip, 1, 0, VXT_ERR_CRC, "dens");
    /* the header's feature bit cleared: the block without it (header CRC mended) */
    refused_without_bit(b, n, 4, "bit 2");
    /* a second dens block can't be forged in place; the limit on its length can */
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.max_chunk_bytes = 16;
    vxt_texture *x = NULL;
    CHECK_RC(vxt_open_memory(b, n, &oo, &x, &d), VXT_ERR_LIMIT);
    CHECK(strstr(d.message, "dens") != NULL);
    oo.max_chunk_bytes = 1 << 20;
    oo.max_decoded_bytes = 100;
    CHECK_RC(vxt_open_memory(b, n, &oo, &x, &d), VXT_ERR_LIMIT);
    free(buf);
    vxt_texture_free(t);
}

/* Shadow rays from uniform inside points toward the light: within p99 0.01 of
 * the closed form from a 49^3 light volume (measured 0.0045; 33^3: 0.0099), as rays and as
 * segments past the exit, single and batched alike; other queries are not
 * its: another direction, a segment ending inside, an origin outside. */
static void test_light_accuracy(const vxt_scene *s) {
    light_cells = 48;
    vxt_texture *t = bake_with(s, VXT_PARAM_PAIRS, 16, 0);
    light_cells = 0;
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.light_nodes[0] == 49 && in.format_minor == 5);
    double L[3];
    memcpy(L, in.light_dir, sizeof L);
    CHECK(fabs(L[0] * L[0] + L[1] * L[1] + L[2] * L[2] - 1) < 1e-12 && fabs(L[1] - 3 * L[0]) < 1e-12);
    enum { N = 4096 };
    static double o[3 * N], d[3 * N], b[3 * N], ray[N], seg[N], err[N];
    uint64_t r = 3;
    int flagged = 1, same = 1;
    for (int i = 0; i < N; i++) {
        for (int k = 0; k < 3; k++) {
            o[3 * i + k] = test_uniform(&r);
            d[3 * i + k] = L[k];
            b[3 * i + k] = o[3 * i + k] + 2 * L[k];
        }
        vxt_hit h = {.struct_size = sizeof h};
        double x = vxt_trace(t, o + 3 * i, L, &h);
        flagged &= (h.flags & VXT_HIT_LIGHT) && (h.flags & VXT_HIT_INSIDE) && h.tau == x;
        same &=
            x == vxt_trace(t, o + 3 * i, L, NULL) && x == vxt_trace_segment(t, o + 3 * i, b + 3 * i, NULL);
        err[i] = fabs(exp(-x) - exp(-vxt_scene_integrate(s, o + 3 * i, L, 0, 10)));
    }
    vxt_trace_batch(t, N, o, d, ray, NULL);
    vxt_trace_segment_batch(t, N, o, b, seg, NULL);
    for (int i = 0; i < N; i++)
        same &= ray[i] == vxt_trace(t, o + 3 * i, L, NULL) && seg[i] == ray[i];
    double e = p99(err, N);
    printf("light volume 49^3: shadow rays p99 |dT| %.5f\n", e);
    CHECK(flagged);
    CHECK(same);
    CHECK(e <= 0.01);
    /* not the light's: another direction, a segment that ends inside, an origin outside or on a face */
    double p[3] = {0.5, 0.45, 0.5}, other[3] = {0.3, 0.9, 0.31},
           end[3] = {0.5 + 0.1 * L[0], 0.45 + 0.1 * L[1], 0.5 + 0.1 * L[2]};
    double out[3] = {0.5 - 2 * L[0], 0.45 - 2 * L[1], 0.5 - 2 * L[2]}, face[3] = {0.5, 0, 0.5};
    vxt_hit h = {.struct_size = sizeof h};
    vxt_trace(t, p, other, &h);
    CHECK(!(h.flags & VXT_HIT_LIGHT));
    vxt_trace_segment(t, p, end, &h);
    CHECK(!(h.flags & VXT_HIT_LIGHT));
    vxt_trace(t, out, L, &h);
    CHECK(!(h.flags & VXT_HIT_LIGHT) && !(h.flags & VXT_HIT_INSIDE));
    vxt_trace(t, face, L, &h);
    CHECK(!(h.flags & VXT_HIT_LIGHT));
    CHECK(vxt_light_transmittance(NULL, p) == 1);
    vxt_texture_free(t);
}

/* Forged lite blocks (the CRC mended) refused with the field named. */
static void test_light_hostile(const vxt_scene *s) {
    light_cells = 4;
    vxt_texture *t = bake_with(s, VXT_PARAM_PAIRS, 3, 0);
    light_cells = 0;
    void *buf = NULL;
    size_t n = 0, p = written_block(t, "lite", &buf, &n);
    const uint8_t *b = buf;
    uint8_t one[4] = {1, 0, 0, 0}, six[4] = {6, 0, 0, 0}, enc[4] = {2, 0, 0, 0};
    double two = 2, nan = NAN;
    refused(b, n, p, one, 4, 1, VXT_ERR_CORRUPT, "lite.nodes[0] = 1");
    refused(b, n, p + 12, enc, 4, 1, VXT_ERR_UNSUPPORTED, "lite.encoding = 2");
    refused(b, n, p + 16, &two, 8, 1, VXT_ERR_CORRUPT, "lite.direction");
    refused(b, n, p + 24, &nan, 8, 1, VXT_ERR_CORRUPT, "lite.direction");
    refused(b, n, p + 4, six, 4, 1, VXT_ERR_INFLATE, "lite");
    uint8_t flip = b[p + 44] ^ 0x21;
    refused(b, n, p + 44, &flip, 1, 1, VXT_ERR_INFLATE, "lite");
    refused(b, n, p + 44, &flip, 1, 0, VXT_ERR_CRC, "lite");
    refused_without_bit(b, n, 8, "bit 3");
    free(buf);
    vxt_texture_free(t);
}

/* Rays from inside a dense medium (a sphere whose chords reach tau 16) read
 * the chord's tau times the sketch's share: coded in metric 0 (T within E) the
 * chord is capped at -ln(E/2) and so is every ray's tau; in metric 2, the
 * default, tau survives, and the medium thinned four times at render time
 * (exp(-tau/4)) is right.  Against the closed form, 4000 rays. */
static void test_dense_inside(void) {
    vxt_scene *s = test_dense_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    double thin[2], dT[2], big[2];
    for (int m = 0; m < 2; m++) {
        vxt_bake_options o;
        vxt_bake_options_init(&o);
        o.cells = 8;
        o.levels = 1;
        o.sketch_cells = 16;
        o.max_error = 0.02;
        o.error_metric = m ? VXT_ERROR_SCALES : VXT_ERROR_TRANSMITTANCE;
        vxt_texture *t = NULL;
        CHECK_RC(vxt_bake(&src, &o, &t, NULL), VXT_OK);
        void *mem = NULL;
        size_t n = 0;
        vxt_texture *r = NULL; /* the coding happens on writing */
        CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
        CHECK_RC(vxt_open_memory(mem, n, NULL, &r, NULL), VXT_OK);
        uint64_t rng = 0xd3e5e;
        double sum_thin = 0, sum_T = 0;
        long dense = 0, dense_ok = 0;
        for (int i = 0; i < 4000 && r; i++) {
            double a[3], b[3];
            query(&rng, 1, a, b);
            double got = vxt_trace_segment(r, a, b, NULL), want = seg_exact(s, a, b);
            sum_thin += fabs(exp(-got / 4) - exp(-want / 4)) / 4000;
            sum_T += fabs(exp(-got) - exp(-want)) / 4000;
            if (want > 6) { /* rays through the core: is tau within a third? */
                dense++;
                dense_ok += fabs(got - want) < want / 3;
            }
        }
        thin[m] = sum_thin;
        dT[m] = sum_T;
        big[m] = dense ? (double)dense_ok / dense : 0;
        printf(
            "metric %d: %zu bytes; rays from inside: mean |dT| %.4f, mean |d exp(-tau/4)| %.4f, %.0f %% of "
            "%ld rays with tau > 6 within a third\n",
            m ? 2 : 0, n, dT[m], thin[m], 100 * big[m], dense);
        CHECK(dense > 400);
        free(mem);
        vxt_texture_free(r);
        vxt_texture_free(t);
    }
    CHECK(thin[1] < 0.5 * thin[0]);
    CHECK(big[1] > 0.8 && big[0] < 0.5);
    CHECK(dT[1] < 0.03);
    vxt_scene_free(s);
}

static void test_refused_options(const vxt_scene *s) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_PAIRS;
    o.cells = 3;
    o.sketch_cells = 1024;
    vxt_texture *t = NULL;
    vxt_diag d;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "sketch_cells = 1024") != NULL);
    CHECK(t == NULL);
    o.sketch_cells = 4;
    vxt_part *p = NULL;
    CHECK_RC(vxt_bake_part(&src, &o, 0, 2, &p, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "sketch") != NULL);
    CHECK(p == NULL);
    o.sketch_cells = 0;
    o.light_cells = 4;
    o.light_dir[1] = 1;
    o.profiles = 1; /* a part carries a light volume (test_parts.lit) or profiles, not both */
    CHECK_RC(vxt_bake_part(&src, &o, 0, 2, &p, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "light volume, not both") != NULL);
    CHECK(p == NULL);
    o.profiles = 0;
    o.light_dir[1] = 0;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG); /* light_dir zero: before any work */
    CHECK(strstr(d.message, "light_dir") != NULL);
    CHECK(t == NULL);
}

int main(int argc, char **argv) {
    vxt_scene *s = test_cloud_scene();
    TEST_CASE("cloud_accuracy", test_cloud_accuracy(s));
    TEST_CASE("uniform", test_uniform_field());
    TEST_CASE("faces", test_faces(s));
    TEST_CASE("transform", test_transform());
    TEST_CASE("roundtrip", test_roundtrip(s));
    TEST_CASE("hostile", test_hostile(s));
    TEST_CASE("light_accuracy", test_light_accuracy(s));
    TEST_CASE("light_hostile", test_light_hostile(s));
    TEST_CASE("refused_options", test_refused_options(s));
    TEST_CASE("dense_inside", test_dense_inside());
    vxt_scene_free(s);
    return test_report("test_sketch");
}
