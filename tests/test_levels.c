/* Levels of detail: the halving rule, the prefilter (checked against a direct
 * 4D sum), level-blended traces, footprint level selection, and that footprint
 * lookups alias less than point lookups on a distant view. */
#include "testutil.h"

/* Every sample of level l against -log of the tent-weighted mean transmittance of level l-1. */
static double prefilter_error(const vxt_texture *t, int l, int centres, uint64_t *rng, int samples) {
    vxt_level_info P = {.struct_size = sizeof P}, L = {.struct_size = sizeof L};
    vxt_texture_level(t, l - 1, &P);
    vxt_texture_level(t, l, &L);
    double worst = 0;
    for (int s = 0; s < samples; s++) {
        int f = (int)(test_uniform(rng) * 6);
        uint32_t j = (uint32_t)(test_uniform(rng) * L.grid[f][0]),
                 k = (uint32_t)(test_uniform(rng) * L.grid[f][1]);
        uint32_t a = (uint32_t)(test_uniform(rng) * L.angles[0]),
                 b = (uint32_t)(test_uniform(rng) * L.angles[1]);
        uint32_t ij[64], ik[64], ia[64], ib[64];
        double wj[64], wk[64], wa[64], wb[64];
        int nj = test_tent(P.grid[f][0], L.grid[f][0], centres, j, ij, wj);
        int nk = test_tent(P.grid[f][1], L.grid[f][1], centres, k, ik, wk);
        int na = test_tent(P.angles[0], L.angles[0], 0, a, ia, wa);
        int nb = test_tent(P.angles[1], L.angles[1], 0, b, ib, wb);
        double T = 0;
        for (int q = 0; q < nk; q++)
            for (int p = 0; p < nj; p++)
                for (int y = 0; y < nb; y++)
                    for (int x = 0; x < na; x++)
                        T += wk[q] * wj[p] * wb[y] * wa[x] *
                             exp(-(double)vxt_sample_at(t, l - 1, f, ij[p], ik[q], ia[x], ib[y]));
        double want = -log(T), got = vxt_sample_at(t, l, f, j, k, a, b);
        double e = fabs(got - want) / (1 + want);
        if (e > worst) worst = e;
    }
    return worst;
}

static vxt_texture *bake(const vxt_scene *s, int cells, int angles, vxt_layout layout, int levels) {
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_HEMIOCT; /* per-face tables */
    o.cells = cells;
    o.angles = angles;
    o.layout = layout;
    o.levels = levels;
    o.tile_cells = 8;
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_bake(&src, &o, &t, &d) != VXT_OK) {
        fprintf(stderr, "bake: %s\n", d.message);
        abort();
    }
    return t;
}

/* RMS error of a w x w view from distance `dist` on -z against a 4x4-supersampled
 * exact render; footprint lookups or level-0 point lookups. */
static double view_rms(const vxt_texture *t, const vxt_scene *s, double dist, int w, int footprint) {
    double eye[3] = {0.5, 0.5, -dist}, tanh = tan(15 * M_PI / 180), se = 0;
    for (int y = 0; y < w; y++)
        for (int x = 0; x < w; x++) {
            double ref = 0, d[3];
            for (int q = 0; q < 16; q++) {
                double sx = (2 * (x + (q % 4 + 0.5) / 4) / w - 1) * tanh,
                       sy = (2 * (y + (q / 4 + 0.5) / 4) / w - 1) * tanh;
                double dd[3] = {sx, sy, 1}, l = sqrt(sx * sx + sy * sy + 1);
                for (int i = 0; i < 3; i++)
                    dd[i] /= l;
                ref += exp(-vxt_scene_integrate(s, eye, dd, 0, INFINITY)) / 16;
            }
            double sx = (2 * (x + 0.5) / w - 1) * tanh, sy = (2 * (y + 0.5) / w - 1) * tanh;
            d[0] = sx;
            d[1] = sy;
            d[2] = 1;
            double tau = footprint ? vxt_trace_footprint(t, eye, d, 0, 2 * tanh / w, NULL)
                                   : vxt_trace(t, eye, d, NULL);
            se += (exp(-tau) - ref) * (exp(-tau) - ref);
        }
    return sqrt(se / (w * w));
}

/* The halving rule, the default count, the prefilter, traces by level (t: the
 * demo cloud at 32 cells, 33 x 33 directions, default levels). */
static void test_pyramid(const vxt_texture *t) {
    uint64_t rng = 7;
    /* the halving rule and the default count */
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.level_count == 5);
    uint32_t want_n[5] = {33, 17, 9, 5, 3};
    uint64_t total = 0;
    for (int l = 0; l < 5; l++) {
        vxt_level_info li = {.struct_size = sizeof li};
        CHECK(vxt_texture_level(t, l, &li) == VXT_OK);
        CHECK(li.angles[0] == want_n[l] && li.angles[1] == want_n[l]);
        CHECK(li.grid[0][0] == want_n[l] && li.grid[4][1] == want_n[l]);
        total += li.value_count;
    }
    CHECK(total == in.all_levels_value_count && in.value_count == 6ull * 33 * 33 * 33 * 33);
    vxt_level_info none = {.struct_size = sizeof none};
    CHECK(vxt_texture_level(t, 5, &none) == VXT_ERR_INVALID_ARG &&
          vxt_texture_level(t, -1, &none) == VXT_ERR_INVALID_ARG);
    /* the pyramid costs about 1/15 of the finest level */
    CHECK(in.all_levels_value_count < in.value_count * 1.08);
    for (int l = 1; l < 5; l++)
        CHECK(prefilter_error(t, l, 0, &rng, 300) < 2e-6);

    /* traces: level 0 is vxt_trace; fractional levels blend transmittance */
    int mism = 0;
    for (int i = 0; i < 2000; i++) {
        double o[3], d[3];
        vxt_random_line(&rng, in.box_min, in.box_max, o, d);
        vxt_hit h0 = {.struct_size = sizeof h0}, h1 = {.struct_size = sizeof h1},
                hh = {.struct_size = sizeof hh}, hf = {.struct_size = sizeof hf};
        double t0 = vxt_trace(t, o, d, &h0), tl0 = vxt_trace_level(t, o, d, 0, NULL);
        double t1 = vxt_trace_level(t, o, d, 1, &h1), th = vxt_trace_level(t, o, d, 1.25, &hh);
        double t2 = vxt_trace_level(t, o, d, 2, NULL);
        double tf = vxt_trace_footprint(t, o, d, 0, 0, &hf);
        if (t0 != tl0 || t0 != tf || h0.level != 0 || h1.level != 1) mism++;
        if (fabs(th + log(0.75 * exp(-t1) + 0.25 * exp(-t2))) > 1e-6 * (1 + th) || hh.level != 1.25) mism++;
        if (vxt_trace_level(t, o, d, 99, NULL) != vxt_trace_level(t, o, d, 4, NULL)) mism++;
        /* continuous in the level: no pop at integer levels */
        if (fabs(vxt_trace_level(t, o, d, 1 - 1e-7, NULL) - t1) > 1e-5 * (1 + t1)) mism++;
    }
    CHECK(mism == 0);
}

static void test_footprint(vxt_texture *t) {
    /* footprint selection: a cone normal to face 4, as wide as 4 level-0 steps at
     * the entry, reads level log2(4) - 1 = 1; wider reads coarser, up to the top */
    double o[3] = {0.4, 0.45, -1}, d[3] = {0, 0, 1};
    vxt_hit h = {.struct_size = sizeof h};
    vxt_trace_footprint(t, o, d, 4.0 / 32, 0, &h);
    CHECK_NEAR(h.level, 1, 1e-9);
    CHECK(h.face == 4);
    vxt_trace_footprint(t, o, d, 0, 4.0 / 32, &h); /* spread 4/32 per unit, 1 unit to the face */
    CHECK_NEAR(h.level, 1, 1e-9);
    double last = 0;
    int monotone = 1;
    for (double wdt = 0.01; wdt < 10; wdt *= 1.3) {
        vxt_trace_footprint(t, o, d, wdt, 0, &h);
        if (h.level < last) monotone = 0;
        last = h.level;
    }
    CHECK(monotone && last == 4);
    vxt_trace_footprint(t, o, d, 1.0 / 32, 0, &h); /* finer than two steps: level 0 */
    CHECK(h.level == 0);
    /* a transform that scales the box 10x: world widths are 10x object widths */
    double m[12] = {10, 0, 0, 0, 0, 10, 0, 0, 0, 0, 10, 0};
    vxt_texture_set_transform(t, m);
    double ow[3] = {4, 4.5, -10};
    vxt_trace_footprint(t, ow, d, 40.0 / 32, 0, &h);
    CHECK_NEAR(h.level, 1, 1e-9);
}

static void test_centres_layout(const vxt_scene *s) {
    /* centres layout: J halves rounding up; the prefilter uses centre positions */
    uint64_t rng = 11;
    vxt_texture *t = bake(s, 12, 9, VXT_LAYOUT_CENTRES, 3);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.level_count == 3);
    vxt_level_info l1 = {.struct_size = sizeof l1}, l2 = {.struct_size = sizeof l2};
    vxt_texture_level(t, 1, &l1);
    vxt_texture_level(t, 2, &l2);
    CHECK(l1.grid[0][0] == 6 && l2.grid[0][0] == 3 && l1.angles[0] == 5 && l2.angles[0] == 3);
    CHECK(prefilter_error(t, 1, 1, &rng, 200) < 2e-6 && prefilter_error(t, 2, 1, &rng, 200) < 2e-6);
    /* rebuilding: one level, then the default again */
    CHECK_RC(vxt_texture_build_levels(t, 1, NULL), VXT_OK);
    vxt_texture_info(t, &in);
    CHECK(in.level_count == 1 && in.all_levels_value_count == in.value_count);
    CHECK_RC(vxt_texture_build_levels(t, 17, NULL), VXT_ERR_INVALID_ARG);
    vxt_texture_info(t, &in);
    CHECK(in.level_count == 1);
    vxt_texture_free(t);
}

static void test_empty_medium(void) {
    /* an empty medium stays empty at every level */
    vxt_scene *empty;
    vxt_scene_create(NULL, &empty);
    double lo[3] = {0, 0, 0}, hi[3] = {1, 2, 1};
    vxt_scene_set_box(empty, lo, hi);
    vxt_texture *t = bake(empty, 8, 9, VXT_LAYOUT_NODES, 0);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    int nonzero = 0;
    for (int l = 0; l < in.level_count; l++) {
        vxt_level_info li = {.struct_size = sizeof li};
        vxt_texture_level(t, l, &li);
        for (uint32_t a = 0; a < li.angles[0]; a++)
            nonzero += vxt_sample_at(t, l, 2, li.grid[2][0] - 1, 0, a, a) != 0;
    }
    CHECK(in.level_count >= 2 && nonzero == 0);
    vxt_texture_free(t);
    vxt_scene_free(empty);
}

static void test_distant_view(const vxt_scene *s) {
    /* a distant view: footprint lookups are closer to the supersampled image than
     * point lookups at the finest level (which alias) */
    vxt_texture *t = bake(s, 32, 17, VXT_LAYOUT_NODES, 0);
    for (int di = 0; di < 2; di++) {
        double dist = di ? 48 : 24;
        double point = view_rms(t, s, dist, 32, 0), fp = view_rms(t, s, dist, 32, 1);
        printf("view from %g: RMS |dT| point %.3g, footprint %.3g\n", dist, point, fp);
        CHECK(fp < point);
    }
    vxt_texture_free(t);
}

int main(int argc, char **argv) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = bake(s, 32, 33, VXT_LAYOUT_NODES, 0);
    TEST_CASE("pyramid", test_pyramid(t));
    TEST_CASE("footprint", test_footprint(t)); /* sets a transform: after the pyramid */
    vxt_texture_free(t);
    TEST_CASE("centres_layout", test_centres_layout(s));
    TEST_CASE("empty_medium", test_empty_medium());
    TEST_CASE("distant_view", test_distant_view(s));
    vxt_scene_free(s);
    return test_report("test_levels");
}
