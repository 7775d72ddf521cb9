/* Minimal test harness: checks count failures; main returns their number. */
#ifndef VXT_TESTUTIL_H
#define VXT_TESTUTIL_H

#include "vxt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int test_failures;

#define CHECK(cond)                                                                                          \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);                         \
            test_failures++;                                                                                 \
        }                                                                                                    \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                                                \
    do {                                                                                                     \
        double a_ = (a), b_ = (b), t_ = (tol);                                                               \
        if (!(fabs(a_ - b_) <= t_)) {                                                                        \
            fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.17g, %s = %.17g, |diff| %.3g > %.3g\n",        \
                    __FILE__, __LINE__, #a, a_, #b, b_, fabs(a_ - b_), t_);                                  \
            test_failures++;                                                                                 \
        }                                                                                                    \
    } while (0)

#define CHECK_RC(expr, want)                                                                                 \
    do {                                                                                                     \
        vxt_result r_ = (expr);                                                                              \
        if (r_ != (want)) {                                                                                  \
            fprintf(stderr, "%s:%d: %s returned %d (%s), expected %d (%s)\n", __FILE__, __LINE__, #expr,     \
                    (int)r_, vxt_strerror(r_), (int)(want), vxt_strerror(want));                             \
            test_failures++;                                                                                 \
        }                                                                                                    \
    } while (0)

/* Test cases: a program runs every case, or the one named by its first
 * argument (how ctest registers each case on its own); "--list" names them. */
static const char *test_asked;
static int test_ran;

static inline int test_selected(int argc, char **argv, const char *name) {
    test_asked = argc > 1 ? argv[1] : NULL;
    if (test_asked && !strcmp(test_asked, "--list")) {
        printf("%s\n", name);
        return 0;
    }
    if (test_asked && strcmp(test_asked, name)) return 0;
    test_ran = 1;
    return 1;
}

/* Run `call` as case `name` if it was asked for (or none was). */
#define TEST_CASE(name, call)                                                                                \
    do {                                                                                                     \
        if (test_selected(argc, argv, name)) {                                                               \
            call;                                                                                            \
        }                                                                                                    \
    } while (0)

static inline int test_report(const char *name) {
    if (test_asked && strcmp(test_asked, "--list") && !test_ran) {
        fprintf(stderr, "%s: no case named '%s'\n", name, test_asked);
        return 1;
    }
    if (test_failures)
        fprintf(stderr, "%s: %d check(s) failed\n", name, test_failures);
    else
        printf("%s: all checks passed\n", name);
    return test_failures ? 1 : 0;
}

/* IEEE binary16 h (non-negative) as a float, written from the format, not the library's. */
static inline float test_half_to_float(uint16_t h) {
    int e = (h >> 10) & 31, m = h & 1023;
    float v = e == 0 ? ldexpf((float)m, -24) : ldexpf((float)(m | 1024), e - 25);
    return (h & 0x8000) ? -v : v;
}

/* 1 when h is x rounded to the nearest binary16: no farther than either neighbour. */
static inline int test_half_is_nearest(uint16_t h, float x) {
    float v = test_half_to_float(h), up = test_half_to_float((uint16_t)(h + 1));
    float down = h ? test_half_to_float((uint16_t)(h - 1)) : 0;
    return !(fabsf(v - x) > fabsf(up - x) || fabsf(v - x) > fabsf(down - x));
}

/* Uniform in [0, 1): the library's generator (vxt_random_uniform). */
static inline double test_uniform(uint64_t *s) {
    return vxt_random_uniform(s);
}

/* Metric 2's error (format-spec 6.6) by brute force: the largest
 * |exp(-k a) - exp(-k b)| over 401 density scales k spaced evenly in log2
 * from 1/4 to 4 (not the library's closed form). */
static inline double test_scaled_error(double a, double b) {
    double worst = 0;
    for (int i = 0; i <= 400; i++) {
        double k = pow(2.0, -2 + i / 100.0), e = fabs(exp(-k * a) - exp(-k * b));
        worst = e > worst ? e : worst;
    }
    return worst;
}

/* The demo scene, examples/cloud.scene (the one copy of it: tests, benches and
 * the README's commands read that file). */
static inline vxt_scene *test_cloud_scene(void) {
    vxt_scene *s = NULL;
    vxt_diag d;
    if (vxt_scene_create(NULL, &s) != VXT_OK ||
        vxt_scene_load(s, VXT_SOURCE_DIR "/examples/cloud.scene", &d) != VXT_OK) {
        fprintf(stderr, "demo scene: %s\n", d.message);
        abort();
    }
    return s;
}

/* A dense medium whose chords reach tau 16: a sphere (radius 0.45, density 18)
 * and a Gaussian (sigma 0.1, density 2) at the centre of the unit box (the
 * pairs-scales vector; where a coding that caps tau shows). */
static inline vxt_scene *test_dense_scene(void) {
    vxt_scene *s = NULL;
    double c[3] = {0.5, 0.5, 0.5};
    if (vxt_scene_create(NULL, &s) != VXT_OK) abort();
    vxt_scene_add_sphere(s, c, 0.45, 18.0);
    vxt_scene_add_gaussian(s, c, 0.1, 2.0);
    return s;
}

/* The vectors' transform-box scene: a Gaussian and a sphere in the
 * non-cubic box [-1, 2] x [0, 1] x [0, 0.5]. */
static inline vxt_scene *test_box_scene(void) {
    vxt_scene *s = NULL;
    double lo[3] = {-1, 0, 0}, hi[3] = {2, 1, 0.5}, c1[3] = {0.2, 0.5, 0.25}, c2[3] = {1.3, 0.4, 0.3};
    if (vxt_scene_create(NULL, &s) != VXT_OK) abort();
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_gaussian(s, c1, 0.3, 2.0);
    vxt_scene_add_sphere(s, c2, 0.35, 1.5);
    return s;
}

/* The parameter interval [*t0, *t1] of line o + t d inside box [lo, hi],
 * computed here rather than by the library so that a test's reference
 * integration is independent of it; 0 if the line misses.  d has no zero
 * component where a line could run in a face plane. */
static inline int test_clip(const double lo[3], const double hi[3], const double o[3], const double d[3],
                            double *t0, double *t1) {
    double a = -INFINITY, b = INFINITY;
    for (int k = 0; k < 3; k++) {
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k]) return 0;
            continue;
        }
        double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
        if (ta > tb) {
            double x = ta;
            ta = tb;
            tb = x;
        }
        a = ta > a ? ta : a;
        b = tb < b ? tb : b;
    }
    *t0 = a;
    *t1 = b;
    return b > a;
}

/* The options every test starts from: the defaults with a kind, a grid
 * (cells along the longest edge; angles 0 keeps the default) and a tile edge
 * (0: the baker's). */
static inline void test_options(vxt_bake_options *o, vxt_param p, int cells, int angles, int tile) {
    vxt_bake_options_init(o);
    o->param = p;
    o->cells = cells;
    if (angles) o->angles = angles;
    o->tile_cells = tile;
}

/* Bake a scene with the given options; a failure ends the test program. */
static inline vxt_texture *test_bake_with(const vxt_scene *s, const vxt_bake_options *o) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_bake(&src, o, &t, &d) != VXT_OK) {
        fprintf(stderr, "bake failed: %s\n", d.message);
        abort();
    }
    return t;
}

/* Face-pair tables of a scene at `cells`, with depth profiles and a sketch of
 * `sketch` cells when asked. */
static inline vxt_texture *test_bake_pairs(const vxt_scene *s, int cells, int profiles, int sketch) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_PAIRS;
    o.cells = cells;
    o.profiles = profiles;
    o.sketch_cells = sketch;
    return test_bake_with(s, &o);
}

/* t written and read back with open options oo (NULL: defaults); a failure
 * ends the test program. */
static inline vxt_texture *test_reopen(const vxt_texture *t, const vxt_open_options *oo) {
    void *buf = NULL;
    size_t n = 0;
    vxt_diag d;
    vxt_texture *r = NULL;
    if (vxt_write_memory(t, &buf, &n, &d) != VXT_OK || vxt_open_memory(buf, n, oo, &r, &d) != VXT_OK) {
        fprintf(stderr, "reopen: %s\n", d.message);
        abort();
    }
    free(buf);
    return r;
}

static inline vxt_texture *test_bake_tiled(const vxt_scene *s, int cells, int angles, vxt_param p,
                                           vxt_sample_type ty, int threads, vxt_layout layout, int tile) {
    vxt_bake_options o;
    test_options(&o, p, cells, angles, tile);
    o.type = ty;
    o.threads = threads;
    o.layout = layout;
    return test_bake_with(s, &o);
}

static inline vxt_texture *test_bake_layout(const vxt_scene *s, int cells, int angles, vxt_param p,
                                            vxt_sample_type ty, int threads, vxt_layout layout) {
    return test_bake_tiled(s, cells, angles, p, ty, threads, layout, 4);
}

static inline vxt_texture *test_bake(const vxt_scene *s, int cells, int angles, vxt_param p,
                                     vxt_sample_type ty, int threads) {
    return test_bake_layout(s, cells, angles, p, ty, threads, VXT_LAYOUT_NODES);
}

/* Tent weights of coarse sample c over n_in fine samples (the spec's rule). */
static inline int test_tent(uint32_t n_in, uint32_t n_out, int centres, uint32_t c, uint32_t *idx,
                            double *w) {
    if (n_in == n_out) {
        idx[0] = c;
        w[0] = 1;
        return 1;
    }
    double r = centres ? (double)n_in / n_out : (double)(n_in - 1) / (n_out - 1);
    double x = centres ? (c + 0.5) * r - 0.5 : c * r, sum = 0;
    int m = 0;
    for (long i = 0; i < (long)n_in; i++) {
        double wt = 1 - fabs((double)i - x) / r;
        if (wt <= 0) continue;
        idx[m] = (uint32_t)i;
        w[m++] = wt;
        sum += wt;
    }
    for (int i = 0; i < m; i++)
        w[i] /= sum;
    return m;
}

#ifdef VXT_SOURCE_DIR
/* The Disney cloud, read from ../shared beside the clone, never copied in. */
#define TEST_WDAS VXT_SOURCE_DIR "/../shared/data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr"

/* The Disney cloud at density scale 0.05 (the benchmarks' setting) as a
 * source; NULL, said on stderr and counted as a failure, if unreadable. */
static inline vxt_volume *test_load_wdas(vxt_source *src) {
    vxt_volume_options o;
    vxt_volume_options_init(&o);
    o.scale = 0.05;
    vxt_volume *v = NULL;
    vxt_diag d;
    if (vxt_volume_load_nrrd(TEST_WDAS, &o, &v, &d) != VXT_OK) {
        fprintf(stderr, "%s: %s\n", TEST_WDAS, d.message);
        test_failures++;
        return NULL;
    }
    vxt_source_from_volume(v, src);
    return v;
}
#endif

/* Reading and forging a file's bytes (little-endian fields, format-spec 2). */
static inline uint32_t test_rd32(const unsigned char *p) {
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}
static inline uint64_t test_rd64(const unsigned char *p) {
    return test_rd32(p) | (uint64_t)test_rd32(p + 4) << 32;
}
static inline void test_wr32(unsigned char *p, uint32_t v) {
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}
static inline void test_wr64(unsigned char *p, uint64_t v) {
    test_wr32(p, (uint32_t)v);
    test_wr32(p + 4, (uint32_t)(v >> 32));
}
/* The header's CRC after a change to its fields. */
static inline void test_fix_header_crc(unsigned char *b) {
    test_wr32(b + 12 + 60, (uint32_t)crc32(0, b, 12 + 60));
}
/* Offset of the block with this fourcc (its 16-byte head), or 0. */
/* Lit hits of a and b on 400 view rays: the same radiance, flags and tau, bit for bit. */
static inline void test_same_lit_hits(const vxt_texture *a, const vxt_texture *b) {
    uint64_t rng = 9;
    vxt_info ia = {.struct_size = sizeof ia};
    vxt_texture_info(a, &ia);
    int diff = 0;
    for (int i = 0; i < 400; i++) {
        double org[3], dir[3];
        vxt_random_view_ray(&rng, ia.box_min, ia.box_max, org, dir);
        vxt_hit ha = {.struct_size = sizeof ha}, hb = {.struct_size = sizeof hb};
        vxt_trace(a, org, dir, &ha);
        vxt_trace(b, org, dir, &hb);
        /* a resident lit hit reuses the chord's weights and prefetches (prefetch_lit); a
         * lazy or streamed one reads through the accessor: the same bits either way */
        diff += memcmp(ha.radiance, hb.radiance, sizeof ha.radiance) != 0 || ha.flags != hb.flags ||
                memcmp(&ha.tau, &hb.tau, sizeof ha.tau) != 0;
    }
    CHECK(diff == 0);
}

/* The n bytes of t's file read whole, lazily and as a stream: each answers lit
 * hits as t does, bit for bit. */
static inline void test_lit_reads_match(const vxt_texture *t, const void *mem, size_t n) {
    vxt_texture *r = NULL;
    CHECK_RC(vxt_open_memory(mem, n, NULL, &r, NULL), VXT_OK);
    if (r) test_same_lit_hits(t, r);
    vxt_texture_free(r);
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.lazy = 1;
    r = NULL;
    CHECK_RC(vxt_open_memory(mem, n, &oo, &r, NULL), VXT_OK);
    if (r) test_same_lit_hits(t, r);
    vxt_texture_free(r);
    vxt_stream *st = NULL;
    CHECK_RC(vxt_stream_create(NULL, &st, NULL), VXT_OK);
    CHECK_RC(vxt_stream_feed(st, mem, n, NULL), VXT_OK);
    test_same_lit_hits(t, vxt_stream_texture(st));
    vxt_stream_free(st);
}

/* Open n bytes from memory: refused with `want`, the message holding needle. */
static inline void test_expect_open(const unsigned char *b, size_t n, vxt_result want, const char *needle) {
    vxt_texture *t = NULL;
    vxt_diag d;
    vxt_result r = vxt_open_memory(b, n, NULL, &t, &d);
    CHECK_RC(r, want);
    if (r != VXT_OK && !strstr(d.message, needle)) {
        fprintf(stderr, "expected '%s' in: %s\n", needle, d.message);
        test_failures++;
    }
    vxt_texture_free(t);
}

static inline size_t test_find_block(const unsigned char *b, const char *type) {
    size_t at = (size_t)test_rd64(b + 12 + 24), end = (size_t)test_rd64(b + 12 + 40);
    while (at + 20 <= end) {
        if (!memcmp(b + at, type, 4)) return at;
        at += 16 + (size_t)test_rd64(b + at + 8) + 4;
    }
    return 0;
}
/* The CRC of the block at `at` after a change to its payload. */
static inline void test_fix_block_crc(unsigned char *b, size_t at) {
    size_t len = (size_t)test_rd64(b + at + 8);
    test_wr32(b + at + 16 + len, (uint32_t)crc32(0, b + at, (uInt)(16 + len)));
}

#endif
