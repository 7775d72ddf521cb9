/* The baker: stored samples are the exact integrals they claim to be, output
 * does not depend on the thread count, progress and cancel work, tangent
 * samples are right, and user callbacks and allocators are honoured. */
#include "testutil.h"

static double exit_dist(const double lo[3], const double hi[3], const double p[3], const double d[3]) {
    double t = INFINITY;
    for (int a = 0; a < 3; a++) {
        if (d[a] > 1e-300) t = fmin(t, (hi[a] - p[a]) / d[a]);
        if (d[a] < -1e-300) t = fmin(t, (lo[a] - p[a]) / d[a]);
    }
    return t;
}

/* Recompute one sample from the definitions in format-spec/vxt.md. */
static double expected_sample(const vxt_scene *s, const vxt_info *in, int f, uint32_t j, uint32_t k,
                              const double dl[3]) {
    const vxt_face_info *F = &in->faces[f];
    /* nodes: j * E / (J - 1), borders included; centres: (j + 1/2) * E / J */
    double u = in->layout == VXT_LAYOUT_NODES ? j * F->extent[0] / (F->grid[0] - 1)
                                              : (j + 0.5) * F->extent[0] / F->grid[0];
    double v = in->layout == VXT_LAYOUT_NODES ? k * F->extent[1] / (F->grid[1] - 1)
                                              : (k + 0.5) * F->extent[1] / F->grid[1];
    double p[3], d[3];
    for (int i = 0; i < 3; i++) {
        p[i] = F->origin[i] + u * F->S[i] + v * F->Up[i];
        d[i] = dl[0] * F->S[i] + dl[1] * F->Up[i] + dl[2] * F->N[i];
    }
    return vxt_scene_integrate(s, p, d, 0, exit_dist(in->box_min, in->box_max, p, d));
}

static void test_samples_exact(vxt_param p, vxt_layout layout) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake_layout(s, 6, 9, p, VXT_SAMPLE_F32, 2, layout);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    uint32_t g = layout == VXT_LAYOUT_NODES ? 7 : 6; /* 6 cells: 7 nodes or 6 centres */
    CHECK(in.angles[0] == 9 && in.faces[0].grid[0] == g && in.value_count == 6ull * g * g * 81);
    CHECK(in.layout == layout);
    double worst = 0;
    int nonzero = 0;
    for (int f = 0; f < 6; f++)
        for (uint32_t k = 0; k < g; k++)
            for (uint32_t j = 0; j < g; j++)
                for (uint32_t b = 0; b < 9; b++)
                    for (uint32_t a = 0; a < 9; a++) {
                        double dl[3];
                        vxt_sample_direction(t, a, b, dl);
                        double want = expected_sample(s, &in, f, j, k, dl);
                        double got = vxt_sample(t, f, j, k, a, b);
                        double e = fabs(got - want) / (1e-6 + want);
                        worst = e > worst ? e : worst;
                        nonzero += got > 1e-3;
                    }
    printf("param %d layout %d: worst relative sample error %.3g (%d non-zero samples)\n", (int)p,
           (int)layout, worst, nonzero);
    CHECK(worst < 1e-6);
    CHECK(nonzero > 10000);
    CHECK(isnan(vxt_sample(t, 6, 0, 0, 0, 0)));
    CHECK(isnan(vxt_sample(t, 0, g, 0, 0, 0)));
    vxt_texture_free(t);
    vxt_scene_free(s);
}

static void test_deterministic(void) {
    vxt_scene *s = test_cloud_scene();
    void *m1, *m3;
    size_t n1, n3;
    vxt_texture *t1 = test_bake(s, 8, 7, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    vxt_texture *t3 = test_bake(s, 8, 7, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 3);
    CHECK_RC(vxt_write_memory(t1, &m1, &n1, NULL), VXT_OK);
    CHECK_RC(vxt_write_memory(t3, &m3, &n3, NULL), VXT_OK);
    CHECK(n1 == n3 && memcmp(m1, m3, n1) == 0);
    free(m1);
    free(m3);
    vxt_texture_free(t1);
    vxt_texture_free(t3);
    vxt_scene_free(s);
}

typedef struct prog {
    int calls, cancel_after;
    double last;
    int monotone;
} prog;

static int on_progress(void *u, double f) {
    prog *p = u;
    if (f < p->last) p->monotone = 0;
    p->last = f;
    return ++p->calls > p->cancel_after;
}

static void test_progress_and_cancel(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_HEMIOCT, 8, 5, 0); /* per-face tables */
    o.threads = 2;
    prog p = {0, 1 << 30, 0, 1};
    o.progress = on_progress;
    o.progress_user = &p;
    vxt_texture *t = NULL;
    CHECK_RC(vxt_bake(&src, &o, &t, NULL), VXT_OK);
    CHECK(t != NULL);
    CHECK(p.monotone && p.last == 1.0 && p.calls >= 2);
    vxt_texture_free(t);
    prog c = {0, 1, 0, 1};
    o.progress_user = &c;
    vxt_diag d;
    t = (vxt_texture *)&c; /* must be reset to NULL */
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_CANCELLED);
    CHECK(t == NULL);
    CHECK(strstr(d.message, "cancel") != NULL);
    vxt_scene_free(s);
}

static void test_tangent_not_zero(void) {
    /* Uniform medium filling the box: a tangent ray along the face still sees it. */
    vxt_scene *s;
    vxt_scene_create(NULL, &s);
    double lo[3] = {0, 0, 0}, hi[3] = {2, 1, 1}, c[3] = {1, 0.5, 0.5};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_sphere(s, c, 10, 0.25);
    for (int pi = 0; pi < 2; pi++) {
        vxt_texture *t = test_bake(s, 4, 5, (vxt_param)pi, VXT_SAMPLE_F32, 1);
        vxt_info in = {.struct_size = sizeof in};
        vxt_texture_info(t, &in);
        /* face 4 (z = 0): S = +x, Up = +y, 4 x 2 cells of 0.5: 5 x 3 nodes */
        CHECK(in.faces[4].grid[0] == 5 && in.faces[4].grid[1] == 3);
        /* direction sample towards +S on the horizon */
        uint32_t a = pi == 0 ? 4 : 4, b = pi == 0 ? 4 : 2;
        double dl[3];
        vxt_sample_direction(t, a, b, dl);
        CHECK_NEAR(dl[0], 1.0, 1e-12);
        CHECK_NEAR(dl[2], 0.0, 1e-12);
        /* node j = 1 at x = 0.5: 1.5 to the +x side, even on the box edge y = 0 */
        CHECK_NEAR(vxt_sample(t, 4, 1, 0, a, b), 0.25 * 1.5, 1e-6);
        CHECK_NEAR(vxt_sample(t, 4, 1, 1, a, b), 0.25 * 1.5, 1e-6);
        /* straight in along N: the full depth 1 */
        CHECK_NEAR(vxt_sample(t, 4, 1, 0, 2, 2), 0.25, 1e-6);
        vxt_texture_free(t);
    }
    vxt_scene_free(s);
}

static double const_density(void *u, const double p[3]) {
    (void)p;
    return *(const double *)u;
}

static void test_callback_source(void) {
    double rho = 0.5;
    vxt_source src;
    memset(&src, 0, sizeof src);
    src.struct_size = sizeof src;
    for (int i = 0; i < 3; i++) {
        src.box_min[i] = -1;
        src.box_max[i] = 1;
    }
    src.density = const_density;
    src.user = &rho;
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_HEMIOCT, 4, 5, 0); /* per-face tables */
    vxt_texture *t = NULL;
    CHECK_RC(vxt_bake(&src, &o, &t, NULL), VXT_OK);
    CHECK(!strcmp(vxt_texture_meta(t, "vxt:bake.integrator"), "gauss-legendre-4"));
    /* normal incidence: chord 2 */
    CHECK_NEAR(vxt_sample(t, 0, 1, 2, 2, 2), 1.0, 1e-9);
    /* through a trace: a diagonal line across the whole box */
    double org[3] = {-2, -2, -2}, dir[3] = {1, 1, 1};
    vxt_hit h = {.struct_size = sizeof h};
    vxt_trace(t, org, dir, &h);
    CHECK(h.face >= 0 && (h.flags & VXT_HIT_MISS) == 0);
    CHECK(h.tau > 0.5 && h.tau <= 0.5 * 2 * sqrt(3) + 1e-6);
    vxt_texture_free(t);
}

typedef struct counting {
    long live, total;
} counting;
static void *c_malloc(void *u, size_t n) {
    ((counting *)u)->live++;
    ((counting *)u)->total++;
    return malloc(n);
}
static void *c_realloc(void *u, void *p, size_t n) {
    if (!p) ((counting *)u)->live++, ((counting *)u)->total++;
    return realloc(p, n);
}
static void c_free(void *u, void *p) {
    if (p) ((counting *)u)->live--;
    free(p);
}

static void test_allocator_and_options(void) {
    counting c = {0, 0};
    vxt_allocator a = {c_malloc, c_realloc, c_free, &c};
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_HEMIOCT, 3, 3, 0); /* per-face tables */
    o.alloc = &a;
    vxt_texture *t = NULL;
    CHECK_RC(vxt_bake(&src, &o, &t, NULL), VXT_OK);
    CHECK(c.total > 6 && c.live > 0);
    void *mem;
    size_t n;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.alloc = &a;
    vxt_texture *t2 = NULL;
    CHECK_RC(vxt_open_memory(mem, n, &oo, &t2, NULL), VXT_OK);
    vxt_texture_free(t2);
    c_free(&c, mem);
    vxt_texture_free(t);
    CHECK(c.live == 0);

    vxt_diag d;
    o.alloc = NULL;
    o.cells = 0;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "cells = 0") != NULL);
    o.cells = 4;
    o.angles = 1;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "angles = 1") != NULL);
    o.angles = 4;
    o.param = (vxt_param)7;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
    o.param = VXT_PARAM_PAPER;
    o.struct_size = 0;
    CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    TEST_CASE("samples_exact_hemioct_nodes", test_samples_exact(VXT_PARAM_HEMIOCT, VXT_LAYOUT_NODES));
    TEST_CASE("samples_exact_paper_nodes", test_samples_exact(VXT_PARAM_PAPER, VXT_LAYOUT_NODES));
    TEST_CASE("samples_exact_hemioct_centres", test_samples_exact(VXT_PARAM_HEMIOCT, VXT_LAYOUT_CENTRES));
    TEST_CASE("deterministic", test_deterministic());
    TEST_CASE("progress_and_cancel", test_progress_and_cancel());
    TEST_CASE("tangent_not_zero", test_tangent_not_zero());
    TEST_CASE("callback_source", test_callback_source());
    TEST_CASE("allocator_and_options", test_allocator_and_options());
    return test_report("test_bake");
}
