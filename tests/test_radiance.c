/* Radiance tables (format-spec 16): single scattering of a baked light, one
 * lookup a ray, against closed forms (a uniform box under a light along an
 * axis), against the exact lit reference (vxt_source_lit) on view rays, the
 * energy bound, and the file: round trips bit for bit, forged fields refused. */
#include "testutil.h"

#define PI 3.14159265358979323846

static vxt_bake_options lit_options(int cells, double g) {
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_PAIRS, cells, 0, 0);
    o.levels = 1;
    o.radiance = 1;
    o.light_dir[2] = 1; /* toward +z */
    o.phase_g = g;
    const double color[3] = {1, 0.5, 0.25}, albedo[3] = {0.9, 0.8, 0.7};
    memcpy(o.light_color, color, sizeof color);
    memcpy(o.albedo, albedo, sizeof albedo);
    return o;
}

/* A box of uniform density sigma (a sphere that covers it) lit from +z:
 * looking up the z axis from below, the light scattered back is
 * sigma e^-sigma (the light's and the eye's paths add to the box's height);
 * looking down from above, (1 - e^-2 sigma) / 2. */
static void test_uniform_box(void) {
    const double sigma = 1.2, gs[3] = {-0.5, 0, 0.8};
    vxt_scene *s = NULL;
    vxt_scene_create(NULL, &s);
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5};
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_sphere(s, c, 2, sigma);
    for (int gi = 0; gi < 3; gi++) {
        double g = gs[gi];
        vxt_bake_options o = lit_options(8, g);
        vxt_texture *t = test_bake_with(s, &o);
        double up_o[3] = {0.5, 0.5, -1}, up_d[3] = {0, 0, 1}, dn_o[3] = {0.5, 0.5, 2}, dn_d[3] = {0, 0, -1};
        vxt_hit h = {.struct_size = sizeof h};
        double want_up = sigma * exp(-sigma) * vxt_phase_hg(g, 1),
               want_dn = -expm1(-2 * sigma) / 2 * vxt_phase_hg(g, -1);
        vxt_trace(t, up_o, up_d, &h);
        CHECK(h.flags & VXT_HIT_RADIANCE);
        for (int k = 0; k < 3; k++)
            CHECK_NEAR(h.radiance[k], o.light_color[k] * o.albedo[k] * want_up, 3e-3 * want_up);
        vxt_trace(t, dn_o, dn_d, &h);
        for (int k = 0; k < 3; k++)
            CHECK_NEAR(h.radiance[k], o.light_color[k] * o.albedo[k] * want_dn, 3e-3 * want_dn);
        /* the exact reference agrees with the closed forms too */
        vxt_source src;
        vxt_source_from_scene(s, &src);
        vxt_lighting L;
        vxt_lighting_init(&L);
        L.phase_g = g;
        double rgb[3];
        CHECK_NEAR(vxt_source_lit(&src, &L, up_o, up_d, 0, INFINITY, 256, rgb), sigma, 1e-9);
        CHECK_NEAR(rgb[0], want_up, 1e-6 * want_up);
        vxt_source_lit(&src, &L, dn_o, dn_d, 0, INFINITY, 256, rgb);
        CHECK_NEAR(rgb[0], want_dn, 2e-4 * want_dn);
        vxt_texture_free(t);
    }
    vxt_scene_free(s);
}

/* The demo cloud at 10 cells on view rays: within the tables' interpolation
 * of the exact reference; L <= albedo x colour x (1 - T) for an isotropic
 * phase, in the tables and in the reference. */
static void test_against_reference(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_bake_options o = lit_options(10, 0);
    o.light_dir[0] = 0.3, o.light_dir[1] = 0.9, o.light_dir[2] = 0.3;
    vxt_texture *t = test_bake_with(s, &o);
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_lighting L;
    vxt_lighting_init(&L);
    memcpy(L.dir, o.light_dir, sizeof L.dir);
    memcpy(L.color, o.light_color, sizeof L.color);
    memcpy(L.albedo, o.albedo, sizeof L.albedo);
    uint64_t rng = 3;
    int n = 0, over = 0, bound = 0;
    double worst = 0, sum = 0;
    for (int i = 0; i < 600; i++) {
        double org[3], dir[3], rgb[3];
        vxt_random_view_ray(&rng, src.box_min, src.box_max, org, dir);
        vxt_hit h = {.struct_size = sizeof h};
        vxt_trace(t, org, dir, &h);
        if (h.flags & VXT_HIT_MISS) continue;
        CHECK(h.flags & VXT_HIT_RADIANCE);
        double tau = vxt_source_lit(&src, &L, org, dir, 0, INFINITY, 128, rgb);
        double e = fabs(h.radiance[0] - rgb[0]);
        worst = fmax(worst, e);
        sum += e;
        over += e > 0.02;
        for (int k = 0; k < 3; k++) {
            double cap = o.albedo[k] * o.light_color[k];
            bound += h.radiance[k] > cap * -expm1(-h.tau) + 1e-3 || rgb[k] > cap * -expm1(-tau) + 1e-9;
        }
        n++;
    }
    CHECK(n > 300);
    CHECK(over <= n / 100); /* p99 within 0.02 (measured: p99 6e-3 at 10 cells) */
    CHECK(sum / n < 2e-3);
    CHECK(bound == 0);
    fprintf(stderr, "radiance vs reference, %d view rays: mean |dL| %.2e, max %.2e\n", n, sum / n, worst);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Written and read back (whole, lazily, as a stream): the same answers bit
 * for bit, and what was baked for. */
static void test_round_trip(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_bake_options o = lit_options(4, 0.4);
    vxt_texture *t = test_bake_with(s, &o);
    void *mem = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    vxt_texture *r = NULL;
    CHECK_RC(vxt_open_memory(mem, n, NULL, &r, NULL), VXT_OK);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(r, &in);
    CHECK(in.radiance == 1 && in.format_minor == 7 && in.phase_g == 0.4 && in.albedo[2] == 0.7 &&
          in.light_color[1] == 0.5);
    vxt_texture_free(r);
    test_lit_reads_match(t, mem, n);
    free(mem);
    vxt_texture_free(t);
    /* under a budget the tables are coded (encoding 2): S within E / 8 at every
     * line (the kernel's weights add to at most 1.25^2), beyond what the bound
     * S <= 1 - T moves with the coded tau */
    o.max_error = 0.02;
    t = test_bake_with(s, &o);
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    CHECK_RC(vxt_open_memory(mem, n, NULL, &r, NULL), VXT_OK);
    uint64_t rng = 4;
    double worst = 0;
    for (int i = 0; i < 400; i++) {
        double org[3], dir[3];
        vxt_random_view_ray(&rng, in.box_min, in.box_max, org, dir);
        vxt_hit ha = {.struct_size = sizeof ha}, hb = {.struct_size = sizeof hb};
        vxt_trace(t, org, dir, &ha);
        vxt_trace(r, org, dir, &hb);
        if (!(ha.flags & VXT_HIT_RADIANCE)) continue;
        double dn = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        double scale = o.light_color[0] * o.albedo[0] * vxt_phase_hg(0.4, dir[2] / dn); /* light along +z */
        double dS = fabs(ha.radiance[0] - hb.radiance[0]) / scale,
               dT = fabs(ha.transmittance - hb.transmittance);
        worst = fmax(worst, dS - dT);
    }
    CHECK(worst <= 1.6 * 0.02 / 8);
    fprintf(stderr, "coded radiance: largest |dS| - |dT| against the baked tables %.2e (budget %.2e)\n",
            worst, 0.02 / 8);
    free(mem);
    vxt_texture_free(r);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Forged radi fields, a value past 1 and a feature bit that disagrees:
 * refused, naming the field. */
static void test_forged(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_bake_options o = lit_options(2, 0);
    vxt_texture *t = test_bake_with(s, &o);
    void *mem = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    unsigned char *b = malloc(n);
    size_t at = test_find_block(mem, "radi");
    CHECK(at > 0);
    static const struct {
        size_t off;
        int f64;
        double v;
        const char *needle;
    } forge[] = {{0, 0, 2, "radi.version"},      {4, 0, 7, "radi.encoding"},
                 {8, 0, 0, "radi.steps"},        {16, 1, -1, "radi.light_color[0]"},
                 {48, 1, 1.5, "radi.albedo[1]"}, {64, 1, 1, "radi.phase_g"},
                 {72, 0, 12, "radi.raw_size"},   {12, 0, 0, "radi.levels"},
                 {12, 0, 1, "has code"}}; /* codes past levels: S <= 1 - T <= 1 */
    for (size_t i = 0; i < sizeof forge / sizeof *forge; i++) {
        memcpy(b, mem, n);
        unsigned char *p = b + at + 16 + forge[i].off;
        if (forge[i].f64) {
            uint64_t bits;
            memcpy(&bits, &forge[i].v, sizeof bits);
            test_wr64(p, bits);
        } else {
            test_wr32(p, (uint32_t)forge[i].v);
        }
        test_fix_block_crc(b, at);
        test_expect_open(b, n, forge[i].off == 0 || forge[i].off == 4 ? VXT_ERR_UNSUPPORTED : VXT_ERR_CORRUPT,
                         forge[i].needle);
    }
    memcpy(b, mem, n);
    b[12 + 16] &= (unsigned char)~16u; /* optional feature bit 4 */
    test_fix_header_crc(b);
    test_expect_open(b, n, VXT_ERR_CORRUPT, "bit 4 (radiance tables)");
    for (size_t cut = at; cut < n; cut += (n - at) / 7 + 1) /* truncated inside or after the block */
        test_expect_open(mem, cut, cut < at + 20 ? VXT_ERR_TRUNCATED : VXT_ERR_TRUNCATED, "");
    free(mem);
    free(b);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Encoding 2's own fields forged: refused, naming them. */
static void test_forged_coded(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_bake_options o = lit_options(2, 0);
    o.max_error = 0.05;
    vxt_texture *t = test_bake_with(s, &o);
    void *mem = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    unsigned char *b = malloc(n);
    size_t at = test_find_block(mem, "radi");
    CHECK(at > 0 && test_rd32((unsigned char *)mem + at + 16 + 4) == 2);
    double two = 2;
    uint64_t bits;
    memcpy(&bits, &two, sizeof bits);
    static const struct {
        size_t off, width;
        uint64_t v;
        const char *needle;
    } forge[] = {{12, 4, 5, "encoding 2 needs 0"},
                 {72, 8, 0, "radi.budget"},
                 {80, 4, 0x7fffffff, "runs past the block"},
                 {80 + 4 + 8, 4, 9, "stream header invalid"}};
    for (size_t i = 0; i < sizeof forge / sizeof *forge; i++) {
        memcpy(b, mem, n);
        unsigned char *p = b + at + 16 + forge[i].off;
        if (forge[i].width == 8)
            test_wr64(p, forge[i].off == 72 ? bits : forge[i].v);
        else
            test_wr32(p, (uint32_t)forge[i].v);
        test_fix_block_crc(b, at);
        test_expect_open(b, n, VXT_ERR_CORRUPT, forge[i].needle);
    }
    free(b);
    free(mem);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* Options that cannot make radiance tables, refused before any work. */
static void test_refused(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    static const struct {
        int what;
        const char *needle;
    } cases[] = {{0, "albedo[0]"},
                 {1, "phase_g"},
                 {2, "only face-pair tables"},
                 {3, "light_dir"},
                 {4, "light_color[2]"}};
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        vxt_bake_options o = lit_options(2, 0);
        if (cases[i].what == 0) o.albedo[0] = -0.1;
        if (cases[i].what == 1) o.phase_g = 1;
        if (cases[i].what == 2) o.param = VXT_PARAM_HEMIOCT, o.angles = 5;
        if (cases[i].what == 3) o.light_dir[2] = 0;
        if (cases[i].what == 4) o.light_color[2] = NAN;
        vxt_texture *t = NULL;
        vxt_diag d;
        CHECK_RC(vxt_bake(&src, &o, &t, &d), VXT_ERR_INVALID_ARG);
        if (!strstr(d.message, cases[i].needle)) {
            fprintf(stderr, "expected '%s' in: %s\n", cases[i].needle, d.message);
            test_failures++;
        }
        CHECK(t == NULL);
    }
    vxt_scene_free(s);
}

/* A node of face f (grid J x K) in object coordinates. */
static void node_point(const vxt_info *in, int f, uint32_t j, uint32_t k, double p[3]) {
    const vxt_face_info *F = &in->faces[f];
    double u = F->extent[0] * j / (F->grid[0] - 1), v = F->extent[1] * k / (F->grid[1] - 1);
    for (int a = 0; a < 3; a++)
        p[a] = F->origin[a] + u * F->S[a] + v * F->Up[a];
}

/* vxt_export_radiance: the line from one node to another, traced either way,
 * answers colour x albedo x phase x min(S, 1 - T) with S the exported texel's
 * channel of the end the ray enters by (a Catmull-Rom lookup at nodes is the
 * node); half is float rounded; no radiance and bad buffers refused. */
static void test_export(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_bake_options o = lit_options(6, 0.3);
    o.light_dir[0] = 0.3, o.light_dir[1] = 0.9, o.light_dir[2] = 0.3;
    vxt_texture *t = test_bake_with(s, &o);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    vxt_export_layout L = {.struct_size = sizeof L};
    CHECK_RC(vxt_export_layout_of(t, 0, &L, NULL), VXT_OK);
    size_t n = 2 * vxt_export_size(&L, VXT_SAMPLE_F32);
    float *px = malloc(n);
    uint16_t *hx = malloc(n / 2);
    if (!px || !hx) abort();
    CHECK_RC(vxt_export_radiance(t, VXT_SAMPLE_F32, px, n, NULL), VXT_OK);
    CHECK_RC(vxt_export_radiance(t, VXT_SAMPLE_F16, hx, n / 2, NULL), VXT_OK);
    vxt_diag d;
    CHECK_RC(vxt_export_radiance(t, VXT_SAMPLE_F32, px, n - 1, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "radiance tables need"));
    CHECK_RC(vxt_export_radiance(t, VXT_SAMPLE_F32, px, n, NULL), VXT_OK);
    uint64_t rng = 5;
    int checked = 0, wrong = 0, half_wrong = 0, lit = 0;
    double worst = 0;
    for (int i = 0; i < 3000; i++) {
        uint32_t p = (uint32_t)(test_uniform(&rng) * L.layers);
        int f = L.layer_faces[p][0], g = L.layer_faces[p][1];
        /* interior nodes: a line between border nodes may lie in a face's plane */
        uint32_t y = (1 + (uint32_t)(test_uniform(&rng) * (L.grid[f][1] - 2))) * L.grid[f][0] + 1 +
                     (uint32_t)(test_uniform(&rng) * (L.grid[f][0] - 2));
        uint32_t x = (1 + (uint32_t)(test_uniform(&rng) * (L.grid[g][1] - 2))) * L.grid[g][0] + 1 +
                     (uint32_t)(test_uniform(&rng) * (L.grid[g][0] - 2));
        double a[3], b[3], org[3], dir[3];
        node_point(&in, f, y % L.grid[f][0], y / L.grid[f][0], a);
        node_point(&in, g, x % L.grid[g][0], x / L.grid[g][0], b);
        int rev = i & 1; /* odd rays enter by g: channel 1 */
        for (int c = 0; c < 3; c++) {
            dir[c] = rev ? a[c] - b[c] : b[c] - a[c];
            org[c] = (rev ? b[c] : a[c]) - 0.5 * dir[c];
        }
        vxt_hit h = {.struct_size = sizeof h};
        vxt_trace(t, org, dir, &h);
        if (!(h.flags & VXT_HIT_RADIANCE) || (h.flags & VXT_HIT_EDGE) || h.face != (rev ? g : f)) continue;
        size_t at = ((size_t)p * L.height + y) * L.width + x;
        double S = px[2 * at + rev], cap = -expm1(-h.tau_chord),
               dl = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        double mu = (o.light_dir[0] * dir[0] + o.light_dir[1] * dir[1] + o.light_dir[2] * dir[2]) / dl /
                    sqrt(0.09 + 0.81 + 0.09);
        double want = o.light_color[1] * o.albedo[1] * vxt_phase_hg(0.3, mu) * (S < cap ? S : cap);
        double e = fabs(h.radiance[1] - want);
        worst = fmax(worst, e);
        wrong += e > 1e-9 * (1 + want); /* the same floats, the same arithmetic */
        half_wrong += !test_half_is_nearest(hx[2 * at + rev], (float)S);
        lit += S > 1e-3;
        checked++;
    }
    fprintf(stderr, "radiance export: %d node lines, %d lit, max |dL| against the trace %.2e\n", checked, lit,
            worst);
    CHECK(checked > 1000 && lit > checked / 10);
    CHECK(wrong == 0);
    CHECK(half_wrong == 0);
    free(px);
    free(hx);
    vxt_texture_free(t);
    o.radiance = 0;
    t = test_bake_with(s, &o);
    float one[2];
    CHECK_RC(vxt_export_radiance(t, VXT_SAMPLE_F32, one, sizeof one, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "no radiance tables"));
    CHECK_RC(vxt_export_radiance(NULL, VXT_SAMPLE_F32, one, sizeof one, &d), VXT_ERR_INVALID_ARG);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    TEST_CASE("uniform_box", test_uniform_box());
    TEST_CASE("against_reference", test_against_reference());
    TEST_CASE("round_trip", test_round_trip());
    TEST_CASE("forged", test_forged());
    TEST_CASE("forged_coded", test_forged_coded());
    TEST_CASE("refused", test_refused());
    TEST_CASE("export", test_export());
    return test_report("test_radiance");
}
