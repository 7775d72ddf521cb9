/* vxt export: a texture's decoded tables as a GPU-ready EXR (one part per
 * level, half float unless --float) and a JSON sidecar with the geometry
 * (docs/gpu.md). */
#include "exr_tables.h"
#include "tool.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void json_vec(FILE *f, const double *v, int n) {
    fputc('[', f);
    for (int i = 0; i < n; i++)
        fprintf(f, "%s%.17g", i ? ", " : "", v[i]);
    fputc(']', f);
}

static void json_level(FILE *f, const vxt_export_layout *L, vxt_sample_type type) {
    fprintf(f,
            "{\"part\": \"level%d\", \"level\": %d, \"width\": %u, \"height\": %u, \"layers\": %u, "
            "\"bytes\": %zu, \"angles\": [%u, %u], \"dir_scale\": %.17g, \"layer_faces\": [",
            L->level, L->level, L->width, L->height, L->layers, vxt_export_size(L, type), L->angles[0],
            L->angles[1], L->dir_scale);
    for (uint32_t p = 0; p < L->layers; p++)
        fprintf(f, "%s[%d, %d]", p ? ", " : "", L->layer_faces[p][0], L->layer_faces[p][1]);
    fprintf(f, "], \"faces\": [");
    for (int g = 0; g < 6; g++) {
        fprintf(f, "%s{\"grid\": [%u, %u], \"pos_scale\": ", g ? ", " : "", L->grid[g][0], L->grid[g][1]);
        json_vec(f, L->pos_scale[g], 2);
        fputc('}', f);
    }
    fprintf(f, "]}");
}

static int write_sidecar(FILE *f, const char *src, const char *image, const vxt_info *in,
                         const vxt_export_layout *lays, int n, int lit, vxt_sample_type type) {
    fprintf(f, "{\"source\": ");
    tool_json_str(f, src);
    fprintf(f, ", \"image\": ");
    tool_json_str(f, image);
    fprintf(f, ", \"channel\": \"tau\", \"sample\": \"%s\", ", type == VXT_SAMPLE_F16 ? "half" : "float");
    fprintf(f, "\"kind\": \"%s\", \"interp\": \"%s\", \"box_min\": ", vxt_param_name(in->param),
            vxt_interp_name(in->interp));
    json_vec(f, in->box_min, 3);
    fprintf(f, ", \"box_max\": ");
    json_vec(f, in->box_max, 3);
    fprintf(f, ", \"has_transform\": %s, \"world_to_object\": ", in->has_transform ? "true" : "false");
    json_vec(f, in->world_to_object, 12);
    fprintf(f,
            ", \"pos_bias\": %.17g, \"param_samples\": %u, \"lines_once\": %s, \"oblique_exits\": %s, "
            "\"levels\": [",
            lays[0].pos_bias, lays[0].param_samples, lays[0].lines_once ? "true" : "false",
            lays[0].oblique_exits ? "true" : "false");
    for (int i = 0; i < n; i++) {
        if (i) fprintf(f, ", ");
        json_level(f, &lays[i], type);
    }
    fprintf(f, "]");
    if (lit) { /* docs/gpu.md "Radiance" */
        fprintf(f, ", \"radiance\": {\"part\": \"radiance\", \"channels\": [\"radiance.f\", \"radiance.g\"], "
                   "\"level\": 0, \"light_dir\": ");
        json_vec(f, in->light_dir, 3);
        fprintf(f, ", \"light_color\": ");
        json_vec(f, in->light_color, 3);
        fprintf(f, ", \"albedo\": ");
        json_vec(f, in->albedo, 3);
        fprintf(f, ", \"phase_g\": %.17g}", in->phase_g);
    }
    if (lit && in->emission) { /* docs/gpu.md "Emission" */
        fprintf(f,
                ", \"emission\": {\"part\": \"emission\", \"channels\": [\"emission.f\", \"emission.g\"], "
                "\"level\": 0, \"scale\": %.17g, \"color\": ",
                in->emission_scale);
        json_vec(f, in->emission_color, 3);
        fprintf(f, ", \"name\": ");
        tool_json_str(f, in->emission_name);
        fprintf(f, "}");
    }
    fprintf(f, "}\n");
    return ferror(f) ? -1 : 0;
}

/* The sidecar beside the image: the .exr name with .json. */
static char *sidecar_name(const char *out) {
    size_t n = strlen(out);
    char *s = malloc(n + 6);
    if (!s) return NULL;
    memcpy(s, out, n + 1);
    if (n > 4 && !strcmp(s + n - 4, ".exr")) s[n - 4] = 0;
    strcat(s, ".json");
    return s;
}

static int parse_level(const char *s, void *dst) {
    if (!strcmp(s, "all")) {
        *(int *)dst = -1;
        return 0;
    }
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < 0 || v > 15) return -1;
    *(int *)dst = (int)v;
    return 0;
}

/* Each exported level's layout and samples; 0, or 1 with the message printed. */
static int export_levels(const vxt_texture *t, const char *path, int first, int count, vxt_sample_type type,
                         vxt_export_layout *lays, vxt_tool_table_part *parts) {
    for (int i = 0; i < count; i++) {
        vxt_diag d;
        vxt_result r = vxt_export_layout_of(t, first + i, &lays[i], &d);
        size_t bytes = r == VXT_OK ? vxt_export_size(&lays[i], type) : 0;
        void *px = bytes ? malloc(bytes) : NULL;
        if (r == VXT_OK && !px) {
            fprintf(stderr, "%s: %s: level %d: out of memory for %zu bytes\n", prog, path, first + i, bytes);
            return 1;
        }
        if (r == VXT_OK) r = vxt_export_tables(t, first + i, type, px, bytes, &d);
        if (r != VXT_OK) {
            fprintf(stderr, "%s: %s: %s (%s)\n", prog, path, d.message, vxt_strerror(r));
            free(px);
            return 1;
        }
        parts[i].layout = &lays[i];
        parts[i].type = type;
        parts[i].pixels = px;
    }
    return 0;
}

/* The radiance (or emission: `name`) tables (level 0's layout) as the two
 * planes of one more part; 0, or 1 with the message printed. */
static int export_radiance(const vxt_texture *t, const char *path, vxt_sample_type type,
                           const vxt_export_layout *lay0, const char *name, vxt_tool_table_part *part) {
    size_t plane = vxt_export_size(lay0, type), bpe = type == VXT_SAMPLE_F16 ? 2 : 4;
    unsigned char *rg = malloc(2 * plane), *f = malloc(plane), *g = malloc(plane);
    vxt_diag d;
    vxt_result r = !rg || !f || !g             ? VXT_ERR_NOMEM
                   : !strcmp(name, "emission") ? vxt_export_emission(t, type, rg, 2 * plane, &d)
                                               : vxt_export_radiance(t, type, rg, 2 * plane, &d);
    if (r != VXT_OK) {
        fprintf(stderr, "%s: %s: %s: %s (%s)\n", prog, path, name,
                r == VXT_ERR_NOMEM ? "out of memory" : d.message, vxt_strerror(r));
        free(rg), free(f), free(g);
        return 1;
    }
    for (size_t i = 0; i < plane / bpe; i++) {
        memcpy(f + i * bpe, rg + 2 * i * bpe, bpe);
        memcpy(g + i * bpe, rg + (2 * i + 1) * bpe, bpe);
    }
    free(rg);
    part->layout = lay0;
    part->type = type;
    part->pixels = f;
    part->toward_g = g;
    part->name = name;
    return 0;
}

static int write_outputs(const char *path, const char *out, const char *json, const vxt_info *in,
                         const vxt_export_layout *lays, const vxt_tool_table_part *parts, int count, int lit,
                         vxt_sample_type type) {
    char err[512], tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", json, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f || write_sidecar(f, path, out, in, lays, count, lit, type) != 0 || fclose(f) != 0) {
        fprintf(stderr, "%s: %s: cannot write the sidecar\n", prog, json);
        unlink(tmp);
        return 1;
    }
    if (vxt_tool_write_table_exr(out, in, count + lit, parts, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        unlink(tmp);
        return 1;
    }
    if (rename(tmp, json) != 0) {
        fprintf(stderr, "%s: %s: cannot rename the sidecar into place\n", prog, json);
        unlink(tmp);
        unlink(out);
        return 1;
    }
    return 0;
}

int cmd_export(int argc, char **argv) {
    const char *path = NULL, *out = NULL, *json = NULL;
    int level = 0, fl = 0;
    const opt opts[] = {
        {"-o", "--output", OPT_STRING, &out, 0, 0, 0, NULL, NULL, NULL},
        {"--level", NULL, OPT_CHOICE, &level, 0, 0, 0, NULL, parse_level, "a level number or 'all'"},
        {"--float", NULL, OPT_SET, &fl, 0, 0, 1, NULL, NULL, NULL},
        {"--json", NULL, OPT_STRING, &json, 0, 0, 0, NULL, NULL, NULL}};
    parse_args("export", argc, argv, opts, sizeof opts / sizeof *opts, NULL, &path, 1);
    if (!path || !out) die_usage("%s", "usage: vxt export FILE.vxt -o TABLES.exr [--level L|all] [--float]");
    size_t n = strlen(out);
    if (n < 5 || strcmp(out + n - 4, ".exr"))
        die_usage("export writes an OpenEXR image (.exr), not '%s'", out);
    char *side = json ? NULL : sidecar_name(out);
    if (!json) json = side;
    char err[512];
    if (!json || tool_check_output(out, err, sizeof err) != 0 ||
        tool_check_output(json, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, json ? err : "out of memory");
        free(side);
        return 1;
    }
    vxt_texture *t = open_or_die(path, 0); /* every chunk decoded and checked before anything is written */
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    if (level >= in.level_count) {
        fprintf(stderr, "%s: %s has levels 0..%d, not %d\n", prog, path, in.level_count - 1, level);
        vxt_texture_free(t);
        free(side);
        return 1;
    }
    int first = level < 0 ? 0 : level, count = level < 0 ? in.level_count : 1;
    vxt_sample_type type = fl ? VXT_SAMPLE_F32 : VXT_SAMPLE_F16;
    vxt_export_layout lays[16];
    memset(lays, 0, sizeof lays);  /* struct_size 0: the 1.0 size */
    vxt_tool_table_part parts[18]; /* the levels, then the radiance and emission tables */
    memset(parts, 0, sizeof parts);
    int lit = in.radiance && first == 0; /* radiance tables have level 0 alone */
    int extra = lit + (lit && in.emission);
    int rc = export_levels(t, path, first, count, type, lays, parts);
    if (!rc && lit) rc = export_radiance(t, path, type, &lays[0], "radiance", &parts[count]);
    if (!rc && extra > 1) rc = export_radiance(t, path, type, &lays[0], "emission", &parts[count + 1]);
    if (!rc) rc = write_outputs(path, out, json, &in, lays, parts, count, extra, type);
    size_t total = 0;
    for (int i = 0; i < count + extra; i++) {
        if (parts[i].pixels) total += vxt_export_size(parts[i].layout, type) * (parts[i].toward_g ? 2 : 1);
        free((void *)parts[i].pixels);
        free((void *)parts[i].toward_g);
    }
    if (!rc)
        printf(
            "%s: %d level%s, %u layers of %u x %u at level %d%s, %s, %zu bytes of tables; geometry in %s\n",
            out, count, count > 1 ? "s" : "", lays[0].layers, lays[0].width, lays[0].height, first,
            extra > 1 ? ", radiance and emission (parts radiance, emission)"
            : lit     ? ", radiance (part radiance)"
                      : "",
            fl ? "float" : "half", total, json);
    vxt_texture_free(t);
    free(side);
    return rc;
}
