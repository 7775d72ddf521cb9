/* Face-pair tables (format-spec 4.4, 7.2): values at nodes exact, lines
 * through edges and corners continuous, reversed rays identical, lines in a
 * face plane and hair-long segments defined, convergence order measured on a
 * smooth scene, codec 4 within its bound, streaming and lazy reads, sorted
 * batches, and the reader's rules for the new kind. */
#include "../src/base/model.h" /* quant_only: one predictor */
#include "testutil.h"

#include <zlib.h>

static vxt_texture *bake_pairs(const vxt_scene *s, int cells, vxt_interp interp, double max_error,
                               int threads) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_PAIRS;
    o.cells = cells;
    o.interp = interp;
    o.max_error = max_error;
    o.threads = threads;
    o.tile_cells = 4;
    return test_bake_with(s, &o);
}

/* Exact tau of the world ray (o, d) inside the box (identity transform; the
 * scene clips to its box). */
static double exact(const vxt_scene *s, const double o[3], const double d[3]) {
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double dn[3] = {d[0] / l, d[1] / l, d[2] / l};
    return vxt_scene_integrate(s, o, dn, 0, INFINITY);
}

/* The object-space point of node (j, k) of face f (unit box, n cells an edge). */
static void node_point(const vxt_texture *t, int f, uint32_t j, uint32_t k, double p[3]) {
    double uv[2];
    vxt_sample_position(t, f, j, k, uv);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    const vxt_face_info *F = &in.faces[f];
    for (int i = 0; i < 3; i++)
        p[i] = F->origin[i] + uv[0] * F->S[i] + uv[1] * F->Up[i];
}

/* A ray from well outside through node a then node b. */
static void ray_through(const double a[3], const double b[3], double o[3], double d[3]) {
    for (int i = 0; i < 3; i++) {
        d[i] = b[i] - a[i];
        o[i] = a[i] - 0.5 * d[i];
    }
}

static void test_nodes_exact(const vxt_scene *s) {
    for (int interp = 0; interp < 2; interp++) {
        vxt_texture *t = bake_pairs(s, 6, (vxt_interp)interp, 0, 0);
        uint64_t rng = 11;
        double worst = 0, worst_sample = 0;
        for (int i = 0; i < 300; i++) {
            int f = (int)(test_uniform(&rng) * 6), g = (int)(test_uniform(&rng) * 6);
            if (f == g || (f ^ 1) == g) g = f ^ 1; /* opposite faces: nodes strictly apart */
            uint32_t j = 1 + (uint32_t)(test_uniform(&rng) * 5), k = 1 + (uint32_t)(test_uniform(&rng) * 5);
            uint32_t jb = 1 + (uint32_t)(test_uniform(&rng) * 5), kb = 1 + (uint32_t)(test_uniform(&rng) * 5);
            double a[3], b[3], o[3], d[3];
            node_point(t, f, j, k, a);
            node_point(t, g, jb, kb, b);
            ray_through(a, b, o, d);
            double want = exact(s, o, d);
            double e1 = fabs(vxt_trace(t, o, d, NULL) - want) / (1 + want);
            double e2 = fabs((double)vxt_sample_line(t, 0, f, j, k, g, jb, kb) - want) / (1 + want);
            if (e1 > worst) worst = e1;
            if (e2 > worst_sample) worst_sample = e2;
        }
        printf("nodes (%s): worst relative |dtau| traced %.3g, stored %.3g\n",
               interp ? "cubic" : "quadrilinear", worst, worst_sample);
        CHECK(worst_sample < 1e-6); /* binary32 storage of the exact integral */
        CHECK(worst < 2e-6);        /* both kernels pass through the nodes */
        vxt_texture_free(t);
    }
}

/* Rays through an edge and a corner answered from either face agree, and
 * rays a hair to either side of the edge match the ray on it. */
static void test_edges_and_corners(const vxt_scene *s) {
    vxt_texture *t = bake_pairs(s, 8, VXT_INTERP_CUBIC, 0, 0);
    uint64_t rng = 5;
    double worst = 0;
    for (int i = 0; i < 200; i++) {
        /* entry on the edge x = 0, z = 0 (faces 0 and 4), exit on the far faces */
        double y = test_uniform(&rng), e[3] = {0, y, 0};
        double q[3] = {0.3 + 0.7 * test_uniform(&rng), test_uniform(&rng), 1};
        double d[3] = {q[0] - e[0], q[1] - e[1], q[2] - e[2]}, o[3];
        for (int k = 0; k < 3; k++)
            o[k] = e[k] - 0.25 * d[k];
        double on = vxt_trace(t, o, d, NULL);
        for (int side = 0; side < 2; side++) {
            double o2[3] = {o[0], o[1], o[2]};
            o2[side ? 0 : 2] += side ? 1e-9 : -1e-9; /* shift the line off the edge into one face */
            double v = vxt_trace(t, o2, d, NULL);
            if (fabs(v - on) > worst) worst = fabs(v - on);
        }
    }
    /* the corner (0, 0, 0) toward the far corner and near it */
    double o[3] = {-0.1, -0.1, -0.1}, d[3] = {1, 1, 1}, c = vxt_trace(t, o, d, NULL);
    double o2[3] = {-0.1, -0.1 + 1e-9, -0.1}, c2 = vxt_trace(t, o2, d, NULL);
    printf("edges: worst jump across the x = 0, z = 0 edge %.3g; corner diagonal %.6g vs %.6g (exact %.6g)\n",
           worst, c, c2, exact(s, o, d));
    CHECK(worst < 1e-5);
    CHECK_NEAR(c, c2, 1e-5);
    CHECK_NEAR(c, exact(s, o, d), 0.02 * (1 + c));
    vxt_texture_free(t);
}

static void test_reversed_and_degenerate(const vxt_scene *s) {
    vxt_texture *t = bake_pairs(s, 8, VXT_INTERP_CUBIC, 0, 0);
    uint64_t rng = 99;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, worst = 0;
    for (int i = 0; i < 2000; i++) {
        double o[3], d[3], o2[3], d2[3];
        vxt_random_line(&rng, lo, hi, o, d);
        for (int k = 0; k < 3; k++) {
            o2[k] = o[k] + 10 * d[k];
            d2[k] = -d[k];
        }
        double a = vxt_trace(t, o, d, NULL), b = vxt_trace(t, o2, d2, NULL);
        if (fabs(a - b) > worst) worst = fabs(a - b);
    }
    printf("reversed rays: worst |dtau| %.3g\n", worst);
    CHECK(worst < 1e-6);
    /* a line lying in the face plane x = 0: entered and left through faces 2 and 3 */
    double o[3] = {0, -0.5, 0.4}, d[3] = {0, 1, 0.05};
    vxt_hit h = {.struct_size = sizeof h};
    double v = vxt_trace(t, o, d, &h), want = exact(s, o, d);
    printf("line in the plane x = 0: tau %.6g (exact %.6g), face %d\n", v, want, h.face);
    CHECK(isfinite(v) && !(h.flags & VXT_HIT_MISS));
    CHECK_NEAR(v, want, 0.02 + 0.05 * want);
    /* a segment a hair long cutting the edge x = 0, y = 0: the line x + y = 1e-6 */
    double o3[3] = {-1, 1 + 1e-6, 0.5}, d3[3] = {1, -1, 0};
    double tiny = vxt_trace(t, o3, d3, &h), tiny_want = exact(s, o3, d3);
    printf("hair-long segment at an edge: tau %.3g (exact %.3g), faces %d\n", tiny, tiny_want, h.face);
    CHECK(!(h.flags & VXT_HIT_MISS) && isfinite(tiny) && tiny >= 0 && tiny < 1e-4);
    /* a zero direction is a miss, not a NaN */
    double z[3] = {0, 0, 0};
    CHECK(vxt_trace(t, o, z, &h) == 0 && (h.flags & VXT_HIT_MISS));
    vxt_texture_free(t);
}

/* An allocator that refuses blocks of `limit` bytes or more once armed. */
typedef struct picky {
    size_t limit;
    int armed, refused;
} picky;
static void *picky_malloc(void *u, size_t n) {
    picky *p = u;
    if (p->armed && n >= p->limit) {
        p->refused++;
        return NULL;
    }
    return malloc(n);
}
static void *picky_realloc(void *u, void *q, size_t n) {
    (void)u;
    return realloc(q, n);
}
static void picky_free(void *u, void *q) {
    (void)u;
    free(q);
}

/* Rays of every sort a batch meets: from outside, from inside, misses, along
 * edges and in face planes, axis-parallel, zero. */
static void batch_rays(int n, double *o, double *d) {
    uint64_t rng = 7;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int i = 0; i < n; i++) {
        double *p = o + 3 * i, *q = d + 3 * i;
        vxt_random_line(&rng, lo, hi, p, q);
        switch (i % 8) {
        case 1: /* from inside */
            for (int k = 0; k < 3; k++)
                p[k] = vxt_random_uniform(&rng);
            break;
        case 2: /* a miss: pointing away */
            for (int k = 0; k < 3; k++)
                q[k] = -q[k];
            break;
        case 3: /* along the edge x = 0, y = 0 or in the plane x = 0 */
            p[0] = 0;
            p[1] = (i % 16 == 3) ? 0 : vxt_random_uniform(&rng);
            p[2] = -1;
            q[0] = 0;
            q[1] = (i % 16 == 3) ? 0 : 0.3;
            q[2] = 1;
            break;
        case 4: /* axis-parallel */
            q[0] = q[1] = 0;
            q[2] = 1;
            p[2] = -2;
            break;
        case 5:
            if (i % 40 == 5) q[0] = q[1] = q[2] = 0;
            break;
        default: break;
        }
    }
}

/* Large batches are looked up in locality order (batch.c): every answer is
 * vxt_trace's bit for bit, and so it stays when the sort's scratch is refused. */
static void test_batch_sorted(const vxt_scene *s) {
    picky pk = {1u << 18, 0, 0}; /* below the scratch of 5000 rays, above any lookup's need */
    vxt_allocator a = {picky_malloc, picky_realloc, picky_free, &pk};
    vxt_bake_options opt;
    vxt_bake_options_init(&opt);
    opt.param = VXT_PARAM_PAIRS;
    opt.cells = 12;
    opt.alloc = &a;
    vxt_texture *t = test_bake_with(s, &opt);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.value_count * 4 > (1u << 20)); /* tables above the size a batch leaves unsorted */
    enum { N = 5000 };
    double *o = malloc(sizeof(double) * 3 * N), *d = malloc(sizeof(double) * 3 * N);
    double *tau = malloc(sizeof(double) * N), *tr = malloc(sizeof(double) * N);
    batch_rays(N, o, d);
    for (int pass = 0; pass < 2; pass++) {
        pk.armed = pass;
        vxt_trace_batch(t, N, o, d, tau, tr);
        int same = 1, hits = 0, inside = 0;
        for (int i = 0; i < N; i++) {
            vxt_hit h = {.struct_size = sizeof h};
            double x = vxt_trace(t, o + 3 * i, d + 3 * i, &h);
            if (x != tau[i] || tr[i] != exp(-x)) same = 0;
            hits += !(h.flags & VXT_HIT_MISS);
            inside += (h.flags & VXT_HIT_INSIDE) != 0;
        }
        printf("batch of %d (%s): %d hits, %d from inside, %s single calls\n", N,
               pass ? "scratch refused" : "sorted", hits, inside, same ? "identical to" : "DIFFERENT from");
        CHECK(same);
        CHECK(hits > N / 2 && inside > N / 16);
    }
    CHECK(pk.refused > 0); /* the second pass did go without the scratch */
    /* the caller's scratch: sized by the library, a misaligned block, too small a block */
    size_t need = vxt_batch_scratch_size(t, N);
    CHECK(need > (size_t)N * 40 && need < (size_t)N * 200);
    CHECK(vxt_batch_scratch_size(t, 100) == 0 && vxt_batch_scratch_size(NULL, N) == 0);
    char *mine = malloc(need + 1);
    double *tau2 = malloc(sizeof(double) * N);
    vxt_trace_batch_scratch(t, N, o, d, tau2, NULL, mine + 1, need);
    CHECK(memcmp(tau, tau2, sizeof(double) * N) == 0);
    vxt_trace_batch_scratch(t, N, o, d, tau2, NULL, mine, 100);
    CHECK(memcmp(tau, tau2, sizeof(double) * N) == 0);
    free(mine);
    free(tau2);
    free(o);
    free(d);
    free(tau);
    free(tr);
    vxt_texture_free(t);
}

/* p99 |dtau| over fixed random lines. */
static double p99_error(const vxt_scene *s, const vxt_texture *t, int n) {
    uint64_t rng = 1234;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    double *e = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) {
        double o[3], d[3];
        vxt_random_line(&rng, lo, hi, o, d);
        e[i] = fabs(vxt_trace(t, o, d, NULL) - exact(s, o, d));
    }
    for (int i = 1; i < n; i++) /* insertion sort: n is small */
        for (int j = i; j > 0 && e[j] < e[j - 1]; j--) {
            double x = e[j];
            e[j] = e[j - 1];
            e[j - 1] = x;
        }
    double p = e[(int)(0.99 * n)];
    free(e);
    return p;
}

/* Smooth density reaching the faces: quadrilinear converges at second order
 * and the extrapolated Catmull-Rom at third (clamped borders would halve it). */
static void test_convergence(void) {
    vxt_scene *s = NULL;
    vxt_scene_create(NULL, &s);
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c1[3] = {0.4, 0.5, 0.45}, c2[3] = {0.65, 0.4, 0.6};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_gaussian(s, c1, 0.22, 1.5);
    vxt_scene_add_gaussian(s, c2, 0.15, 1.0);
    double e[2][3];
    int ns[3] = {6, 12, 24};
    for (int interp = 0; interp < 2; interp++)
        for (int i = 0; i < 3; i++) {
            vxt_texture *t = bake_pairs(s, ns[i], (vxt_interp)interp, 0, 0);
            e[interp][i] = p99_error(s, t, 3000);
            vxt_texture_free(t);
        }
    double ql = log2(e[0][1] / e[0][2]), cl = log2(e[1][1] / e[1][2]);
    printf("convergence, p99 |dtau| at n = 6, 12, 24: quadrilinear %.3g %.3g %.3g (order %.2f), "
           "Catmull-Rom %.3g %.3g %.3g (order %.2f)\n",
           e[0][0], e[0][1], e[0][2], ql, e[1][0], e[1][1], e[1][2], cl);
    CHECK(ql > 1.7);
    CHECK(cl > 2.7);
    CHECK(e[1][2] < e[0][2]);
    vxt_scene_free(s);
}

/* Same bytes for any thread count; codec 4 within its bound at every sample
 * after a write and a read; streaming and lazy reads answer as the whole file. */
static void test_bake_and_codec(const vxt_scene *s) {
    vxt_texture *a = bake_pairs(s, 6, VXT_INTERP_CUBIC, 0, 1), *b = bake_pairs(s, 6, VXT_INTERP_CUBIC, 0, 3);
    void *ma, *mb;
    size_t na, nb;
    CHECK_RC(vxt_write_memory(a, &ma, &na, NULL), VXT_OK);
    CHECK_RC(vxt_write_memory(b, &mb, &nb, NULL), VXT_OK);
    CHECK(na == nb && !memcmp(ma, mb, na));
    free(mb);
    vxt_texture_free(b);

    const double E = 0.004;
    vxt_texture *q = bake_pairs(s, 6, VXT_INTERP_CUBIC, E, 0), *r = NULL;
    void *mq;
    size_t nq;
    CHECK_RC(vxt_write_memory(q, &mq, &nq, NULL), VXT_OK);
    CHECK_RC(vxt_open_memory(mq, nq, NULL, &r, NULL), VXT_OK);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(a, &in);
    double worst = 0;
    for (int f = 0; f < 6; f++)
        for (uint32_t k = 0; k < in.faces[f].grid[1]; k++)
            for (uint32_t j = 0; j < in.faces[f].grid[0]; j++)
                for (uint32_t s2 = 0; s2 < in.values_per_sample[f]; s2++) {
                    /* the default metric: every density scale in [1/4, 4] */
                    double dt =
                        test_scaled_error(vxt_sample(a, f, j, k, s2, 0), vxt_sample(r, f, j, k, s2, 0));
                    if (dt > worst) worst = dt;
                }
    printf("codec 5: %zu bytes (flat %zu), worst max_k |d exp(-k tau)| at a sample %.3g (bound %.3g)\n", nq,
           na, worst, E);
    CHECK(worst <= E * (1 + 1e-6));
    CHECK(nq < na / 3);
    vxt_info rin = {.struct_size = sizeof rin};
    vxt_texture_info(r, &rin);
    CHECK(rin.max_error == E && rin.param == VXT_PARAM_PAIRS && rin.format_minor == 6 &&
          rin.error_metric == VXT_ERROR_SCALES);

    /* the whole file, a lazy read and a stream fed byte ranges answer alike */
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.lazy = 1;
    vxt_texture *lz = NULL;
    CHECK_RC(vxt_open_memory(mq, nq, &oo, &lz, NULL), VXT_OK);
    vxt_stream *st = NULL;
    CHECK_RC(vxt_stream_create(NULL, &st, NULL), VXT_OK);
    const unsigned char *bytes = mq;
    for (size_t at = 0; at < nq; at += 777)
        CHECK_RC(vxt_stream_feed(st, bytes + at, nq - at < 777 ? nq - at : 777, NULL), VXT_OK);
    CHECK_RC(vxt_stream_finish(st, NULL), VXT_OK);
    const vxt_texture *sv = vxt_stream_texture(st);
    uint64_t rng = 3;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    int same = 1;
    for (int i = 0; i < 500; i++) {
        double o[3], d[3];
        vxt_random_line(&rng, lo, hi, o, d);
        double w = vxt_trace(r, o, d, NULL);
        same &= vxt_trace(lz, o, d, NULL) == w && sv && vxt_trace(sv, o, d, NULL) == w;
    }
    CHECK(same);
    vxt_stream_free(st);
    vxt_texture_free(lz);
    vxt_texture_free(r);
    vxt_texture_free(q);
    free(mq);
    free(ma);
    vxt_texture_free(a);
}

/* Reader rules of the kind: a FACE block whose grids disagree at an edge and
 * angles other than 0 are refused, naming the field. */
static void test_reader_rules(const vxt_scene *s) {
    vxt_texture *t = bake_pairs(s, 3, VXT_INTERP_CUBIC, 0, 1);
    unsigned char *m;
    size_t n;
    CHECK_RC(vxt_write_memory(t, (void **)&m, &n, NULL), VXT_OK);
    vxt_texture_free(t);
    /* blocks start at 76: TEXR first (16-byte head), then FACE */
    size_t texr = 76, texr_len = 280, face = texr + 16 + texr_len + 4;
    CHECK(!memcmp(m + texr, "TEXR", 4) && !memcmp(m + face, "FACE", 4));
    unsigned char *b = malloc(n);
    vxt_diag d;
    vxt_texture *r = NULL;

    memcpy(b, m, n);
    b[face + 16 + 4] = 5; /* face 0's J: 4 nodes along z, face 1 still has 4 */
    uint32_t crc = (uint32_t)crc32(0, b + face, (uInt)(16 + 6 * 320));
    memcpy(b + face + 16 + 6 * 320, &crc, 4);
    CHECK_RC(vxt_open_memory(b, n, NULL, &r, &d), VXT_ERR_CORRUPT);
    printf("mismatched grids: %s\n", d.message);
    CHECK(strstr(d.message, "FACE") != NULL);

    memcpy(b, m, n);
    b[texr + 16 + 4] = 9; /* angles_a */
    crc = (uint32_t)crc32(0, b + texr, (uInt)(16 + texr_len));
    memcpy(b + texr + 16 + texr_len, &crc, 4);
    CHECK_RC(vxt_open_memory(b, n, NULL, &r, &d), VXT_ERR_CORRUPT);
    printf("angles with pairs: %s\n", d.message);
    CHECK(strstr(d.message, "TEXR.angles") != NULL);
    free(b);
    free(m);
}

/* Codec 5 chunks are stored as they are, so a damaged stream can be made by
 * editing bytes and fixing the CRCs: header fields are refused, and damage in
 * the range-coded body is refused or decodes to finite values, never worse. */
static void codec5_damage(const vxt_scene *s, int predictor) {
    vxt_texture *t = bake_pairs(s, 6, VXT_INTERP_CUBIC, 0.005, 1);
    t->quant_only = predictor + 1; /* 0: the encoder's choice */
    unsigned char *m;
    size_t n;
    CHECK_RC(vxt_write_memory(t, (void **)&m, &n, NULL), VXT_OK);
    vxt_texture_free(t);
    vxt_texture *r = NULL;
    CHECK_RC(vxt_open_memory(m, n, NULL, &r, NULL), VXT_OK);
    size_t ci = 0, count = vxt_texture_chunk_count(r);
    vxt_chunk_info c = {.struct_size = sizeof c};
    for (; ci < count; ci++) /* the first chunk with a body */
        if (vxt_texture_chunk(r, ci, &c) == VXT_OK && c.codec == 5 && c.stored_size > 64) break;
    vxt_texture_free(r);
    CHECK(ci < count);
    /* the index entry of chunk ci: after the INDX block head, count and entry size */
    size_t indx = 0;
    for (size_t at = 76; at + 20 < n; at += 16 + (size_t)(m[at + 8] | m[at + 9] << 8 | m[at + 10] << 16) + 4)
        if (!memcmp(m + at, "INDX", 4)) {
            indx = at;
            break;
        }
    CHECK(indx > 0);
    size_t ilen = 8 + 64 * count, entry = indx + 16 + 8 + 64 * ci, body = (size_t)c.offset + 32;
    unsigned char *b = malloc(n);
    int refused = 0, finite = 1;
    for (int trial = 0; trial < 40; trial++) {
        memcpy(b, m, n);
        if (trial == 0)
            b[body + 21] = 17; /* predictor: 16 is the last */
        else if (trial == 1)
            b[body + 22] = 0; /* entropy: codec 4's planes under codec 5 */
        else
            b[body + 24 + (size_t)(trial * 7919) % (size_t)(c.stored_size - 24)] ^=
                (unsigned char)(1 + trial);
        uint32_t crc = (uint32_t)crc32(0, b + body, (uInt)c.stored_size);
        memcpy(b + entry + 56, &crc, 4);
        crc = (uint32_t)crc32(0, b + indx, (uInt)(16 + ilen));
        memcpy(b + indx + 16 + ilen, &crc, 4);
        vxt_diag d;
        vxt_result rr = vxt_open_memory(b, n, NULL, &r, &d);
        if (trial < 2) CHECK(rr == VXT_ERR_CORRUPT);
        if (rr != VXT_OK) {
            refused++;
            continue;
        }
        double o[3] = {-1, 0.4, 0.5}, dd[3] = {1, 0.1, 0.05};
        finite &= isfinite(vxt_trace(r, o, dd, NULL));
        vxt_texture_free(r);
    }
    printf("codec 5 damage, predictor %d: %d of 40 damaged streams refused, the rest decoded to finite "
           "values: %s\n",
           predictor, refused, finite ? "yes" : "NO");
    CHECK(finite && refused >= 2);
    free(b);
    free(m);
}

/* The encoder's choice, and each family of version 1.4's predictors: the
 * exit-grid one (10) and the four-axis ones (11-16: both entry kernels, no,
 * half and whole surplus). */
static void test_codec5_damage(const vxt_scene *s) {
    static const int p[] = {-1, 9, 10, 11, 12, 13, 16};
    for (size_t i = 0; i < sizeof p / sizeof *p; i++)
        codec5_damage(s, p[i]);
}

/* Every coarse pair sample against -log of the tent-weighted mean
 * transmittance of the finer level over the four node axes (format-spec 4.3). */
/* The pair prefilter: format-spec 4.3's tent, except that a node on a grid end
 * (a box edge) takes the fine end node alone (4.4). */
static int pair_tent(uint32_t n_in, uint32_t n_out, uint32_t c, uint32_t *idx, double *w) {
    if (n_in != n_out && (c == 0 || c == n_out - 1)) {
        idx[0] = c ? n_in - 1 : 0;
        w[0] = 1;
        return 1;
    }
    return test_tent(n_in, n_out, 0, c, idx, w);
}

static void test_levels(const vxt_scene *s) {
    vxt_texture *t = bake_pairs(s, 8, VXT_INTERP_CUBIC, 0, 0);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.level_count == 3); /* 8 -> 4 -> 2 cells */
    uint64_t rng = 17;
    double worst = 0;
    for (int l = 1; l < in.level_count; l++) {
        vxt_level_info P = {.struct_size = sizeof P}, L = {.struct_size = sizeof L};
        vxt_texture_level(t, l - 1, &P);
        vxt_texture_level(t, l, &L);
        CHECK(L.grid[0][0] == P.grid[0][0] / 2 + 1);
        for (int i = 0; i < 200; i++) {
            int f = (int)(test_uniform(&rng) * 6), g = (f + 1 + (int)(test_uniform(&rng) * 5)) % 6;
            uint32_t c[4], ix[4][64];
            double w[4][64];
            int n[4];
            const uint32_t *gl[4] = {L.grid[f], L.grid[f] + 1, L.grid[g], L.grid[g] + 1};
            const uint32_t *gp[4] = {P.grid[f], P.grid[f] + 1, P.grid[g], P.grid[g] + 1};
            for (int a = 0; a < 4; a++) {
                c[a] = (uint32_t)(test_uniform(&rng) * *gl[a]);
                n[a] = pair_tent(*gp[a], *gl[a], c[a], ix[a], w[a]);
            }
            double T = 0;
            for (int a = 0; a < n[0]; a++)
                for (int b = 0; b < n[1]; b++)
                    for (int x = 0; x < n[2]; x++)
                        for (int y = 0; y < n[3]; y++)
                            T += w[0][a] * w[1][b] * w[2][x] * w[3][y] *
                                 exp(-(double)vxt_sample_line(t, l - 1, f, ix[0][a], ix[1][b], g, ix[2][x],
                                                              ix[3][y]));
            double want = -log(T), got = vxt_sample_line(t, l, f, c[0], c[1], g, c[2], c[3]);
            double e = fabs(got - want) / (1 + want);
            if (e > worst) worst = e;
        }
    }
    /* a blended trace sits between its two levels in transmittance */
    double o[3] = {-0.5, 0.3, 0.4}, d[3] = {1, 0.2, 0.1};
    double t0 = vxt_trace_level(t, o, d, 0, NULL), t1 = vxt_trace_level(t, o, d, 1, NULL),
           th = vxt_trace_level(t, o, d, 0.5, NULL);
    printf("pair levels: worst prefilter error %.3g; trace at levels 0, 0.5, 1: %.5g %.5g %.5g\n", worst, t0,
           th, t1);
    CHECK(worst < 1e-5);
    CHECK_NEAR(exp(-th), 0.5 * (exp(-t0) + exp(-t1)), 1e-5);
    vxt_texture_free(t);
}

/* The point of node (j, k) of face f at level l. */
static void node_point_at(const vxt_info *in, const vxt_texture *t, int l, int f, uint32_t j, uint32_t k,
                          double p[3]) {
    double uv[2];
    vxt_sample_position_at(t, l, f, j, k, uv);
    const vxt_face_info *F = &in->faces[f];
    for (int i = 0; i < 3; i++)
        p[i] = F->origin[i] + uv[0] * F->S[i] + uv[1] * F->Up[i];
}

/* The largest |tau| difference, at level l, between the two tables holding a
 * line from an edge node (seen from faces f1 and f2) to node (jj, kk) of g. */
static double edge_line_gap(const vxt_texture *t, const vxt_info *in, const vxt_level_info *L, int l, int f1,
                            int f2, uint32_t j1, uint32_t k1, long *lines) {
    double p1[3], worst = 0;
    node_point_at(in, t, l, f1, j1, k1, p1);
    for (uint32_t k2 = 0; k2 < L->grid[f2][1]; k2++)
        for (uint32_t j2 = 0; j2 < L->grid[f2][0]; j2++) {
            double p2[3];
            node_point_at(in, t, l, f2, j2, k2, p2);
            if (fabs(p1[0] - p2[0]) + fabs(p1[1] - p2[1]) + fabs(p1[2] - p2[2]) > 1e-12) continue;
            for (int g = 0; g < 6; g++)
                for (uint32_t kk = 0; g != f1 && g != f2 && kk < L->grid[g][1]; kk++)
                    for (uint32_t jj = 0; jj < L->grid[g][0]; jj++) {
                        double e = fabs(vxt_sample_line(t, l, f1, j1, k1, g, jj, kk) -
                                        vxt_sample_line(t, l, f2, j2, k2, g, jj, kk));
                        worst = e > worst ? e : worst;
                        ++*lines;
                    }
        }
    return worst;
}

/* Every level: a line from a node on a box edge has one value, whichever of
 * the two faces' tables holds it (level 0 bit for bit; coarse levels up to the
 * order the separable passes add in). */
static void test_levels_edges_agree(const vxt_scene *s) {
    vxt_texture *t = bake_pairs(s, 8, VXT_INTERP_CUBIC, 0, 0);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    for (int l = 0; l < in.level_count; l++) {
        vxt_level_info L = {.struct_size = sizeof L};
        vxt_texture_level(t, l, &L);
        double worst = 0;
        long lines = 0;
        for (int f1 = 0; f1 < 6; f1++)
            for (int f2 = f1 + 1; f2 < 6; f2++)
                for (uint32_t k1 = 0; f1 / 2 != f2 / 2 && k1 < L.grid[f1][1]; k1++)
                    for (uint32_t j1 = 0; j1 < L.grid[f1][0]; j1++) {
                        double e = edge_line_gap(t, &in, &L, l, f1, f2, j1, k1, &lines);
                        worst = e > worst ? e : worst;
                    }
        printf("level %d: %ld lines from edge nodes, largest gap between their two tables %.3g\n", l, lines,
               worst);
        CHECK(lines > 0);
        CHECK(l == 0 ? worst == 0 : worst < 1e-5);
    }
    vxt_texture_free(t);
}

/* Metric 2 keeps tau where T is small (format-spec 6.6), metric 0 caps it at
 * -ln(E/2): a dense sphere (chords up to tau 16) coded both ways and decoded;
 * every table sample checked against its bound. */
static void test_tau_kept(void) {
    vxt_scene *s = test_dense_scene();
    const double E = 0.02;
    for (int m = 0; m < 3; m += 2) {
        vxt_bake_options o;
        vxt_bake_options_init(&o);
        o.cells = 6;
        o.max_error = E;
        o.error_metric = (vxt_error_metric)m;
        vxt_texture *a = test_bake_with(s, &o), *r = NULL;
        void *mem;
        size_t n;
        CHECK_RC(vxt_write_memory(a, &mem, &n, NULL), VXT_OK);
        CHECK_RC(vxt_open_memory(mem, n, NULL, &r, NULL), VXT_OK);
        vxt_info in = {.struct_size = sizeof in};
        vxt_texture_info(a, &in);
        double worst_t = 0, worst_s = 0, worst_rel = 0, top = 0, dense = 0;
        for (int f = 0; f < 6 && r; f++)
            for (uint32_t k = 0; k < in.faces[f].grid[1]; k++)
                for (uint32_t j = 0; j < in.faces[f].grid[0]; j++)
                    for (uint32_t i = 0; i < in.values_per_sample[f]; i++) {
                        double x = vxt_sample(a, f, j, k, i, 0), y = vxt_sample(r, f, j, k, i, 0);
                        worst_t = fmax(worst_t, fabs(exp(-x) - exp(-y)));
                        worst_s = fmax(worst_s, test_scaled_error(x, y));
                        top = fmax(top, y);
                        if (x > 5 && x < 12) { /* beyond 4: |dtau| <= -4 ln(1 - E exp(tau / 4)) */
                            worst_rel = fmax(worst_rel, fabs(x - y) / (-4 * log(1 - E * exp(x / 4))));
                            dense++;
                        }
                    }
        printf("metric %d, E %g: %zu bytes, worst |dT| %.3g, worst max_k |d exp(-k tau)| %.3g, largest "
               "decoded tau %.3g, %g samples with tau in (5, 12), worst |dtau| / (-4 ln(1 - E exp(tau/4))) "
               "%.3g\n",
               m, E, n, worst_t, worst_s, top, dense, worst_rel);
        CHECK(dense > 100);
        CHECK(worst_t <= E * (1 + 1e-6));
        if (m == VXT_ERROR_SCALES) {
            CHECK(worst_s <= E * (1 + 1e-6));
            CHECK(worst_rel <= 1 + 1e-6);
            CHECK(top > 15);
        } else {
            CHECK(fabs(top - -log(E / 2)) < 1e-5); /* the cap this metric leaves */
        }
        free(mem);
        vxt_texture_free(a);
        vxt_texture_free(r);
    }
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    vxt_scene *s = test_cloud_scene();
    TEST_CASE("nodes_exact", test_nodes_exact(s));
    TEST_CASE("edges_and_corners", test_edges_and_corners(s));
    TEST_CASE("reversed_and_degenerate", test_reversed_and_degenerate(s));
    TEST_CASE("bake_and_codec", test_bake_and_codec(s));
    TEST_CASE("reader_rules", test_reader_rules(s));
    TEST_CASE("levels", test_levels(s));
    TEST_CASE("levels_edges_agree", test_levels_edges_agree(s));
    TEST_CASE("codec5_damage", test_codec5_damage(s));
    TEST_CASE("batch_sorted", test_batch_sorted(s));
    TEST_CASE("tau_kept", test_tau_kept());
    vxt_scene_free(s);
    TEST_CASE("convergence", test_convergence());
    return test_report("test_pairs");
}
