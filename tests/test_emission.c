/* Emission tables (format-spec 16.4): the light a second source emits, one
 * lookup a ray, against closed forms (emission alone in half of a uniform box,
 * both directions of a line), against the exact lit reference with emission
 * (vxt_source_lit), and the file: whole = lazy = streamed bit for bit, coded
 * within its budget, forged fields and bad options refused naming them. */
#include "testutil.h"

#include "radiance.h"

#include <zlib.h>

/* Emission e0 in the box's lower half z < 0.5 of [0, 1]^3, integrated exactly. */
static const double E0 = 2.5;
static double half_density(void *u, const double p[3]) {
    (void)u;
    return p[0] >= 0 && p[0] <= 1 && p[1] >= 0 && p[1] <= 1 && p[2] >= 0 && p[2] < 0.5 ? E0 : 0;
}
static double half_integrate(void *u, const double o[3], const double d[3], double t0, double t1) {
    (void)u;
    double a = t0, b = t1; /* clip to the slab and the box along each axis */
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 0.5};
    for (int i = 0; i < 3; i++) {
        if (d[i] == 0) {
            if (o[i] < lo[i] || o[i] > hi[i]) return 0;
            continue;
        }
        double s0 = (lo[i] - o[i]) / d[i], s1 = (hi[i] - o[i]) / d[i];
        a = fmax(a, fmin(s0, s1));
        b = fmin(b, fmax(s0, s1));
    }
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    return b > a ? E0 * (b - a) * len : 0;
}
static vxt_source half_source(void) {
    vxt_source e = {.struct_size = sizeof e};
    e.box_max[0] = e.box_max[1] = 1, e.box_max[2] = 0.5;
    e.density = half_density;
    e.integrate = half_integrate;
    return e;
}

static vxt_bake_options emit_options(int cells, const vxt_source *e, double scale) {
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_PAIRS, cells, 0, 0);
    o.levels = 1;
    o.radiance = 1;
    o.light_dir[2] = 1;
    o.emission = e;
    o.emission_scale = scale;
    o.emission_name = "half";
    return o;
}

/* Uniform sigma over the box, albedo 0 (emission alone): looking up the z
 * axis from below, the lower half's light reaching the eye is
 * s e0 (1 - e^-sigma/2) / sigma; looking down, e^-sigma/2 times that. */
static void test_closed_form(void) {
    const double sigma = 1.4, scale = 0.8;
    vxt_scene *s = NULL;
    vxt_scene_create(NULL, &s);
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_sphere(s, c, 2, sigma);
    vxt_source e = half_source();
    vxt_bake_options o = emit_options(8, &e, scale);
    for (int k = 0; k < 3; k++)
        o.albedo[k] = 0;
    vxt_texture *t = test_bake_with(s, &o);
    double up_o[3] = {0.5, 0.5, -1}, up_d[3] = {0, 0, 1}, dn_o[3] = {0.5, 0.5, 2}, dn_d[3] = {0, 0, -1};
    double want_up = scale * E0 * -expm1(-sigma / 2) / sigma, want_dn = exp(-sigma / 2) * want_up;
    vxt_hit h = {.struct_size = sizeof h}, hd = {.struct_size = sizeof hd};
    vxt_trace(t, up_o, up_d, &h);
    vxt_trace(t, dn_o, dn_d, &hd);
    CHECK((h.flags & VXT_HIT_RADIANCE) && (hd.flags & VXT_HIT_RADIANCE));
    for (int k = 0; k < 3; k++) {
        CHECK_NEAR(h.radiance[k], want_up, 1e-4 * want_up);
        CHECK_NEAR(hd.radiance[k], want_dn, 1e-4 * want_dn);
    }
    fprintf(stderr, "emission alone: up %.6f (exact %.6f), down %.6f (exact %.6f)\n", h.radiance[0], want_up,
            hd.radiance[0], want_dn);
    /* the reference agrees with the closed forms */
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_lighting L;
    vxt_lighting_init(&L);
    CHECK(L.emission == NULL && L.emission_scale == 1);
    for (int k = 0; k < 3; k++)
        L.albedo[k] = 0;
    L.emission = &e;
    L.emission_scale = scale;
    double rgb[3];
    vxt_source_lit(&src, &L, up_o, up_d, 0, INFINITY, 64, rgb);
    CHECK_NEAR(rgb[1], want_up, 1e-9 * want_up);
    vxt_source_lit(&src, &L, dn_o, dn_d, 0, INFINITY, 64, rgb);
    CHECK_NEAR(rgb[2], want_dn, 1e-9 * want_dn);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* The demo cloud lit from (0.3, 0.9, 0.3) and glowing: its own density
 * (src, which must outlive the bake) scaled by 0.3 as emission. */
static vxt_bake_options glow_options(int cells, const vxt_source *src) {
    vxt_bake_options o = emit_options(cells, src, 0.3);
    o.light_dir[0] = 0.3, o.light_dir[1] = 0.9, o.light_dir[2] = 0.3;
    return o;
}

/* Within the tables' interpolation of the exact reference on view rays, and
 * each channel at least the emission-free file's (emission only adds). */
static void test_against_reference(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o = glow_options(10, &src);
    vxt_texture *t = test_bake_with(s, &o);
    o.emission = NULL;
    vxt_texture *plain = test_bake_with(s, &o);
    vxt_lighting L;
    vxt_lighting_init(&L);
    memcpy(L.dir, o.light_dir, sizeof L.dir);
    L.emission = &src;
    L.emission_scale = 0.3;
    uint64_t rng = 5;
    int n = 0, over = 0, less = 0;
    double sum = 0, glow = 0;
    for (int i = 0; i < 500; i++) {
        double org[3], dir[3], rgb[3];
        vxt_random_view_ray(&rng, src.box_min, src.box_max, org, dir);
        vxt_hit h = {.struct_size = sizeof h}, hp = {.struct_size = sizeof hp};
        vxt_trace(t, org, dir, &h);
        vxt_trace(plain, org, dir, &hp);
        if (h.flags & VXT_HIT_MISS) continue;
        CHECK(h.flags & VXT_HIT_RADIANCE);
        vxt_source_lit(&src, &L, org, dir, 0, INFINITY, 128, rgb);
        double e = fabs(h.radiance[0] - rgb[0]);
        sum += e;
        over += e > 0.02;
        less += h.radiance[1] < hp.radiance[1];
        glow += h.radiance[1] - hp.radiance[1];
        n++;
    }
    CHECK(n > 250);
    CHECK(over <= n / 100);
    CHECK(sum / n < 3e-3);
    CHECK(less == 0);
    CHECK(glow / n > 0.01); /* the emission is there, not a rounding */
    fprintf(stderr, "lit + emission vs reference, %d view rays: mean |dL| %.2e, mean emitted %.3f\n", n,
            sum / n, glow / n);
    vxt_texture_free(plain);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Written and read back whole, lazily and as a stream: the same bits, what
 * was baked recorded; under a budget, within it. */
static void test_round_trip(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o = glow_options(4, &src);
    vxt_texture *t = test_bake_with(s, &o);
    void *mem = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    vxt_texture *r = NULL;
    CHECK_RC(vxt_open_memory(mem, n, NULL, &r, NULL), VXT_OK);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(r, &in);
    CHECK(in.emission == 1 && in.emission_scale == 0.3 && !strcmp(in.emission_name, "half") &&
          in.format_minor == 9); /* flat: encoding 3, a 1.9 file */
    vxt_texture_free(r);
    test_lit_reads_match(t, mem, n);
    free(mem);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Under a table budget E the emission is coded (encoding 2) within E / 8 a
 * line; a lookup's weights add to at most 1.25^4. */
static void test_coded(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o = emit_options(6, &src, 0.3);
    for (int k = 0; k < 3; k++)
        o.albedo[k] = 0;
    o.max_error = 0.02;
    vxt_texture *t = test_bake_with(s, &o);
    void *mem = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    size_t at = test_find_block(mem, "emis");
    CHECK(at > 0 && test_rd32((unsigned char *)mem + at + 16 + 4) == 2);
    vxt_texture *r = NULL;
    CHECK_RC(vxt_open_memory(mem, n, NULL, &r, NULL), VXT_OK);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(r, &in);
    uint64_t rng = 6;
    double worst = 0;
    for (int i = 0; i < 300; i++) {
        double org[3], dir[3];
        vxt_random_view_ray(&rng, in.box_min, in.box_max, org, dir);
        vxt_hit ha = {.struct_size = sizeof ha}, hb = {.struct_size = sizeof hb};
        vxt_trace(t, org, dir, &ha);
        vxt_trace(r, org, dir, &hb);
        worst = fmax(worst, fabs(ha.radiance[0] - hb.radiance[0]));
    }
    CHECK(worst > 0 && worst <= 2.45 * 0.02 / 8);
    fprintf(stderr, "coded emission: largest |dL| against the baked tables %.2e (budget %.2e)\n", worst,
            0.02 / 8);
    free(mem);
    vxt_texture_free(r);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* A lit batch answers each ray's tau and radiance as vxt_trace's hit, bit
 * for bit: sorted (2 000 rays over 1.7 MB of tables), unsorted (100 rays),
 * with and without emission; view rays, misses and rays from inside. */
static void test_batch(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    for (int mode = 0; mode < 3; mode++) {
        /* 0 lit, 1 glowing (sorted), 2 glowing quadrilinear: unsorted, each block's rows
         * prefetched (its 1.7 MB of tables past what a core's cache keeps) */
        vxt_bake_options o = glow_options(12, &src);
        if (!mode) o.emission = NULL;
        if (mode == 2) o.interp = VXT_INTERP_BILINEAR;
        vxt_texture *t = test_bake_with(s, &o);
        CHECK((vxt_batch_scratch_size(t, 2000) > 0) == (mode < 2)); /* the sorted path */
        enum { N = 2000 };
        double *org = malloc(6 * N * sizeof *org), *dir = org + 3 * N, tau[N],
               *rgb = malloc(3 * N * sizeof *rgb);
        uint64_t rng = 21;
        for (int i = 0; i < N; i++) {
            vxt_random_view_ray(&rng, src.box_min, src.box_max, org + 3 * i, dir + 3 * i);
            if (i % 7 == 0) /* from inside the box */
                for (int k = 0; k < 3; k++)
                    org[3 * i + k] = 0.3 + 0.4 * vxt_random_uniform(&rng);
            if (i % 11 == 0) /* along the light from inside: the light volume answers */
                org[3 * i] = 0.5, org[3 * i + 1] = 0.5, org[3 * i + 2] = 0.5, dir[3 * i] = 0.3,
                        dir[3 * i + 1] = 0.9, dir[3 * i + 2] = 0.3;
            if (i % 13 == 0) dir[3 * i] = -dir[3 * i], dir[3 * i + 1] = -dir[3 * i + 1]; /* mostly misses */
        }
        for (int sorted = 1; sorted >= 0; sorted--) {
            size_t n = sorted ? N : 100;
            vxt_trace_batch_lit(t, n, org, dir, tau, rgb);
            /* the caller's scratch gives the same answers, and so does too little of it (unsorted) */
            size_t ss = vxt_batch_scratch_size(t, n);
            CHECK(sorted && mode < 2 ? ss > 0 : ss == 0);
            void *scr = malloc(ss + 1);
            double *tau2 = malloc(n * sizeof *tau2), *rgb2 = malloc(3 * n * sizeof *rgb2);
            for (int small = 0; small < 2; small++) {
                vxt_trace_batch_lit_scratch(t, n, org, dir, tau2, rgb2, scr, small ? 64 : ss);
                CHECK(!memcmp(tau2, tau, n * sizeof *tau) && !memcmp(rgb2, rgb, 3 * n * sizeof *rgb));
            }
            free(scr), free(tau2), free(rgb2);
            int diff = 0, lit = 0;
            for (size_t i = 0; i < n; i++) {
                vxt_hit h = {.struct_size = sizeof h};
                double one = vxt_trace(t, org + 3 * i, dir + 3 * i, &h);
                diff += memcmp(&one, &tau[i], sizeof one) != 0 ||
                        memcmp(h.radiance, rgb + 3 * i, 3 * sizeof *rgb);
                lit += (h.flags & VXT_HIT_RADIANCE) != 0;
            }
            CHECK(diff == 0);
            CHECK(lit > (int)n / 3 && lit < (int)n);
        }
        free(org);
        free(rgb);
        vxt_texture_free(t);
    }
    vxt_scene_free(s);
}

/* Forged emis fields and a feature bit that disagrees: refused, naming them. */
static void test_forged(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o = glow_options(2, &src);
    vxt_texture *t = test_bake_with(s, &o);
    void *mem = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    unsigned char *b = malloc(n);
    size_t at = test_find_block(mem, "emis");
    CHECK(at > 0);
    double nan = NAN, one = 1;
    uint64_t nanb, oneb;
    memcpy(&nanb, &nan, 8);
    memcpy(&oneb, &one, 8);
    static const struct {
        size_t off, width;
        int what; /* 0: v, 1: NaN, 2: 1.0 */
        uint32_t v;
        const char *needle;
    } forge[] = {{0, 4, 0, 3, "emis.version"},   {4, 4, 0, 4, "emis.encoding"},
                 {8, 8, 1, 0, "emis.scale"},     {16, 8, 2, 0, "emis.budget"},
                 {24, 8, 0, 8, "emis.raw_size"}, {32, 4, 0, 64, "emis.name_length"},
                 {36, 4, 0, 1, "reserved"},      {40, 1, 0, 0, "NUL"}};
    for (size_t i = 0; i < sizeof forge / sizeof *forge; i++) {
        memcpy(b, mem, n);
        unsigned char *p = b + at + 16 + forge[i].off;
        if (forge[i].width == 8)
            test_wr64(p, forge[i].what == 1 ? nanb : forge[i].what == 2 ? oneb : forge[i].v);
        else if (forge[i].width == 4)
            test_wr32(p, forge[i].v);
        else
            p[0] = (unsigned char)forge[i].v;
        test_fix_block_crc(b, at);
        test_expect_open(b, n, forge[i].off < 8 ? VXT_ERR_UNSUPPORTED : VXT_ERR_CORRUPT, forge[i].needle);
    }
    memcpy(b, mem, n);
    b[12 + 16] &= (unsigned char)~32u; /* optional feature bit 5 */
    test_fix_header_crc(b);
    test_expect_open(b, n, VXT_ERR_CORRUPT, "bit 5 (emission tables)");
    for (size_t cut = at; cut < n; cut += (n - at) / 5 + 1)
        test_expect_open(mem, cut, VXT_ERR_TRUNCATED, "");
    free(mem);
    free(b);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Coloured emission (version 2 of the block): each channel the white bake's
 * emission times its colour, exactly (albedo 0: emission alone), in the
 * reference too; written, read whole, lazily and streamed alike; a white
 * bake keeps version 1; a forged colour refused by name. */
static void test_colored(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o = emit_options(4, &src, 0.3);
    for (int k = 0; k < 3; k++)
        o.albedo[k] = 0;
    vxt_texture *white = test_bake_with(s, &o);
    const double fire[3] = {1, 0.6, 0.2};
    memcpy(o.emission_color, fire, sizeof fire);
    vxt_texture *t = test_bake_with(s, &o);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.emission_color[1] == 0.6 && in.emission_color[2] == 0.2);
    uint64_t rng = 3;
    int lit = 0;
    for (int i = 0; i < 300; i++) {
        double org[3], dir[3];
        vxt_random_view_ray(&rng, in.box_min, in.box_max, org, dir);
        vxt_hit hw = {.struct_size = sizeof hw}, hc = {.struct_size = sizeof hc};
        vxt_trace(white, org, dir, &hw);
        vxt_trace(t, org, dir, &hc);
        for (int c = 0; c < 3; c++)
            CHECK(hc.radiance[c] == fire[c] * hw.radiance[0] && hw.radiance[c] == hw.radiance[0]);
        lit += hw.radiance[0] > 0.01;
    }
    CHECK(lit > 100);
    vxt_lighting L;
    vxt_lighting_init(&L);
    CHECK(L.emission_color[0] == 1 && L.emission_color[2] == 1);
    for (int k = 0; k < 3; k++)
        L.albedo[k] = 0;
    L.emission = &src;
    L.emission_scale = 0.3;
    double o0[3] = {0.5, 0.5, -1}, d0[3] = {0, 0.1, 1}, w[3], col[3];
    vxt_source_lit(&src, &L, o0, d0, 0, INFINITY, 64, w);
    memcpy(L.emission_color, fire, sizeof fire);
    vxt_source_lit(&src, &L, o0, d0, 0, INFINITY, 64, col);
    CHECK(w[0] > 0.01 && col[2] == 0.2 * w[2] && col[1] == 0.6 * w[1]);
    void *mem = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    size_t at = test_find_block(mem, "emis");
    CHECK(at > 0 && ((unsigned char *)mem)[at + 16] == 2);
    test_lit_reads_match(t, mem, n);
    unsigned char *b = malloc(n);
    memcpy(b, mem, n);
    double nan = NAN;
    uint64_t nanb;
    memcpy(&nanb, &nan, 8);
    test_wr64(b + at + 16 + 48, nanb); /* colour[1] */
    test_fix_block_crc(b, at);
    test_expect_open(b, n, VXT_ERR_CORRUPT, "emis.color[1]");
    free(b);
    free(mem);
    CHECK_RC(vxt_write_memory(white, &mem, &n, NULL), VXT_OK);
    at = test_find_block(mem, "emis");
    CHECK(at > 0 && ((unsigned char *)mem)[at + 16] == 1);
    free(mem);
    o.emission_color[1] = -1;
    vxt_texture *bad = NULL;
    vxt_diag d;
    CHECK_RC(vxt_bake(&src, &o, &bad, &d), VXT_ERR_INVALID_ARG);
    CHECK(bad == NULL && strstr(d.message, "emission_color[1]"));
    vxt_texture_free(t);
    vxt_texture_free(white);
    vxt_scene_free(s);
}

/* Encoding 3's step a run: each value within half a step of what was baked,
 * the step a power of two at most 2^-15 of the run's largest, quantizing
 * twice the same bits as once (so parts merge into a whole bake's codes). */
static void test_codes_quantize(void) {
    uint64_t seed = 7;
    for (int run = 0; run < 200; run++) {
        float v[64], q[64];
        double top = ldexp(1, run % 120 - 70), m = 0;
        for (int i = 0; i < 64; i++) {
            v[i] = (float)(top * test_uniform(&seed) * (i % 7 ? 1 : 0));
            m = v[i] > m ? v[i] : m;
        }
        memcpy(q, v, sizeof q);
        vxt__emission_quantize(q, 64);
        for (int i = 0; i < 64; i++)
            CHECK(fabs((double)q[i] - v[i]) <= m * 0x1p-16 + 0x1p-126);
        float again[64];
        memcpy(again, q, sizeof q);
        vxt__emission_quantize(again, 64);
        CHECK(!memcmp(again, q, sizeof q));
    }
    float z[3] = {0, 0, 0}, big[2] = {1e30f, 3e29f};
    vxt__emission_quantize(z, 3);
    CHECK(z[0] == 0 && z[2] == 0);
    vxt__emission_quantize(big, 2); /* past 65535 x 2^83: the largest code */
    CHECK(big[0] == ldexpf(65535, 83) && fabs(big[1] - 3e29) <= 3e29 * 0x1p-15);
}

/* A values stream of encoding 3 deflated from raw, parsed into t's tables. */
static vxt_result parse_raw(vxt_texture *t, const unsigned char *raw, size_t n, vxt_diag *d) {
    uLongf zn = compressBound(n);
    unsigned char *z = malloc(zn);
    CHECK(compress(z, &zn, raw, n) == Z_OK);
    vxt_result r = vxt__emission_parse_codes(t, z, zn, d);
    free(z);
    return r;
}

/* Steps outside 2^-126 .. 2^83 and streams of the wrong size refused, naming
 * the run; codes decode as code x step. */
static void test_codes_forged(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o = glow_options(2, &src);
    vxt_texture *t = test_bake_with(s, &o);
    size_t n = (size_t)vxt__emission_codes_size(t);
    unsigned char *raw = calloc(n, 1);
    vxt_diag d;
    raw[0] = (unsigned char)(signed char)-3;                    /* face 0, near end, run 0: step 1/8 */
    raw[(size_t)t->lv[0].grid[0][0] * t->lv[0].grid[0][1]] = 5; /* its first code */
    CHECK_RC(parse_raw(t, raw, n, &d), VXT_OK);
    CHECK(t->rad->e[0][0][0] == 0.625f && t->rad->e[0][0][1] == 0.625f); /* deltas: the next repeats it */
    static const signed char bad[] = {84, -127};
    for (int i = 0; i < 2; i++) {
        raw[1] = (unsigned char)bad[i];
        CHECK_RC(parse_raw(t, raw, n, &d), VXT_ERR_CORRUPT);
        CHECK(strstr(d.message, "face 0 near run 1 has step"));
    }
    raw[1] = 0;
    CHECK_RC(parse_raw(t, raw, n - 1, &d), VXT_ERR_INFLATE); /* one byte short */
    free(raw);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Options that cannot make emission tables, refused before any work. */
static void test_refused(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src, none = {.struct_size = sizeof none};
    vxt_source_from_scene(s, &src);
    for (int what = 0; what < 4; what++) {
        vxt_bake_options o = emit_options(2, &src, 1);
        const char *needle = "needs radiance";
        if (what == 0) o.radiance = 0;
        if (what == 1) o.emission_scale = 0, needle = "emission_scale";
        if (what == 2) o.emission = &none, needle = "no density callback";
        if (what == 3)
            o.emission_name = "a name of more than sixty-three bytes, which the block does not hold at all",
            needle = "emission_name";
        vxt_texture *t = NULL;
        vxt_diag d;
        CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
        CHECK(t == NULL && strstr(d.message, needle));
    }
    /* a lit file without emission has none to export; a glowing one exports as many bytes as its radiance */
    vxt_bake_options o = emit_options(2, &src, 1);
    o.emission = NULL;
    vxt_texture *t = test_bake_with(s, &o);
    vxt_export_layout lay = {.struct_size = sizeof lay};
    CHECK_RC(vxt_export_layout_of(t, 0, &lay, NULL), VXT_OK);
    size_t need = 2 * vxt_export_size(&lay, VXT_SAMPLE_F32);
    float *buf = malloc(need), *rad = malloc(need);
    vxt_diag d;
    CHECK_RC(vxt_export_emission(t, VXT_SAMPLE_F32, buf, need, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "no emission tables") != NULL);
    vxt_texture_free(t);
    o.emission = &src;
    for (int k = 0; k < 3; k++)
        o.albedo[k] = 0; /* the emission alone, so that it is all the picture holds */
    t = test_bake_with(s, &o);
    CHECK_RC(vxt_export_emission(t, VXT_SAMPLE_F32, buf, need - 1, &d), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_export_emission(t, VXT_SAMPLE_F32, buf, need, &d), VXT_OK);
    CHECK_RC(vxt_export_radiance(t, VXT_SAMPLE_F32, rad, need, &d), VXT_OK);
    double esum = 0, rsum = 0;
    for (size_t i = 0; i < need / sizeof *buf; i++)
        esum += buf[i], rsum += rad[i];
    CHECK(esum > 0 && rsum > 0 && esum != rsum); /* its own tables, not the radiance's */
    free(buf);
    free(rad);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    TEST_CASE("closed_form", test_closed_form());
    TEST_CASE("against_reference", test_against_reference());
    TEST_CASE("round_trip", test_round_trip());
    TEST_CASE("forged", test_forged());
    TEST_CASE("coded", test_coded());
    TEST_CASE("batch", test_batch());
    TEST_CASE("refused", test_refused());
    TEST_CASE("colored", test_colored());
    TEST_CASE("codes_quantize", test_codes_quantize());
    TEST_CASE("codes_forged", test_codes_forged());
    return test_report("test_emission");
}
