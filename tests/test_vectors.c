/* Every file in format-spec/vectors decodes to the values in its .expected
 * (or fails with the error it names). */
#include "codec.h"
#include "internal.h"
#include "quant.h"
#include "testutil.h"

#include <dirent.h>

/* What a vector's lines found: counts of each kind checked, mismatches. */
typedef struct vcheck {
    const vxt_texture *t;
    vxt_info in;
    long samples, lookups, traces, lsamples, ltraces, segments, snodes, lnodes, shadows, lits, inside, bad,
        emission;
    int want_levels, have_interp;
} vcheck;

static int near_rel(double got, double want) {
    return fabs(got - want) <= 1e-5 * (1 + want);
}

/* The object-space point of grid node ix of a grid of n nodes over the box. */
static void grid_node(const vxt_info *in, const uint32_t n[3], const uint32_t ix[3], double p[3]) {
    for (int q = 0; q < 3; q++)
        p[q] = in->box_min[q] + (in->box_max[q] - in->box_min[q]) * ix[q] / (n[q] - 1);
}

/* Table samples, lookups and traces: 1 if the line was one. */
static int table_line(vcheck *c, const char *line) {
    int fc, lv;
    unsigned j, k, a, b;
    double v, u, vv, x[6];
    const vxt_texture *t = c->t;
    if (sscanf(line, "lsample %d %d %u %u %u %u %lf", &lv, &fc, &j, &k, &a, &b, &v) == 7) {
        c->lsamples++;
        c->bad += (double)vxt_sample_at(t, lv, fc, j, k, a, b) != (double)(float)v;
    } else if (sscanf(line, "trace_level %lf %lf %lf %lf %lf %lf %lf %lf", &u, &x[0], &x[1], &x[2], &x[3],
                      &x[4], &x[5], &v) == 8) {
        c->ltraces++;
        c->bad += !near_rel(vxt_trace_level(t, x, x + 3, u, NULL), v);
    } else if (sscanf(line, "levels %d", &c->want_levels) == 1) {
        c->bad += c->want_levels != c->in.level_count;
    } else if (sscanf(line, "sample %d %u %u %u %u %lf", &fc, &j, &k, &a, &b, &v) == 6) {
        c->samples++;
        c->bad += (double)vxt_sample(t, fc, j, k, a, b) != (double)(float)v;
    } else if (sscanf(line, "lookup %d %lf %lf %lf %lf %lf %lf", &fc, &u, &vv, &x[0], &x[1], &x[2], &v) ==
               7) {
        c->lookups++;
        c->bad += !near_rel(vxt_lookup_dir(t, fc, u, vv, x), v);
    } else if (sscanf(line, "trace_inside %lf %lf %lf %lf %lf %lf %lf", &x[0], &x[1], &x[2], &x[3], &x[4],
                      &x[5], &v) == 7) {
        vxt_hit h = {.struct_size = sizeof h};
        c->inside++;
        c->bad += !near_rel(vxt_trace(t, x, x + 3, &h), v) || !(h.flags & VXT_HIT_INSIDE);
    } else if (sscanf(line, "trace %lf %lf %lf %lf %lf %lf %lf", &x[0], &x[1], &x[2], &x[3], &x[4], &x[5],
                      &v) == 7) {
        c->traces++;
        c->bad += !near_rel(vxt_trace(t, x, x + 3, NULL), v);
    } else {
        return 0;
    }
    return 1;
}

/* Segments, the sketch, the light volume, profiles: 1 if the line was one. */
static int feature_line(vcheck *c, const char *line) {
    char name[64];
    uint32_t ix[3];
    double v, x[6], p[3];
    const vxt_info *in = &c->in;
    if (sscanf(line, "segment %lf %lf %lf %lf %lf %lf %lf", &x[0], &x[1], &x[2], &x[3], &x[4], &x[5], &v) ==
        7) {
        c->segments++;
        c->bad += !near_rel(vxt_trace_segment(c->t, x, x + 3, NULL), v);
    } else if (sscanf(line, "sketch %u %u %u %lf", &ix[0], &ix[1], &ix[2], &v) == 4) {
        c->bad += memcmp(ix, in->sketch_nodes, sizeof ix) || v != in->sketch_scale;
    } else if (sscanf(line, "snode %u %u %u %lf", &ix[0], &ix[1], &ix[2], &v) == 4) {
        c->snodes++;
        if (in->sketch_nodes[0]) grid_node(in, in->sketch_nodes, ix, p);
        c->bad += !in->sketch_nodes[0] || fabs(vxt_sketch_density(c->t, p) - v) > 1e-6 * (1 + v);
    } else if (sscanf(line, "light %u %u %u %lf %lf %lf", &ix[0], &ix[1], &ix[2], &x[0], &x[1], &x[2]) == 6) {
        c->bad += memcmp(ix, in->light_nodes, sizeof ix) || memcmp(x, in->light_dir, sizeof in->light_dir);
    } else if (sscanf(line, "lnode %u %u %u %lf", &ix[0], &ix[1], &ix[2], &v) == 4) {
        c->lnodes++;
        if (in->light_nodes[0]) grid_node(in, in->light_nodes, ix, p);
        c->bad += !in->light_nodes[0] || fabs(vxt_light_transmittance(c->t, p) - v) > 1e-6;
    } else if (sscanf(line, "shadow %lf %lf %lf %lf", &x[0], &x[1], &x[2], &v) == 4) {
        c->shadows++;
        vxt_hit h = {.struct_size = sizeof h};
        const double *m = in->object_to_world, *L = in->light_dir;
        double wl[3]; /* L is object space: the world ray runs along its image */
        for (int r = 0; r < 3; r++)
            wl[r] = m[4 * r] * L[0] + m[4 * r + 1] * L[1] + m[4 * r + 2] * L[2];
        c->bad += !near_rel(vxt_trace(c->t, x, wl, &h), v) || !(h.flags & VXT_HIT_LIGHT);
    } else if (sscanf(line, "radiance %lf %lf %lf %lf %lf %lf %lf", &x[0], &x[1], &x[2], &x[3], &x[4], &x[5],
                      &v) == 7) {
        c->bad += !in->radiance || memcmp(x, in->light_color, sizeof in->light_color) ||
                  memcmp(x + 3, in->albedo, sizeof in->albedo) || v != in->phase_g;
    } else if (sscanf(line, "emission %lf %63s", &v, name) == 2) {
        double rgb[3] = {1, 1, 1}; /* optional: white unless the line gives a colour */
        sscanf(line, "emission %*f %*s %lf %lf %lf", &rgb[0], &rgb[1], &rgb[2]);
        c->emission++;
        c->bad += !in->emission || v != in->emission_scale || strcmp(name, in->emission_name) ||
                  memcmp(rgb, in->emission_color, sizeof rgb);
    } else if (sscanf(line, "lit %lf %lf %lf %lf %lf %lf %lf %lf %lf", &x[0], &x[1], &x[2], &x[3], &x[4],
                      &x[5], &p[0], &p[1], &p[2]) == 9) {
        c->lits++;
        vxt_hit h = {.struct_size = sizeof h};
        vxt_trace(c->t, x, x + 3, &h);
        c->bad += !(h.flags & VXT_HIT_RADIANCE) || !near_rel(h.radiance[0], p[0]) ||
                  !near_rel(h.radiance[1], p[1]) || !near_rel(h.radiance[2], p[2]);
    } else if (sscanf(line, "profiles %u", &ix[0]) == 1) {
        c->bad += (int)ix[0] != in->profiles || !in->profiles_ready;
    } else {
        return 0;
    }
    return 1;
}

/* Container parameters and metadata. */
static void param_line(vcheck *c, const char *line) {
    int fc;
    unsigned a, b;
    char s1[256], s2[512];
    const vxt_info *in = &c->in;
    if (sscanf(line, "lines_once %u", &a) == 1) {
        c->bad += (int)a != in->lines_once;
    } else if (sscanf(line, "interp %255s", s1) == 1) {
        c->bad += strcmp(s1, in->interp == VXT_INTERP_CUBIC ? "cubic" : "bilinear") != 0;
        c->have_interp = 1;
    } else if (sscanf(line, "param %255s", s1) == 1) {
        c->bad += strcmp(s1, vxt_param_name(in->param)) != 0;
    } else if (sscanf(line, "angles %u %u", &a, &b) == 2) {
        c->bad += a != in->angles[0] || b != in->angles[1];
    } else if (sscanf(line, "cells %d %u %u", &fc, &a, &b) == 3) {
        c->bad += fc < 0 || fc > 5 || in->faces[fc].grid[0] != a || in->faces[fc].grid[1] != b;
    } else if (sscanf(line, "meta %255s %511[^\n]", s1, s2) == 2) {
        const char *m = vxt_texture_meta(c->t, s1);
        c->bad += !m || strcmp(m, s2);
    }
}

/* A decoded vector passes when nothing mismatched and every kind of line its
 * features call for was there. */
static int vector_passes(const vcheck *c) {
    const vxt_info *in = &c->in;
    long sketch = (long)in->sketch_nodes[0] * in->sketch_nodes[1] * in->sketch_nodes[2];
    long light = (long)in->light_nodes[0] * in->light_nodes[1] * in->light_nodes[2];
    return !c->bad && c->samples && c->lookups && c->traces && c->have_interp &&
           (c->want_levels <= 1 || (c->lsamples && c->ltraces)) && (!in->profiles || c->segments) &&
           (!sketch || (c->segments && c->snodes == sketch)) &&
           (!light || (c->shadows && c->lnodes == light)) && (!in->radiance || c->lits) &&
           (!in->emission || c->emission == 1);
}

/* What the vector set exercises, gathered over every vector that decodes: each
 * codec, filter, quantized word size, metric and predictor of the chunks (read
 * from the chunk headers in the files), each layout, sample type, table kind and
 * interpolation, and each feature; check_coverage fails on any the writer can
 * produce that no vector has (format-spec 11, "Conformance"). */
typedef struct coverage {
    unsigned codecs, filters, words, metrics, layouts, types, params, interps, features;
    uint32_t predictors;
    int levels, transform, light_transform, inside;
} coverage;
static coverage cover;

/* The 24-byte header of a codec 4 or 5 chunk (format-spec 6.4), from the file. */
static int quant_header(FILE *f, const vxt_chunk_info *ci, uint8_t h[24]) {
    uint8_t *stored = malloc(ci->stored_size ? ci->stored_size : 1);
    int ok = stored && fseek(f, (long)(ci->offset + VXT__CHUNK_LEADER), SEEK_SET) == 0 &&
             fread(stored, 1, ci->stored_size, f) == ci->stored_size;
    if (ok && ci->codec == 5) {
        memcpy(h, stored, 24);
    } else if (ok) {
        uLongf n = (uLongf)ci->raw_size;
        uint8_t *raw = malloc(n ? n : 1);
        ok = raw && uncompress(raw, &n, stored, (uLong)ci->stored_size) == Z_OK && n >= 24;
        if (ok) memcpy(h, raw, 24);
        free(raw);
    }
    free(stored);
    return ok;
}

static void record_coverage(const char *path, const vxt_texture *t, const vcheck *c) {
    const vxt_info *in = &c->in;
    cover.layouts |= 1u << in->layout;
    cover.types |= 1u << in->type;
    cover.params |= 1u << in->param;
    cover.interps |= 1u << in->interp;
    cover.levels |= in->level_count > 1;
    cover.transform |= in->has_transform;
    cover.light_transform |= in->has_transform && in->light_nodes[0];
    cover.inside += c->inside > 0;
    cover.features |= (in->lines_once ? 1u : 0) | (in->profiles ? 2u : 0) | (in->sketch_nodes[0] ? 4u : 0) |
                      (in->light_nodes[0] ? 8u : 0) | (in->radiance ? 16u : 0) | (in->emission ? 32u : 0);
    FILE *f = fopen(path, "rb");
    for (size_t i = 0; f && i < vxt_texture_chunk_count(t); i++) {
        vxt_chunk_info ci = {.struct_size = sizeof ci};
        uint8_t h[24];
        if (vxt_texture_chunk(t, i, &ci) != VXT_OK || ci.filter == VXT__FILTER_PROFILE) continue;
        cover.codecs |= 1u << ci.codec;
        cover.filters |= 1u << ci.filter;
        if ((ci.codec == 4 || ci.codec == 5) && quant_header(f, &ci, h)) {
            cover.metrics |= 1u << vxt__rd32(h + 16);
            cover.words |= 1u << h[20];
            cover.predictors |= 1u << h[21];
        }
    }
    if (f) fclose(f);
}

/* Each thing the writer can put in a file, and the vectors' set of it: the
 * codecs the library registers, the predictors and metrics its headers allow,
 * the optional bits it can set, so that one added there needs a vector here. */
static void check_coverage(void) {
    unsigned codecs = 0;
    for (uint32_t id = 0; id < 32; id++)
        if (vxt__codec_find(id)) codecs |= 1u << id;
    /* optional bit 0 (oblique exits, per-face files) is in nearly every per-face vector:
     * counted with lines stored once, the required bit, in the same mask */
    unsigned features = VXT__FEATURE_LINES_ONCE | (VXT__OPTIONAL_FEATURES_ALL & ~VXT__FEATURE_OBLIQUE_EXITS);
    const struct {
        const char *what;
        unsigned want;
    } need[] = {{"codecs", codecs},
                {"filters 0, 1", 0x3},
                {"codec 4/5 words 2, 4", 0x14},
                {"codec 4/5 metrics", (1u << (VXT_ERROR_SCALES + 1)) - 1},
                {"predictors", (1u << (VXT__QUANT_PREDICTOR_MAX + 1)) - 1},
                {"layouts 0, 1", 0x3},
                {"sample types 1, 2", 0x6},
                {"params 0-2", 0x7},
                {"interps 0, 1", 0x3},
                {"features: lines once, profiles, sketch, light, radiance, emission", features}};
    unsigned have[] = {cover.codecs,  cover.filters, cover.words,  cover.metrics, cover.predictors,
                       cover.layouts, cover.types,   cover.params, cover.interps, cover.features};
    for (size_t i = 0; i < sizeof need / sizeof need[0]; i++)
        if ((have[i] & need[i].want) != need[i].want) {
            fprintf(stderr, "vectors: %s: have 0x%x, missing 0x%x\n", need[i].what, have[i],
                    need[i].want & ~have[i]);
            test_failures++;
        }
    CHECK(cover.levels && cover.transform && cover.light_transform && cover.inside);
}

static int check_vector(const char *dir, const char *name) {
    char path[1024], epath[1024], line[1024];
    snprintf(path, sizeof path, "%s/%s.vxt", dir, name);
    snprintf(epath, sizeof epath, "%s/%s.expected", dir, name);
    FILE *f = fopen(epath, "r");
    if (!f) {
        fprintf(stderr, "%s: no .expected file\n", name);
        return 1;
    }
    vxt_texture *t = NULL;
    vxt_diag d;
    vxt_result r = vxt_open_file(path, NULL, &t, &d);
    vcheck c;
    memset(&c, 0, sizeof c);
    c.t = t;
    c.want_levels = 1;
    int want_error = -1;
    c.in.struct_size = sizeof c.in;
    if (t) vxt_texture_info(t, &c.in);
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#') continue;
        if (sscanf(line, "error %d", &want_error) == 1) continue;
        if (t && !table_line(&c, line) && !feature_line(&c, line)) param_line(&c, line);
    }
    fclose(f);
    int fail;
    if (want_error >= 0) {
        fail = (int)r != want_error;
        printf("%s: refused with %d (%s): %s\n", name, (int)r, vxt_strerror(r), r ? d.message : "");
    } else {
        fail = r != VXT_OK || !vector_passes(&c);
        if (!fail) record_coverage(path, t, &c);
        printf(
            "%s: %s, %s, %d levels, %ld samples (+%ld coarse), %ld lookups, %ld traces (+%ld at levels), %ld "
            "segments, %ld shadow rays, %ld mismatches\n",
            name, r == VXT_OK ? "decoded" : d.message,
            t && c.in.interp == VXT_INTERP_CUBIC ? "Catmull-Rom" : "bilinear", c.want_levels, c.samples,
            c.lsamples, c.lookups, c.traces, c.ltraces, c.segments, c.shadows, c.bad);
    }
    vxt_texture_free(t);
    return fail;
}

int main(void) {
    const char *dir = VXT_SOURCE_DIR "/format-spec/vectors";
    DIR *dp = opendir(dir);
    CHECK(dp != NULL);
    if (!dp) return test_report("test_vectors");
    int n = 0, good = 0, bad = 0;
    struct dirent *e;
    while ((e = readdir(dp))) {
        size_t l = strlen(e->d_name);
        if (l < 5 || strcmp(e->d_name + l - 4, ".vxt")) continue;
        char name[256];
        snprintf(name, sizeof name, "%.*s", (int)(l - 4), e->d_name);
        n++;
        if (check_vector(dir, name)) {
            fprintf(stderr, "vector %s FAILED\n", name);
            test_failures++;
        }
        if (!strncmp(name, "bad-", 4))
            bad++;
        else
            good++;
    }
    closedir(dp);
    CHECK(good >= 3 && bad >= 3);
    check_coverage();
    return test_report("test_vectors");
}
