/* Writes the test vectors of format-spec/vectors: small .vxt files and, for
 * each, NAME.expected with every stored sample and some interpolated lookups
 * and traces.  Run: make_vectors format-spec/vectors */
#include "../src/base/model.h" /* quant_only: one predictor per vector */
#include "testutil.h"

/* One `TAG I J K VALUE` line a node of a grid of n nodes over the box
 * (format-spec 14.1, 15.1), VALUE what `at` decodes there. */
static void grid_lines(FILE *f, const vxt_texture *t, const vxt_info *in, const uint32_t n[3],
                       const char *tag, double (*at)(const vxt_texture *, const double[3])) {
    for (uint32_t k = 0; k < n[2]; k++)
        for (uint32_t j = 0; j < n[1]; j++)
            for (uint32_t i = 0; i < n[0]; i++) {
                uint32_t ix[3] = {i, j, k};
                double p[3];
                for (int a = 0; a < 3; a++)
                    p[a] = in->box_min[a] + (in->box_max[a] - in->box_min[a]) * ix[a] / (n[a] - 1);
                fprintf(f, "%s %u %u %u %.9g\n", tag, i, j, k, at(t, p));
            }
}

/* The comment lines that say what each row is, and the file's facts. */
static void write_header(FILE *f, const vxt_texture *t, const vxt_info *in, const char *name,
                         const char *what) {
    fprintf(f, "# %s.vxt: %s\n", name, what);
    fprintf(f, "# sample FACE J K A B TAU   (every stored value, %%.9g: exact for float32)\n");
    fprintf(f, "# lookup FACE U V DS DUP DN TAU   (vxt_lookup_dir)\n");
    fprintf(f, "# trace OX OY OZ DX DY DZ TAU   (vxt_trace, world space)\n");
    fprintf(f, "# lsample LEVEL FACE J K A B TAU   (every stored value of the coarse levels)\n");
    fprintf(f, "# trace_level LEVEL OX OY OZ DX DY DZ TAU   (vxt_trace_level: fractional levels blend)\n");
    fprintf(f,
            "# segment AX AY AZ BX BY BZ TAU   (vxt_trace_segment: files with depth profiles or a sketch)\n");
    fprintf(f, "# sketch NX NY NZ SCALE, snode I J K RHO   (the decoded density sketch, format-spec 14)\n");
    fprintf(f, "# light NX NY NZ DX DY DZ, lnode I J K T, shadow OX OY OZ TAU   (the light volume, "
               "format-spec 15; shadow: vxt_trace from inside toward the light)\n");
    if (in->radiance)
        fprintf(f, "# radiance R G B AR AG AB PHASE_G, lit OX OY OZ DX DY DZ LR LG LB   (radiance tables, "
                   "format-spec 16: vxt_trace's radiance on view rays)\n");
    if (in->emission)
        fprintf(f, "# emission SCALE NAME [R G B]   (emission tables, format-spec 16.4: the colour where "
                   "the file records one)\n");
    fprintf(f, "param %s\nangles %u %u\nsample_type %s\n", vxt_param_name(in->param), in->angles[0],
            in->angles[1], in->type == VXT_SAMPLE_F16 ? "f16" : "f32");
    for (int fc = 0; fc < 6; fc++)
        fprintf(f, "cells %d %u %u\n", fc, in->faces[fc].grid[0], in->faces[fc].grid[1]);
    fprintf(f, "levels %d\n", in->level_count);
    fprintf(f, "interp %s\n", in->interp == VXT_INTERP_CUBIC ? "cubic" : "bilinear");
    fprintf(f, "lines_once %d\n", in->lines_once);
    for (size_t i = 0; i < vxt_texture_meta_count(t); i++) {
        const char *k, *v;
        vxt_texture_meta_at(t, i, &k, &v);
        fprintf(f, "meta %s %s\n", k, v);
    }
}

/* Every stored value of every level. */
static void write_samples(FILE *f, const vxt_texture *t, const vxt_info *in) {
    int pairs = in->param == VXT_PARAM_PAIRS; /* a run of exit nodes per sample: A indexes it, B is 0 */
    for (int fc = 0; fc < 6; fc++)
        for (uint32_t k = 0; k < in->faces[fc].grid[1]; k++)
            for (uint32_t j = 0; j < in->faces[fc].grid[0]; j++)
                for (uint32_t b = 0; b < (pairs ? 1 : in->angles[1]); b++)
                    for (uint32_t a = 0; a < (pairs ? in->values_per_sample[fc] : in->angles[0]); a++)
                        fprintf(f, "sample %d %u %u %u %u %.9g\n", fc, j, k, a, b,
                                (double)vxt_sample(t, fc, j, k, a, b));
    for (int l = 1; l < in->level_count; l++) {
        vxt_level_info li = {.struct_size = sizeof li};
        vxt_texture_level(t, l, &li);
        for (int fc = 0; fc < 6; fc++)
            for (uint32_t k = 0; k < li.grid[fc][1]; k++)
                for (uint32_t j = 0; j < li.grid[fc][0]; j++)
                    for (uint32_t b = 0; b < (pairs ? 1 : li.angles[1]); b++)
                        for (uint32_t a = 0; a < (pairs ? li.values_per_sample[fc] : li.angles[0]); a++)
                            fprintf(f, "lsample %d %d %u %u %u %u %.9g\n", l, fc, j, k, a, b,
                                    (double)vxt_sample_at(t, l, fc, j, k, a, b));
    }
}

/* vxt_lookup_dir at random face points and directions. */
static void write_lookups(FILE *f, const vxt_texture *t, const vxt_info *in, uint64_t *rng) {
    for (int i = 0; i < 40; i++) {
        int fc = i % 6;
        double u = test_uniform(rng) * in->faces[fc].extent[0],
               v = test_uniform(rng) * in->faces[fc].extent[1];
        double d[3] = {2 * test_uniform(rng) - 1, 2 * test_uniform(rng) - 1, 0.05 + test_uniform(rng)};
        fprintf(f, "lookup %d %.17g %.17g %.17g %.17g %.17g %.9g\n", fc, u, v, d[0], d[1], d[2],
                (double)vxt_lookup_dir(t, fc, u, v, d));
    }
}

/* vxt_trace and vxt_trace_level on random lines, in world space. */
static void write_traces(FILE *f, const vxt_texture *t, const vxt_info *in, uint64_t *rng) {
    for (int i = 0; i < 40; i++) {
        double o[3], d[3], c[3];
        double lo[3], hi[3];
        for (int k = 0; k < 3; k++) {
            lo[k] = in->box_min[k];
            hi[k] = in->box_max[k];
        }
        vxt_random_line(rng, lo, hi, o, d);
        /* into world space */
        for (int r = 0; r < 3; r++) {
            const double *m = in->object_to_world;
            c[r] = m[4 * r] * o[0] + m[4 * r + 1] * o[1] + m[4 * r + 2] * o[2] + m[4 * r + 3];
        }
        double wd[3];
        for (int r = 0; r < 3; r++) {
            const double *m = in->object_to_world;
            wd[r] = m[4 * r] * d[0] + m[4 * r + 1] * d[1] + m[4 * r + 2] * d[2];
        }
        fprintf(f, "trace %.17g %.17g %.17g %.17g %.17g %.17g %.9g\n", c[0], c[1], c[2], wd[0], wd[1], wd[2],
                vxt_trace(t, c, wd, NULL));
        if (in->level_count > 1 && i < 20) {
            double lev = (i % 4) * 0.5 * (in->level_count - 1) / 1.5; /* 0 .. top, halves included */
            fprintf(f, "trace_level %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.9g\n", lev, c[0], c[1], c[2],
                    wd[0], wd[1], wd[2], vxt_trace_level(t, c, wd, lev, NULL));
        }
    }
}

/* The decoded sketch and light volume, and shadow rays toward the light. */
static void write_grids(FILE *f, const vxt_texture *t, const vxt_info *in, uint64_t *rng) {
    if (in->sketch_nodes[0]) {
        const uint32_t *n = in->sketch_nodes;
        fprintf(f, "sketch %u %u %u %.17g\n", n[0], n[1], n[2], in->sketch_scale);
        grid_lines(f, t, in, n, "snode", vxt_sketch_density);
    }
    if (in->light_nodes[0]) {
        const uint32_t *n = in->light_nodes;
        const double *L = in->light_dir;
        fprintf(f, "light %u %u %u %.17g %.17g %.17g\n", n[0], n[1], n[2], L[0], L[1], L[2]);
        grid_lines(f, t, in, n, "lnode", vxt_light_transmittance);
        /* world rays: the point through the object-to-world map, L through its linear part */
        const double *m = in->object_to_world;
        double wl[3];
        for (int r = 0; r < 3; r++)
            wl[r] = m[4 * r] * L[0] + m[4 * r + 1] * L[1] + m[4 * r + 2] * L[2];
        for (int i = 0; i < 40; i++) {
            double o[3], w[3];
            for (int a = 0; a < 3; a++)
                o[a] = in->box_min[a] + (in->box_max[a] - in->box_min[a]) * (0.02 + 0.96 * test_uniform(rng));
            for (int r = 0; r < 3; r++)
                w[r] = m[4 * r] * o[0] + m[4 * r + 1] * o[1] + m[4 * r + 2] * o[2] + m[4 * r + 3];
            fprintf(f, "shadow %.17g %.17g %.17g %.9g\n", w[0], w[1], w[2], vxt_trace(t, w, wl, NULL));
        }
    }
}

/* The radiance tables' recorded light and lit view rays (format-spec 16):
 * vxt_trace's radiance, R G B.  A separate generator, so that the other rows
 * of a file stay as they were. */
static void write_radiance(FILE *f, const vxt_texture *t, const vxt_info *in) {
    if (!in->radiance) return;
    const double *c = in->light_color, *a = in->albedo;
    fprintf(f, "radiance %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", c[0], c[1], c[2], a[0], a[1], a[2],
            in->phase_g);
    if (in->emission) /* the colour only where the file records one (block version 2) */
        fprintf(f,
                in->emission_color[0] != 1 || in->emission_color[1] != 1 || in->emission_color[2] != 1
                    ? "emission %.17g %s %.17g %.17g %.17g\n"
                    : "emission %.17g %s\n",
                in->emission_scale, in->emission_name, in->emission_color[0], in->emission_color[1],
                in->emission_color[2]);
    uint64_t rng = 16;
    for (int i = 0; i < 40; i++) {
        double o[3], d[3];
        vxt_random_view_ray(&rng, in->box_min, in->box_max, o, d);
        vxt_hit h = {.struct_size = sizeof h};
        vxt_trace(t, o, d, &h);
        if (!(h.flags & VXT_HIT_RADIANCE)) continue;
        fprintf(f, "lit %.17g %.17g %.17g %.17g %.17g %.17g %.9g %.9g %.9g\n", o[0], o[1], o[2], d[0], d[1],
                d[2], h.radiance[0], h.radiance[1], h.radiance[2]);
    }
}

/* vxt_trace_segment: both ends inside, one outside, on a face plane. */
static void write_segments(FILE *f, const vxt_texture *t, const vxt_info *in, uint64_t *rng) {
    if (in->profiles || in->sketch_nodes[0]) {
        if (in->profiles) fprintf(f, "profiles 1\n");
        for (int i = 0; i < 60; i++) { /* both ends inside, one outside, on a face plane */
            double a[3], b[3];
            for (int k = 0; k < 3; k++) {
                double w = in->box_max[k] - in->box_min[k];
                a[k] = in->box_min[k] +
                       w * (test_uniform(rng) * (i % 3 == 1 ? 1.6 : 1.0) - (i % 3 == 1 ? 0.3 : 0));
                b[k] = in->box_min[k] + w * test_uniform(rng);
            }
            if (i % 3 == 2) a[0] = b[0] = in->box_min[0];
            fprintf(f, "segment %.17g %.17g %.17g %.17g %.17g %.17g %.9g\n", a[0], a[1], a[2], b[0], b[1],
                    b[2], vxt_trace_segment(t, a, b, NULL));
        }
    }
}

/* Rays whose origin is inside the box (section 7.4's estimate, or the sketch's
 * or profiles' share), in world space: their own row kind, from their own
 * stream of random numbers so the rows above keep theirs. */
static void write_inside(FILE *f, const vxt_texture *t, const vxt_info *in) {
    uint64_t rng = 77;
    const double *m = in->object_to_world;
    for (int i = 0; i < 20; i++) {
        double o[3], d[3], c[3], wd[3];
        for (int k = 0; k < 3; k++)
            o[k] = in->box_min[k] + (0.1 + 0.8 * test_uniform(&rng)) * (in->box_max[k] - in->box_min[k]);
        for (int k = 0; k < 3; k++)
            d[k] = 2 * test_uniform(&rng) - 1;
        for (int r = 0; r < 3; r++) {
            c[r] = m[4 * r] * o[0] + m[4 * r + 1] * o[1] + m[4 * r + 2] * o[2] + m[4 * r + 3];
            wd[r] = m[4 * r] * d[0] + m[4 * r + 1] * d[1] + m[4 * r + 2] * d[2];
        }
        fprintf(f, "trace_inside %.17g %.17g %.17g %.17g %.17g %.17g %.9g\n", c[0], c[1], c[2], wd[0], wd[1],
                wd[2], vxt_trace(t, c, wd, NULL));
    }
}

static void write_expected(const vxt_texture *t, const char *dir, const char *name, const char *what) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s.expected", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) {
        perror(path);
        exit(1);
    }
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    uint64_t rng = 2024;
    write_header(f, t, &in, name, what);
    write_samples(f, t, &in);
    write_lookups(f, t, &in, &rng);
    write_traces(f, t, &in, &rng);
    write_grids(f, t, &in, &rng);
    write_segments(f, t, &in, &rng);
    write_radiance(f, t, &in);
    write_inside(f, t, &in);
    fclose(f);
}

static const char *only; /* make_vectors DIR NAME: write that vector alone */

static void emit(vxt_texture *t, const char *dir, const char *name, const char *what) {
    if (only && strcmp(only, name)) return;
    char path[512];
    snprintf(path, sizeof path, "%s/%s.vxt", dir, name);
    vxt_diag d;
    if (vxt_write_file(t, path, &d) != VXT_OK) {
        fprintf(stderr, "%s\n", d.message);
        exit(1);
    }
    /* expected values come from what a reader decodes, not from memory */
    vxt_texture *r = NULL;
    if (vxt_open_file(path, NULL, &r, &d) != VXT_OK) {
        fprintf(stderr, "%s\n", d.message);
        exit(1);
    }
    write_expected(r, dir, name, what);
    vxt_texture_free(r);
}

static vxt_texture *bake(const vxt_scene *s, int cells, int angles, vxt_param p, vxt_sample_type ty, int tile,
                         int levels, vxt_interp interp) {
    vxt_texture *t = test_bake_tiled(s, cells, angles, p, ty, 1, VXT_LAYOUT_NODES, tile);
    if (vxt_texture_build_levels(t, levels, NULL) != VXT_OK) abort();
    vxt_texture_set_interp(t, interp);
    vxt_texture_set_meta(t, "vxt:tool", "make_vectors");
    return t;
}

/* Bake s with o, tag it as this tool's and emit it as vector `name`. */
static void emit_baked(const vxt_scene *s, const vxt_bake_options *o, const char *dir, const char *name,
                       const char *what) {
    if (only && strcmp(only, name)) return;
    vxt_texture *t = test_bake_with(s, o);
    vxt_texture_set_meta(t, "vxt:tool", "make_vectors");
    emit(t, dir, name, what);
    vxt_texture_free(t);
}

/* A damaged copy of a good vector and the error a reader must report. */
static void emit_bad(const char *dir, const char *from, const char *name, long flip_at, long truncate_to,
                     vxt_result want, const char *what) {
    if (only && strcmp(only, name)) return;
    char path[512];
    snprintf(path, sizeof path, "%s/%s.vxt", dir, from);
    FILE *f = fopen(path, "rb");
    if (!f) exit(1);
    static unsigned char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    if (flip_at < 0) flip_at += (long)n;
    if (flip_at >= 0) buf[flip_at] ^= 0x10;
    if (truncate_to >= 0) n = (size_t)truncate_to;
    snprintf(path, sizeof path, "%s/%s.vxt", dir, name);
    f = fopen(path, "wb");
    fwrite(buf, 1, n, f);
    fclose(f);
    snprintf(path, sizeof path, "%s/%s.expected", dir, name);
    f = fopen(path, "w");
    fprintf(f, "# %s.vxt: %s\nerror %d %s\n", name, what, (int)want, vxt_strerror(want));
    fclose(f);
}

/* The cloud's per-face vectors: flat, float16, quadtree (both metrics), lines once. */
static void face_vectors(const vxt_scene *s, const char *dir) {
    vxt_texture *t = bake(s, 2, 3, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1, 2, VXT_INTERP_BILINEAR);
    emit(t, dir, "hemioct-f32",
         "12-Gaussian cloud, unit box, 2x2 cells, 3x3 hemi-oct directions, float32, 1-cell tiles, "
         "2 levels (level 1: 1 cell, 2x2 directions), bilinear");
    vxt_texture_free(t);
    t = bake(s, 3, 5, VXT_PARAM_PAPER, VXT_SAMPLE_F16, 2, 0, VXT_INTERP_CUBIC);
    emit(t, dir, "paper-f16",
         "12-Gaussian cloud, unit box, 3x3 cells, 5x5 paper (alpha, beta) directions (45 deg steps), "
         "float16, 2-cell tiles, default levels (2), Catmull-Rom over directions");
    vxt_texture_free(t);
    t = bake(s, 3, 9, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 2, 3, VXT_INTERP_CUBIC);
    vxt_texture_set_error_budget(t, VXT_ERROR_TRANSMITTANCE, 0.01);
    emit(t, dir, "quadtree-t",
         "12-Gaussian cloud, unit box, 3 cells (4x4 nodes), 9x9 hemi-oct directions, quadtree tables coding "
         "opacity (codec 3) within 0.01 in transmittance, 2-sample tiles, 3 levels (9, 5, 3 directions), "
         "Catmull-Rom over directions");
    vxt_texture_free(t);
    t = bake(s, 3, 9, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 2, 2, VXT_INTERP_BILINEAR);
    vxt_texture_set_error_budget(t, VXT_ERROR_TAU, 0.02);
    emit(t, dir, "quadtree-tau",
         "12-Gaussian cloud, unit box, 3 cells (4x4 nodes), 9x9 hemi-oct directions, quadtree tables coding "
         "tau (codec 2) within 0.02 in optical depth, 2-sample tiles, 2 levels, bilinear");
    vxt_texture_free(t);
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_HEMIOCT, 3, 9, 2); /* per-face tables */
    o.levels = 2;
    o.threads = 1;
    o.lines_once = 1;
    emit_baked(
        s, &o, dir, "lines-once",
        "12-Gaussian cloud, unit box, 3 cells (4x4 nodes), 9x9 hemi-oct directions, float32, each line "
        "stored once (required feature bit 0: the +x face all 0, the y and z faces 0 where d.x < 0 "
        "beyond the margin), Catmull-Rom, 2-sample tiles, 2 levels");
}

/* The cloud's face-pair vectors: float32, codec 5, profiles, sketch, light. */
static void pairs_vectors(const vxt_scene *s, const char *dir) {
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_PAIRS, 3, 0, 2);
    o.threads = 1;
    emit_baked(
        s, &o, dir, "pairs-f32",
        "12-Gaussian cloud, unit box, face-pair tables (section 4.4), 3 cells (4x4 nodes), float32, "
        "Catmull-Rom with extrapolated borders over entry and exit nodes, 2-sample tiles, default levels "
        "(2: 3x3 nodes at level 1)");
    o.cells = 4;
    o.max_error = 0.005;
    o.error_metric = VXT_ERROR_TRANSMITTANCE; /* as written before metric 2 (1.6) was the default */
    o.interp = VXT_INTERP_BILINEAR;
    /* pairs-quant (the same with codec 4) was written by an earlier build,
     * whose encoder wrote codec 4; this one writes codec 5, so that file
     * is kept as it is and not rewritten here */
    emit_baked(s, &o, dir, "pairs-rc",
               "12-Gaussian cloud, unit box, face-pair tables, 4 cells (5x5 nodes), codec 5 (section 6.5) "
               "within 0.005 in transmittance, quadrilinear, 2-sample tiles, default levels (2)");
    o.cells = 2; /* under the fuzzers' 64 KiB inputs */
    o.max_error = 0;
    o.interp = VXT_INTERP_CUBIC;
    o.profiles = 1;
    emit_baked(
        s, &o, dir, "pairs-profiles",
        "12-Gaussian cloud, unit box, face-pair tables, 2 cells (3x3 nodes), float32, Catmull-Rom, with "
        "depth profiles (section 13, version 1.3): up to 8 knots a line within 0.005 in tau, 2-sample "
        "tiles, one level");
    o.profiles = 0;
    o.sketch_cells = 4;
    emit_baked(
        s, &o, dir, "pairs-sketch",
        "12-Gaussian cloud, unit box, face-pair tables, 2 cells (3x3 nodes), float32, Catmull-Rom, with "
        "a density sketch of 5x5x5 nodes (section 14, version 1.5), 2-sample tiles, one level");
    o.sketch_cells = 0;
    o.light_cells = 4;
    o.light_dir[0] = 0.3;
    o.light_dir[1] = 0.9;
    o.light_dir[2] = 0.3;
    emit_baked(
        s, &o, dir, "pairs-light",
        "12-Gaussian cloud, unit box, face-pair tables, 2 cells (3x3 nodes), float32, Catmull-Rom, with "
        "a light volume of 5x5x5 nodes toward (0.3, 0.9, 0.3) (section 15, version 1.5), 2-sample tiles, "
        "one level");
    o.radiance = 1;
    o.phase_g = 0.3;
    o.albedo[0] = 0.9, o.albedo[1] = 0.8, o.albedo[2] = 0.7;
    o.light_color[1] = 0.5;
    emit_baked(
        s, &o, dir, "pairs-radiance",
        "12-Gaussian cloud, unit box, face-pair tables, 2 cells (3x3 nodes), float32, Catmull-Rom, the "
        "light volume of pairs-light and radiance tables of that light (section 16, version 1.7: "
        "encoding 1, 16-bit codes; colour 1 0.5 1, albedo 0.9 0.8 0.7, g 0.3), 2-sample tiles, one level");
    o.max_error = 0.05;
    o.error_metric = VXT_ERROR_TRANSMITTANCE;
    emit_baked(s, &o, dir, "pairs-radiance-coded",
               "pairs-radiance within 0.05 in transmittance: tau in codec 5, radiance tables in encoding 2 "
               "(codec 5 streams a tile within 0.00625), 2-sample tiles, one level");
    vxt_source glow;
    vxt_source_from_scene(s, &glow);
    o.max_error = 0;
    o.error_metric = VXT_ERROR_SCALES;
    o.emission = &glow;
    o.emission_scale = 0.25;
    o.emission_name = "cloud";
    emit_baked(s, &o, dir, "pairs-emission-codes",
               "pairs-radiance with emission tables (section 16.4, version 1.9: encoding 3, 16-bit codes of "
               "a power-of-two step a run) of the cloud's own density x 0.25, name 'cloud'; radiance rows "
               "include the emitted light, 2-sample tiles, one level");
    const double fire[3] = {1, 0.6, 0.2};
    memcpy(o.emission_color, fire, sizeof fire);
    emit_baked(s, &o, dir, "pairs-emission-color",
               "pairs-emission-codes with the emission coloured (1, 0.6, 0.2): the emis block's version 2 "
               "(section 16.4, version 1.9); lit rows add colour x emission");
    for (int c = 0; c < 3; c++)
        o.emission_color[c] = 1;
    if (!only || !strcmp(only, "pairs-emission")) { /* the same in encoding 1, float32 values */
        vxt_texture *t = test_bake_with(s, &o);
        t->rad->e_float32 = 1;
        vxt_texture_set_meta(t, "vxt:tool", "make_vectors");
        emit(t, dir, "pairs-emission",
             "pairs-radiance with emission tables (section 16.4, version 1.8: encoding 1, float32) of the "
             "cloud's own density x 0.25, name 'cloud'; radiance rows include the emitted light, 2-sample "
             "tiles, one level");
        vxt_texture_free(t);
    }
}

/* Rotate 90 deg about z, translate. */
static const double box_transform[12] = {0, -1, 0, 10, 1, 0, 0, 0, 0, 0, 1, -2};

/* Version 1.4's codec 5 predictors on the box scene, one vector each (the
 * encoder alone would choose per chunk): 8-sample tiles hold the 7 nodes
 * along x, so the cubic steps of 12 occur on entry axes too. */
static void predictor_vectors(const vxt_scene *s, vxt_bake_options o, const char *dir) {
    o.max_error = 0.005;
    o.error_metric = VXT_ERROR_TRANSMITTANCE;
    o.tile_cells = 8;
    o.levels = 1;
    static const struct {
        int predictor;
        const char *name, *what;
    } p14[] = {
        {10, "pairs-p10", "coarse to fine over the exit grid with both neighbours' surpluses"},
        {12, "pairs-p12", "coarse to fine over all four axes, cubic where four samples exist"},
        {13, "pairs-p13", "all four axes, linear along the entry axes, half the neighbours' surplus"},
        {16, "pairs-p16", "all four axes, cubic, the neighbours' whole surplus"},
        /* the rest of section 6.4's predictors, one vector each (added with libvxt 1.0) */
        {0, "pairs-p0", "the entry prediction from the previous spatial sample alone"},
        {1, "pairs-p1", "bit 0: plus the surplus of the previous value along x"},
        {2, "pairs-p2", "bit 1: the entry prediction a plane over the row, column and corner samples"},
        {4, "pairs-p4", "bit 2: plus the surplus of the value above along y"},
        {5, "pairs-p5", "bits 0 and 2: the block's 2D Lorenzo on the previous spatial sample"},
        {6, "pairs-p6", "bits 1 and 2: the planar entry prediction plus the surplus along y"},
        {8, "pairs-p8", "coarse to fine over the exit grid, no neighbour's surplus"},
        {11, "pairs-p11", "all four axes, linear along the entry axes, no surplus"},
        {14, "pairs-p14", "all four axes, cubic, half the neighbours' surplus"},
        {15, "pairs-p15", "all four axes, linear along the entry axes, the neighbours' whole surplus"}};
    for (int i = 0; i < (int)(sizeof p14 / sizeof p14[0]); i++) {
        if (only && strcmp(only, p14[i].name)) continue;
        vxt_texture *t = test_bake_with(s, &o);
        t->quant_only = p14[i].predictor + 1;
        vxt_texture_set_transform(t, box_transform);
        vxt_texture_set_meta(t, "vxt:tool", "make_vectors");
        char what[400];
        snprintf(what, sizeof what,
                 "the pairs-box tables (6 x 2 x 1 cells, quadrilinear, transform) in codec 5 within 0.005 "
                 "in transmittance, every chunk with predictor %d (version 1.4: %s), 8-sample tiles, one "
                 "level",
                 p14[i].predictor, p14[i].what);
        emit(t, dir, p14[i].name, what);
        vxt_texture_free(t);
    }
}

/* A non-cubic box with a transform: per-face, face pairs, the predictors. */
static void box_vectors(const char *dir) {
    vxt_scene *s = test_box_scene();
    vxt_texture *t = bake(s, 6, 3, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 4, 1, VXT_INTERP_BILINEAR);
    vxt_texture_set_transform(t, box_transform);
    vxt_texture_set_meta(t, "user:comment", "non-cubic box with a transform");
    emit(t, dir, "transform-box",
         "Gaussian + sphere in [-1,2]x[0,1]x[0,0.5], 6 cells on the long edge, 3x3 hemi-oct, object-to-world "
         "rotation + translation, metadata, one level");
    vxt_texture_free(t);
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_PAIRS, 6, 0, 4);
    o.threads = 1;
    o.interp = VXT_INTERP_BILINEAR;
    t = test_bake_with(s, &o);
    vxt_texture_set_transform(t, box_transform);
    vxt_texture_set_meta(t, "vxt:tool", "make_vectors");
    emit(t, dir, "pairs-box",
         "the transform-box scene as face-pair tables: 6 x 2 x 1 cells (nodes 7, 3, 2 along x, y, z), "
         "quadrilinear, object-to-world rotation + translation, default levels (3)");
    vxt_texture_free(t);
    predictor_vectors(s, o, dir);
    vxt_scene_free(s);
}

/* Version 1.6's metric 2 (section 6.6): a dense sphere whose chords reach
 * tau 16, so every branch of the map occurs. */
static void scales_vectors(const char *dir) {
    vxt_scene *s = test_dense_scene();
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_PAIRS, 3, 0, 2);
    o.threads = 1;
    o.levels = 1;
    o.max_error = 0.02;
    o.error_metric = VXT_ERROR_SCALES;
    emit_baked(s, &o, dir, "pairs-scales",
               "a sphere (radius 0.45, density 18) and a Gaussian (sigma 0.1, density 2) at the centre of "
               "the unit box, face-pair tables, 3 cells (4x4 nodes), codec 5 within 0.02 in metric 2 "
               "(section 6.6, version 1.6: every density scale in [1/4, 4]), Catmull-Rom, 2-sample tiles, "
               "one level");
    o.param = VXT_PARAM_HEMIOCT;
    o.angles = 9;
    o.interp = VXT_INTERP_BILINEAR;
    emit_baked(s, &o, dir, "quadtree-scales",
               "the pairs-scales scene as per-face tables, 3 cells (4x4 nodes), 9x9 hemi-oct directions, "
               "quadtree tables coding metric 2's map (codec 3 with metric 2, section 6.6, version 1.6) "
               "within 0.02, bilinear, 2-sample tiles, one level");
    vxt_scene_free(s);
}

/* The features no earlier vector had (added with libvxt 1.0): codec 0, the
 * centred layout, metric 1 and 4-byte words in codec 5, a light volume under a
 * transform; every vector written from now on also has trace_inside rows. */
static void conformance_vectors(const vxt_scene *cloud, const char *dir) {
    if (!only || !strcmp(only, "pairs-stored")) {
        vxt_bake_options o;
        test_options(&o, VXT_PARAM_PAIRS, 2, 0, 2);
        o.threads = 1;
        o.levels = 1;
        vxt_texture *t = test_bake_with(cloud, &o);
        t->stored_only = 1;
        vxt_texture_set_meta(t, "vxt:tool", "make_vectors");
        emit(t, dir, "pairs-stored",
             "12-Gaussian cloud, unit box, face-pair tables, 2 cells (3x3 nodes), float32, every chunk codec "
             "0 "
             "(stored, not deflated) with filter 1, Catmull-Rom, 2-sample tiles, one level");
        vxt_texture_free(t);
    }
    if (!only || !strcmp(only, "hemioct-centres")) {
        vxt_texture *t =
            test_bake_tiled(cloud, 3, 5, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1, VXT_LAYOUT_CENTRES, 2);
        if (vxt_texture_build_levels(t, 1, NULL) != VXT_OK) abort();
        vxt_texture_set_interp(t, VXT_INTERP_BILINEAR);
        vxt_texture_set_meta(t, "vxt:tool", "make_vectors");
        emit(t, dir, "hemioct-centres",
             "12-Gaussian cloud, unit box, 3x3 cells with samples at cell centres (layout 1, the paper's), "
             "5x5 hemi-oct directions, float32, bilinear, 2-sample tiles, one level");
        vxt_texture_free(t);
    }
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_PAIRS, 2, 0, 2);
    o.threads = 1;
    o.levels = 1;
    o.max_error = 2e-6;
    o.error_metric = VXT_ERROR_TAU;
    emit_baked(cloud, &o, dir, "pairs-tau-w4",
               "12-Gaussian cloud, unit box, face-pair tables, 2 cells (3x3 nodes), codec 5 within 2e-6 in "
               "optical depth (metric 1): steps so fine that the codes need 4-byte words, Catmull-Rom, "
               "2-sample tiles, one level");
    if (!only || !strcmp(only, "pairs-light-box")) {
        vxt_scene *s = test_box_scene();
        test_options(&o, VXT_PARAM_PAIRS, 6, 0, 4);
        o.threads = 1;
        o.levels = 1;
        o.interp = VXT_INTERP_BILINEAR;
        o.light_cells = 6;
        o.light_dir[0] = -0.4, o.light_dir[1] = 0.2, o.light_dir[2] = 0.9;
        vxt_texture *t = test_bake_with(s, &o);
        vxt_texture_set_transform(t, box_transform);
        vxt_texture_set_meta(t, "vxt:tool", "make_vectors");
        emit(
            t, dir, "pairs-light-box",
            "the pairs-box scene and transform with a light volume of 7x3x2 nodes toward (-0.4, 0.2, 0.9) in "
            "object space (section 15 under a transform: shadow rows are world rays), quadrilinear, one "
            "level");
        vxt_texture_free(t);
        vxt_scene_free(s);
    }
}

int main(int argc, char **argv) {
    if (argc != 2 && argc != 3) {
        fprintf(stderr, "usage: make_vectors DIR [NAME]\n");
        return 2;
    }
    const char *dir = argv[1];
    only = argc == 3 ? argv[2] : NULL;
    vxt_scene *s = test_cloud_scene();
    face_vectors(s, dir);
    pairs_vectors(s, dir);
    vxt_scene_free(s);
    box_vectors(dir);
    scales_vectors(dir);
    s = test_cloud_scene();
    conformance_vectors(s, dir);
    vxt_scene_free(s);
    emit_bad(dir, "hemioct-f32", "bad-chunk-crc", -5, -1, VXT_ERR_CRC,
             "hemioct-f32.vxt with bit 4 of its 5th-last byte (in the last chunk's zlib data) flipped");
    emit_bad(dir, "hemioct-f32", "bad-truncated", -1, 700, VXT_ERR_TRUNCATED,
             "the first 700 bytes of hemioct-f32.vxt (a download that stopped)");
    emit_bad(
        dir, "hemioct-f32", "bad-header-crc", 20, -1, VXT_ERR_CRC,
        "hemioct-f32.vxt with a bit of the header's required_features flipped (caught by the header CRC)");
    return 0;
}
