/* The GPU path against the CPU decoder: a texture baked here, exported by the
 * vxt tool (`vxt export`), read back from its EXR by the engine-side host code
 * (examples/gpu/host.c: OpenEXRCore, no libvxt), sampled by shaders/vxt.glsl
 * in a compute shader on whatever OpenGL 4.5 EGL offers (Mesa's llvmpipe on
 * the test machines), and compared ray by ray with vxt_trace.  Rays: a
 * camera's, random lines, rays entering or leaving exactly through edges and
 * corners, rays lying in a face plane or grazing one, rays from inside.
 *
 * Without EGL or GL 4.5 a case prints a SKIP line and returns 77 (ctest's
 * skip), except under CI=true, where a missing GPU path is a failure. */
#define _POSIX_C_SOURCE 200809L
#include "../examples/gpu/host.h"
#include "testutil.h"

#include <unistd.h>

typedef struct gpu_case {
    const char *name;
    vxt_param param;
    vxt_interp interp;
    int cells, angles, lines_once, levels, level, transform;
    int as_float;
    double tol;
    int es;  /* sampled by shaders/vxt_pairs_es.glsl (binary32 geometry) through es_adapter */
    int lit; /* radiance tables too: vxt_es_lit's radiance and tau against vxt_trace's hit; 2: and emission */
} gpu_case;

static const gpu_case CASES[] = {
    {"gpu_pairs_half", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 12, 0, 0, 1, 0, 0, 0, 2e-3, 0, 0},
    {"gpu_pairs_float", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 12, 0, 0, 1, 0, 0, 1, 1e-5, 0, 0},
    {"gpu_pairs_linear", VXT_PARAM_PAIRS, VXT_INTERP_BILINEAR, 10, 0, 0, 1, 0, 0, 1, 1e-5, 0, 0},
    {"gpu_pairs_level1", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 16, 0, 0, 0, 1, 0, 1, 1e-5, 0, 0},
    {"gpu_pairs_transform", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 12, 0, 0, 1, 0, 1, 1, 1e-5, 0, 0},
    {"gpu_hemioct_float", VXT_PARAM_HEMIOCT, VXT_INTERP_CUBIC, 8, 9, 0, 1, 0, 0, 1, 1e-5, 0, 0},
    {"gpu_hemioct_half", VXT_PARAM_HEMIOCT, VXT_INTERP_BILINEAR, 8, 9, 0, 1, 0, 0, 0, 2e-3, 0, 0},
    {"gpu_paper_float", VXT_PARAM_PAPER, VXT_INTERP_BILINEAR, 8, 9, 0, 1, 0, 0, 1, 1e-5, 0, 0},
    {"gpu_lines_once", VXT_PARAM_HEMIOCT, VXT_INTERP_CUBIC, 8, 9, 1, 2, 1, 0, 1, 1e-5, 0, 0},
    /* the single-precision sampler in GL 4.50 (the WebGL2 one, webgl_viewer, is the same text) */
    {"gpu_pairs_es_float", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 12, 0, 0, 1, 0, 0, 1, 2e-4, 1, 0},
    {"gpu_pairs_es_half", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 12, 0, 0, 1, 0, 0, 0, 2e-3, 1, 0},
    {"gpu_pairs_es_linear", VXT_PARAM_PAIRS, VXT_INTERP_BILINEAR, 10, 0, 0, 1, 0, 0, 1, 2e-4, 1, 0},
    {"gpu_pairs_es_transform", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 12, 0, 0, 1, 0, 1, 1, 2e-4, 1, 0},
    {"gpu_pairs_es_level1", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 16, 0, 0, 0, 1, 0, 1, 2e-4, 1, 0},
    /* lit files: the export's radiance part through the engine-side host */
    {"gpu_pairs_es_lit_float", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 12, 0, 0, 1, 0, 0, 1, 2e-4, 1, 1},
    {"gpu_pairs_es_lit_half", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 12, 0, 0, 1, 0, 1, 0, 2e-3, 1, 1},
    /* and glowing: the export's emission part too (the cloud's own density x 0.3) */
    {"gpu_pairs_es_emission_float", VXT_PARAM_PAIRS, VXT_INTERP_CUBIC, 12, 0, 0, 1, 0, 0, 1, 2e-4, 1, 2},
};

/* A rotation about (1, 2, 3), scale 1.7, shift: object to world. */
static void test_transform(double m[12]) {
    double ax[3] = {1, 2, 3}, l = sqrt(14.0), c = cos(0.7), s = sin(0.7);
    for (int i = 0; i < 3; i++)
        ax[i] /= l;
    for (int r = 0; r < 3; r++) {
        for (int k = 0; k < 3; k++) {
            double v = (r == k ? c : 0) + (1 - c) * ax[r] * ax[k];
            int e = 3 - r - k; /* the cross-product term */
            if (r != k) v += ((r + 1) % 3 == k ? -1 : 1) * s * ax[e];
            m[r * 4 + k] = 1.7 * v;
        }
        m[r * 4 + 3] = 0.3 * (r + 1);
    }
}

typedef struct rays {
    size_t n, cap;
    float *r;
    const char **tag;
} rays;

static void add_ray(rays *R, const double o[3], const double d[3], const char *tag) {
    if (R->n == R->cap) {
        R->cap = R->cap ? 2 * R->cap : 1024;
        R->r = realloc(R->r, R->cap * 6 * sizeof *R->r);
        R->tag = realloc(R->tag, R->cap * sizeof *R->tag);
        if (!R->r || !R->tag) abort();
    }
    for (int i = 0; i < 3; i++) {
        R->r[6 * R->n + i] = (float)o[i];
        R->r[6 * R->n + 3 + i] = (float)d[i];
    }
    R->tag[R->n++] = tag;
}

/* Through an edge or corner point e toward the box centre c (entering there),
 * and through c leaving at e. */
static void add_through(rays *R, const double e[3], const double c[3], uint64_t *rng) {
    double d[3], o[3];
    for (int i = 0; i < 3; i++)
        d[i] = c[i] - e[i] + 0.2 * (test_uniform(rng) - 0.5);
    for (int i = 0; i < 3; i++)
        o[i] = e[i] - 2 * d[i];
    add_ray(R, o, d, "edge/corner in");
    for (int i = 0; i < 3; i++) {
        d[i] = -d[i];
        o[i] = e[i] - 3 * d[i];
    }
    add_ray(R, o, d, "edge/corner out");
}

/* a camera: 40 x 40 pixels over the box from outside, and `lines` random lines */
static void view_rays(rays *R, const double lo[3], const double c[3], const double ext[3], int lines,
                      uint64_t *rng) {
    double eye[3] = {c[0] + 1.9 * ext[0], c[1] + 1.1 * ext[1], c[2] - 1.4 * ext[2]}, hi[3];
    for (int y = 0; y < 40; y++)
        for (int x = 0; x < 40; x++) {
            double at[3] = {lo[0] + ext[0] * (x - 4) / 32.0, lo[1] + ext[1] * (y - 4) / 32.0, c[2]}, d[3];
            for (int i = 0; i < 3; i++)
                d[i] = at[i] - eye[i];
            add_ray(R, eye, d, "camera");
        }
    for (int i = 0; i < 3; i++)
        hi[i] = lo[i] + ext[i];
    for (int i = 0; i < lines; i++) {
        double o[3], d[3];
        vxt_random_line(rng, lo, hi, o, d);
        add_ray(R, o, d, "random line");
    }
}

/* the 12 edges at 5 points each, and the 8 corners */
static void edge_rays(rays *R, const double lo[3], const double hi[3], const double c[3], uint64_t *rng) {
    for (int a = 0; a < 3; a++)
        for (int s = 0; s < 4; s++)
            for (int k = 0; k < 5; k++) {
                double e[3];
                int b = (a + 1) % 3, q = (a + 2) % 3;
                e[a] = lo[a] + (hi[a] - lo[a]) * (0.1 + 0.2 * k);
                e[b] = (s & 1) ? hi[b] : lo[b];
                e[q] = (s & 2) ? hi[q] : lo[q];
                add_through(R, e, c, rng);
            }
    for (int k = 0; k < 8; k++) {
        double e[3] = {(k & 1) ? hi[0] : lo[0], (k & 2) ? hi[1] : lo[1], (k & 4) ? hi[2] : lo[2]};
        add_through(R, e, c, rng);
    }
}

/* in a face plane (d[a] = 0), grazing one at 1e-3, and from inside (the CPU's
 * chord-share estimate, which the shader repeats) */
static void plane_and_inside_rays(rays *R, const double lo[3], const double hi[3], uint64_t *rng) {
    for (int f = 0; f < 6; f++)
        for (int k = 0; k < 6; k++) {
            int a = f / 2, b = (a + 1) % 3, q = (a + 2) % 3;
            double o[3], d[3];
            o[a] = (f & 1) ? hi[a] : lo[a];
            o[b] = lo[b] - 0.5 * (hi[b] - lo[b]);
            o[q] = lo[q] + (hi[q] - lo[q]) * (0.05 + 0.18 * k);
            d[a] = 0;
            d[b] = 1;
            d[q] = 0.3 * (test_uniform(rng) - 0.5);
            add_ray(R, o, d, "in a face plane");
            d[a] = (f & 1) ? -1e-3 : 1e-3;
            add_ray(R, o, d, "grazing");
        }
    for (int i = 0; i < 200; i++) {
        double o[3], d[3];
        vxt_random_line(rng, lo, hi, o, d);
        for (int k = 0; k < 3; k++)
            o[k] = lo[k] + (hi[k] - lo[k]) * (0.1 + 0.8 * test_uniform(rng));
        add_ray(R, o, d, "from inside");
    }
}

static void object_rays(rays *R, const double lo[3], const double hi[3], int lines) {
    uint64_t rng = 77;
    double c[3], ext[3];
    for (int i = 0; i < 3; i++) {
        c[i] = 0.5 * (lo[i] + hi[i]);
        ext[i] = hi[i] - lo[i];
    }
    view_rays(R, lo, c, ext, lines, &rng);
    edge_rays(R, lo, hi, c, &rng);
    plane_and_inside_rays(R, lo, hi, &rng);
}

/* Object-space rays to world space (the texture's transform). */
static void to_world(rays *R, const double m[12]) {
    for (size_t i = 0; i < R->n; i++) {
        double p[3], d[3];
        float *r = R->r + 6 * i;
        for (int k = 0; k < 3; k++) {
            p[k] = m[k * 4] * r[0] + m[k * 4 + 1] * r[1] + m[k * 4 + 2] * r[2] + m[k * 4 + 3];
            d[k] = m[k * 4] * r[3] + m[k * 4 + 1] * r[4] + m[k * 4 + 2] * r[5];
        }
        for (int k = 0; k < 3; k++) {
            r[k] = (float)p[k];
            r[3 + k] = (float)d[k];
        }
    }
}

static vxt_texture *bake_case(const gpu_case *C) {
    vxt_scene *s = test_cloud_scene();
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = C->param;
    o.interp = C->interp;
    o.cells = C->cells;
    if (C->angles) o.angles = C->angles;
    o.lines_once = C->lines_once;
    o.levels = C->levels;
    if (C->lit) { /* a coloured light, albedo and a forward phase: each is applied on the GPU */
        o.radiance = 1;
        const double l[3] = {0.3, 0.9, 0.3}, color[3] = {1, 0.9, 0.8}, albedo[3] = {0.9, 0.9, 0.9};
        memcpy(o.light_dir, l, sizeof l);
        memcpy(o.light_color, color, sizeof color);
        memcpy(o.albedo, albedo, sizeof albedo);
        o.phase_g = 0.4;
    }
    vxt_source glow;
    vxt_source_from_scene(s, &glow);
    if (C->lit == 2) { /* coloured: the host sets vxt_emission_rgb from the export */
        const double fire[3] = {1, 0.6, 0.2};
        o.emission = &glow, o.emission_scale = 0.3;
        memcpy(o.emission_color, fire, sizeof fire);
    }
    vxt_texture *t = test_bake_with(s, &o);
    vxt_scene_free(s);
    if (C->transform) {
        double m[12];
        test_transform(m);
        CHECK_RC(vxt_texture_set_transform(t, m), VXT_OK);
    }
    return t;
}

/* Export with the tool; 0 on success. */
static int tool_export(const gpu_case *C, const char *vxt, const char *exr) {
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' export '%s' -o '%s' --level %d %s > /dev/null", VXT_TOOL_PATH, vxt, exr,
             C->level, C->as_float ? "--float" : "");
    return system(cmd);
}

/* Max |dT| per ray tag, printed; returns the overall max. */
static double compare(const vxt_texture *t, const gpu_case *C, const rays *R, const float *T,
                      double *opaque) {
    static const char *tags[] = {"camera",          "random line", "edge/corner in", "edge/corner out",
                                 "in a face plane", "grazing",     "from inside"};
    double worst = 0, tag_max[7] = {0};
    size_t dense = 0;
    for (size_t i = 0; i < R->n; i++) {
        double o[3], d[3];
        for (int k = 0; k < 3; k++) {
            o[k] = R->r[6 * i + k];
            d[k] = R->r[6 * i + 3 + k];
        }
        double tau = C->level ? vxt_trace_level(t, o, d, C->level, NULL) : vxt_trace(t, o, d, NULL);
        double cpu = exp(-tau), err = fabs(cpu - (double)T[i]);
        if (!(err <= 1)) err = 1; /* NaN */
        dense += cpu < 0.8;
        for (int k = 0; k < 7; k++)
            if (!strcmp(R->tag[i], tags[k]) && err > tag_max[k]) tag_max[k] = err;
        /* a ray lying in a face plane is on the box's boundary; under a transform its
         * binary32 image lands a rounding inside or outside, a hit or a miss (bounded below) */
        if (C->es && C->transform && !strcmp(R->tag[i], "in a face plane")) continue;
        if (err > worst) {
            worst = err;
            if (getenv("VXT_GPU_DEBUG"))
                fprintf(stderr,
                        "ray %zu (%s) o %.9g %.9g %.9g d %.9g %.9g %.9g: cpu %.9g (level 0: %.9g) gpu %.9g\n",
                        i, R->tag[i], o[0], o[1], o[2], d[0], d[1], d[2], cpu, exp(-vxt_trace(t, o, d, NULL)),
                        T[i]);
        }
    }
    for (int k = 0; k < 7; k++)
        printf("  %-16s max |dT| %.3g\n", tags[k], tag_max[k]);
    if (C->es && C->transform) CHECK(tag_max[4] <= 0.1); /* measured 0.047 */
    *opaque = (double)dense / (double)R->n;
    return worst;
}

/* Lit cases: the GPU's (radiance, tau) against vxt_trace's hit, ray by ray;
 * max |dT| and max |dL| (largest channel) into worst[2]; returns the share of
 * rays with L > 0.01 (the comparison saw light). */
static double compare_lit(const vxt_texture *t, const gpu_case *C, const rays *R, const float *L,
                          double worst[2]) {
    size_t lit = 0;
    worst[0] = worst[1] = 0;
    for (size_t i = 0; i < R->n; i++) {
        double o[3], d[3];
        for (int k = 0; k < 3; k++) {
            o[k] = R->r[6 * i + k];
            d[k] = R->r[6 * i + 3 + k];
        }
        vxt_hit h = {.struct_size = sizeof h};
        vxt_trace(t, o, d, &h);
        if (C->transform && !strcmp(R->tag[i], "in a face plane")) continue; /* hit or miss: compare() */
        double dT = fabs(exp(-h.tau) - exp(-(double)L[4 * i + 3])), dL = 0;
        for (int c = 0; c < 3; c++)
            dL = fmax(dL, fabs(h.radiance[c] - (double)L[4 * i + c]));
        if (!(dT <= 1)) dT = 1; /* NaN */
        if (!(dL <= 1)) dL = 1;
        worst[0] = fmax(worst[0], dT);
        worst[1] = fmax(worst[1], dL);
        lit += h.radiance[0] > 0.01;
    }
    return (double)lit / (double)R->n;
}

/* GLSL 4.50 around the ES sampler: the host's VxtParams block (doubles, as
 * shaders/vxt.glsl reads it) copied into the globals the ES file samples with. */
static const char es_head[] =
    "#define VXT_ES_NO_UNIFORMS\n#define VXT_ES_MAX_LEVELS 1\n"
    "layout(std140, binding = VXT_PARAMS_BINDING) uniform VxtParams {\n"
    "    dvec4 p_box_lo, p_box_hi, p_w2o[3], p_scale[6]; ivec4 p_grid[6], p_mode, p_dirs; dvec4 p_misc;\n"
    "};\n"
    "layout(binding = VXT_TABLES_BINDING) uniform sampler2DArray vxt_tables;\n"
    "vec3 vxt_box_lo, vxt_box_hi; vec4 vxt_w2o[3]; int vxt_has_transform, vxt_cubic;\n"
    "ivec2 vxt_grid[6]; vec2 vxt_pos_scale[6]; int vxt_yoff[1]; int vxt_level_count; float vxt_w2o_scale;\n";
static const char es_lit_head[] = "#define VXT_ES_RADIANCE\n"
                                  "layout(binding = 1) uniform sampler2DArray vxt_radiance;\n"
                                  "uniform vec3 vxt_light_dir, vxt_light_rgb; uniform float vxt_phase_g;\n";
static const char es_emission_head[] = "#define VXT_ES_EMISSION\n"
                                       "layout(binding = 2) uniform sampler2DArray vxt_emission;\n"
                                       "uniform vec3 vxt_emission_rgb;\n";
static const char es_tail[] = "void vxt_es_setup() {\n"
                              "    vxt_box_lo = vec3(p_box_lo.xyz); vxt_box_hi = vec3(p_box_hi.xyz);\n"
                              "    for (int r = 0; r < 3; r++) vxt_w2o[r] = vec4(p_w2o[r]);\n"
                              "    for (int f = 0; f < 6; f++) {\n"
                              "        vxt_grid[f] = p_grid[f].xy; vxt_pos_scale[f] = vec2(p_scale[f].xy);\n"
                              "    }\n"
                              "    vxt_has_transform = p_mode.z; vxt_cubic = p_mode.y;\n"
                              "    vxt_yoff[0] = 0; vxt_level_count = 1; vxt_w2o_scale = 1.0;\n"
                              "}\n"
                              "float vxt_transmittance(vec3 o, vec3 d) {\n"
                              "    vxt_es_setup();\n"
                              "    return exp(-vxt_es_tau(o, d));\n"
                              "}\n";
static const char es_lit_tail[] = "vec4 vxt_lit(vec3 o, vec3 d) {\n"
                                  "    vxt_es_setup();\n"
                                  "    return vxt_es_lit(o, d);\n"
                                  "}\n";

/* The ES sampler between es_head and es_tail (and the lit ones), as one file in dir. */
static int es_shader(const char *dir, char *path, size_t n, int lit) {
    snprintf(path, n, "%s/es.glsl", dir);
    FILE *in = fopen(VXT_ES_SHADER_PATH, "rb"), *out = fopen(path, "wb");
    int ok = in && out && fputs(es_head, out) >= 0 && (!lit || fputs(es_lit_head, out) >= 0) &&
             (lit < 2 || fputs(es_emission_head, out) >= 0);
    char buf[4096];
    size_t got;
    while (ok && (got = fread(buf, 1, sizeof buf, in)) > 0)
        ok = fwrite(buf, 1, got, out) == got;
    ok = ok && fputs(es_tail, out) >= 0 && (!lit || fputs(es_lit_tail, out) >= 0);
    if (in) fclose(in);
    if (out && fclose(out)) ok = 0;
    return ok ? 0 : -1;
}

static int run_case(const gpu_case *C) {
    char dir[] = "/tmp/vxt_gpu_XXXXXX", vxt[256], exr[256], json[256], err[1024], renderer[256];
    if (!mkdtemp(dir)) return 1;
    snprintf(vxt, sizeof vxt, "%s/t.vxt", dir);
    snprintf(exr, sizeof exr, "%s/t.exr", dir);
    snprintf(json, sizeof json, "%s/t.json", dir);
    vxt_texture *baked = bake_case(C);
    vxt_diag dg;
    CHECK_RC(vxt_write_file(baked, vxt, &dg), VXT_OK);
    vxt_texture_free(baked);
    vxt_texture *t = NULL;
    CHECK_RC(vxt_open_file(vxt, NULL, &t, &dg), VXT_OK);
    CHECK(tool_export(C, vxt, exr) == 0);
    gpuh *g = NULL;
    int rc = t ? gpuh_open(&g, renderer, sizeof renderer, err, sizeof err) : GPUH_ERROR;
    if (rc == GPUH_NO_GPU) {
        const char *ci = getenv("CI");
        int in_ci = ci && *ci && strcmp(ci, "0") && strcmp(ci, "false");
        printf("%s: SKIP: no OpenGL 4.5 through EGL here (%s)%s\n", C->name, err,
               in_ci ? "; CI=true: counted as a failure" : "");
        if (in_ci) test_failures++;
    } else if (rc == GPUH_OK) {
        size_t bytes = 0;
        CHECK(gpuh_load_exr(g, exr, 0, &bytes, err, sizeof err) == 0 || (fprintf(stderr, "%s\n", err), 0));
        size_t rbytes = 0;
        if (C->lit) {
            CHECK(gpuh_load_radiance(g, exr, &rbytes, err, sizeof err) == 0 ||
                  (fprintf(stderr, "%s\n", err), 0));
            CHECK(gpuh_has_emission(g) == (C->lit == 2)); /* the export's emission part, when it has one */
        }
        bytes += rbytes;
        char es[300] = "";
        if (C->es) CHECK(es_shader(dir, es, sizeof es, C->lit) == 0);
        const char *glsl = C->es ? es : VXT_SHADER_PATH;
        CHECK((C->lit ? gpuh_build_lit : gpuh_build)(g, glsl, err, sizeof err) == 0 ||
              (fprintf(stderr, "%s\n", err), 0));
        if (C->es) unlink(es);
        vxt_info in = {.struct_size = sizeof in};
        vxt_texture_info(t, &in);
        rays R = {0, 0, NULL, NULL};
        /* the single-precision sampler on 100 000 random lines (docs/gpu.md) */
        object_rays(&R, in.box_min, in.box_max, C->es ? 100000 : 1500);
        if (in.has_transform) to_world(&R, in.object_to_world);
        float *T = calloc(R.n * (C->lit ? 4 : 1), sizeof *T);
        double secs = 0, opaque = 0;
        if (!test_failures && T && C->lit) {
            CHECK(gpuh_run_lit(g, R.n, R.r, T, &secs, err, sizeof err) == 0 ||
                  (fprintf(stderr, "%s\n", err), 0));
            double worst[2];
            double lit = compare_lit(t, C, &R, T, worst);
            printf(
                "%s on %s: %zu rays, %zu texture bytes: max |dT| %.3g, max |dL| %.3g GPU vs vxt_trace (bound "
                "%.0e); %.0f%% of rays with L > 0.01\n",
                C->name, renderer, R.n, bytes, worst[0], worst[1], C->tol, 100 * lit);
            CHECK(worst[0] <= C->tol && worst[1] <= C->tol);
            CHECK(lit > 0.05);
        } else if (!test_failures && T) {
            CHECK(gpuh_run(g, R.n, R.r, T, &secs, err, sizeof err) == 0 || (fprintf(stderr, "%s\n", err), 0));
            printf("%s on %s: %zu rays, %zu texture bytes, %.0f rays/s\n", C->name, renderer, R.n, bytes,
                   secs > 0 ? (double)R.n / secs : 0);
            double worst = compare(t, C, &R, T, &opaque);
            printf("%s: max |dT| GPU vs vxt_trace %.3g (bound %.0e); %.0f%% of rays with T < 0.8\n", C->name,
                   worst, C->tol, 100 * opaque);
            CHECK(worst <= C->tol);
            CHECK(opaque > 0.1); /* the comparison saw a volume, not empty space */
        }
        free(T);
        free(R.r);
        free(R.tag);
    } else {
        fprintf(stderr, "%s: %s\n", C->name, err);
        test_failures++;
    }
    gpuh_close(g);
    vxt_texture_free(t);
    unlink(vxt);
    unlink(exr);
    unlink(json);
    rmdir(dir);
    return rc == GPUH_NO_GPU && !test_failures ? 77 : 0;
}

int main(int argc, char **argv) {
    int skipped = 0;
    for (size_t i = 0; i < sizeof CASES / sizeof *CASES; i++)
        TEST_CASE(CASES[i].name, skipped |= run_case(&CASES[i]) == 77);
    int r = test_report("test_gpu");
    return r ? r : skipped ? 77 : 0;
}
