/* vxt bake: a scene or a voxel grid into a .vxt file. */
#include "tool.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct progress_state {
    int tty;
    double start;
    int last;
} progress_state;

static int on_progress(void *user, double f) {
    progress_state *p = user;
    int pct = (int)(f * 100);
    if (!p->tty || pct == p->last) return 0;
    p->last = pct;
    int bar = pct * 40 / 100;
    double el = tool_now_s() - p->start;
    fprintf(stderr, "\rbaking [%.*s%*s] %3d%%  %.1fs", bar,
            "========================================", 40 - bar, "", pct, el);
    if (f >= 1) fputc('\n', stderr);
    return 0;
}

/* --max-error E bounds transmittance (at every density scale in [1/4, 4]
 * unless --error-metric says otherwise), --max-tau-error E optical depth. */
typedef struct bake_budget {
    vxt_bake_options *o;
    int tau, metric_given;
    vxt_error_metric metric;
} bake_budget;

static int parse_error_budget(const char *s, void *dst, int tau) {
    char *e;
    double v = strtod(s, &e);
    if (*e || e == s || !(v > 0) || !isfinite(v)) return -1;
    bake_budget *b = dst;
    b->o->max_error = v;
    b->tau = tau;
    return 0;
}
static int parse_max_error(const char *s, void *dst) {
    return parse_error_budget(s, dst, 0);
}
static int parse_max_tau_error(const char *s, void *dst) {
    return parse_error_budget(s, dst, 1);
}
static int parse_metric(const char *s, void *dst) {
    bake_budget *b = dst;
    b->metric_given = 1;
    return vxt_error_metric_from_name(s, &b->metric);
}
static int parse_layout(const char *s, void *dst) {
    if (!strcmp(s, "nodes"))
        *(vxt_layout *)dst = VXT_LAYOUT_NODES;
    else if (!strcmp(s, "centres") || !strcmp(s, "centers"))
        *(vxt_layout *)dst = VXT_LAYOUT_CENTRES;
    else
        return -1;
    return 0;
}
static int parse_interp(const char *s, void *dst) {
    return vxt_interp_from_name(s, dst);
}
static int parse_param(const char *s, void *dst) {
    return vxt_param_from_name(s, dst);
}

/* What the file was baked from: the vxt:source* and vxt:tool keys (the
 * library writes the vxt:bake.* ones). */
/* The vxt:source* and vxt:tool keys, in order, through `set` (a texture's or
 * a part's setter: a merged file gets what a whole bake gets). */
static vxt_result source_meta_with(vxt_result (*set)(void *, const char *, const char *), void *target,
                                   const char *scene_path, const input *in, const volume_args *va) {
    const char *base = strrchr(scene_path, '/');
    vxt_result r = set(target, "vxt:source", base ? base + 1 : scene_path);
    if (r == VXT_OK) r = set(target, "vxt:tool", "vxt " VXT_VERSION_STRING);
    if (r == VXT_OK) r = set(target, "vxt:source.kind", in->kind);
    if (r == VXT_OK && in->volume) {
        char buf[160];
        uint32_t dims[3];
        double sp[3];
        vxt_volume_grid(in->volume, dims, sp, NULL);
        snprintf(buf, sizeof buf, "%u %u %u spacing %g %g %g scale %g filter %s", dims[0], dims[1], dims[2],
                 sp[0], sp[1], sp[2], va->opt.scale,
                 va->opt.filter == VXT_FILTER_NEAREST ? "nearest" : "trilinear");
        r = set(target, "vxt:source.grid", buf);
    }
    return r;
}
static vxt_result set_texture_meta(void *t, const char *k, const char *v) {
    return vxt_texture_set_meta(t, k, v);
}
static vxt_result set_part_meta(void *p, const char *k, const char *v) {
    return vxt_part_set_meta(p, k, v);
}
static void source_meta(vxt_texture *t, const char *scene_path, const input *in, const volume_args *va) {
    source_meta_with(set_texture_meta, t, scene_path, in, va);
}
static vxt_result source_meta_part(vxt_part *p, const char *scene_path, const input *in,
                                   const volume_args *va) {
    return source_meta_with(set_part_meta, p, scene_path, in, va);
}

/* The one-line summary of a bake, and the resolution search's choice. */
static void report(const vxt_texture *t, const char *out, double el) {
    vxt_info info = {.struct_size = sizeof info};
    vxt_texture_info(t, &info);
    struct stat st;
    long long fsize = stat(out, &st) == 0 ? (long long)st.st_size : -1;
    char dirs[64] = "face-pair tables";
    if (info.param != VXT_PARAM_PAIRS)
        snprintf(dirs, sizeof dirs, "%u x %u directions (%s)", info.angles[0], info.angles[1],
                 param_name(info.param));
    printf("baked %s: %u x %u spatial samples on face 4, %s, %llu values, %lld bytes, %.2f s (%.3g rays/s)\n",
           out, info.faces[4].grid[0], info.faces[4].grid[1], dirs, (unsigned long long)info.value_count,
           fsize, el, (double)info.value_count / (el > 0 ? el : 1e-9));
    if (vxt_texture_meta(t, "vxt:auto.choice"))
        printf("auto resolution: %s; %s\n", vxt_texture_meta(t, "vxt:auto.choice"),
               vxt_texture_meta(t, "vxt:auto.measured"));
}

/* --part I/N: part I (0-based) of N */
typedef struct part_arg {
    long index, count;
} part_arg;

static int parse_part(const char *s, void *dst) {
    part_arg *p = dst;
    char *end;
    p->index = strtol(s, &end, 10);
    if (end == s || *end != '/') return -1;
    const char *c = end + 1;
    p->count = strtol(c, &end, 10);
    return end != c && !*end && p->count >= 1 && p->count <= 65536 && p->index >= 0 && p->index < p->count
               ? 0
               : -1;
}

/* vxt bake --part: the share, the source metadata and transform the whole bake
 * would get, written as a part file. */
static int bake_part(const vxt_source *src, const vxt_bake_options *o, const part_arg *pa, const char *out,
                     const char *scene_path, const input *in, const volume_args *va, int quiet) {
    vxt_part *p = NULL;
    vxt_diag d = {VXT_OK, "out of memory for metadata"};
    double t0 = tool_now_s();
    vxt_result r = vxt_bake_part(src, o, (uint32_t)pa->index, (uint32_t)pa->count, &p, &d);
    double el = tool_now_s() - t0;
    if (r == VXT_OK) r = source_meta_part(p, scene_path, in, va);
    double m[12];
    if (r == VXT_OK && in->volume && vxt_volume_transform(in->volume, m)) r = vxt_part_set_transform(p, m);
    if (r == VXT_OK) r = vxt_part_write_file(p, out, &d);
    if (r != VXT_OK) {
        fprintf(stderr, "%s: bake part %ld/%ld failed: %s\n", prog, pa->index, pa->count, d.message);
        vxt_part_free(p);
        return 1;
    }
    vxt_part_info pi = {.struct_size = sizeof pi};
    vxt_part_get_info(p, &pi);
    if (!quiet)
        printf("baked %s: part %u of %u, cells %llu .. %llu of %llu, %llu values, %.2f s\n", out, pi.index,
               pi.count, (unsigned long long)pi.cell_begin, (unsigned long long)pi.cell_end,
               (unsigned long long)pi.cell_count, (unsigned long long)pi.value_count, el);
    vxt_part_free(p);
    return 0;
}

/* The whole bake: source metadata and transform, the file, the summary. */
static int bake_whole(const vxt_source *src, const vxt_bake_options *o_in, const char *out,
                      const char *scene_path, const input *in, const volume_args *va, int quiet) {
    vxt_bake_options o = *o_in;
    if (o.auto_resolution && !quiet)
        fprintf(stderr, "choosing %s for p99 %s <= %g on held-out lines...\n",
                o.param == VXT_PARAM_PAIRS ? "the cells" : "cells and angles",
                o.error_metric == VXT_ERROR_TAU ? "|dtau|" : "|dT|", o.max_error);
    progress_state ps = {isatty(2) && !quiet, tool_now_s(), -1};
    o.progress = on_progress;
    o.progress_user = &ps;
    vxt_texture *t = NULL;
    vxt_diag d;
    double t0 = tool_now_s();
    vxt_result r = vxt_bake(src, &o, &t, &d);
    double el = tool_now_s() - t0;
    if (r != VXT_OK) {
        fprintf(stderr, "%s: bake failed: %s\n", prog, d.message);
        return 1;
    }
    source_meta(t, scene_path, in, va);
    double m[12];
    if (in->volume && vxt_volume_transform(in->volume, m)) /* a rotated grid keeps its place in the world */
        vxt_texture_set_transform(t, m);
    r = vxt_write_file(t, out, &d);
    if (r != VXT_OK) {
        fprintf(stderr, "%s: %s\n", prog, d.message);
        vxt_texture_free(t);
        return 1;
    }
    if (!quiet) report(t, out, el);
    vxt_texture_free(t);
    return 0;
}

/* A voxel grid baked as face pairs with neither --cells nor --max-error: one
 * cell per VOLUME_VOXELS_PER_CELL voxels along the box's longest edge (16 ..
 * 48: bake time grows as cells^4), coded within VOLUME_BUDGET.  Why: the node
 * grid sets a real volume's error, and at 16 cells (the scenes' default) the
 * Disney cloud was at p99 |dT| 0.26, worse than an 8-voxel march of its grid
 * (0.21); at 44 cells within 0.02 it is at 0.087, better than a 4-voxel march
 * (0.099), in 2.5 MB where float32 would take 91 (docs/tool.md). */
#define VOLUME_VOXELS_PER_CELL 3.5
#define VOLUME_MIN_CELLS       16
#define VOLUME_MAX_CELLS       48
#define VOLUME_BUDGET          0.02

static void volume_defaults(const input *in, const vxt_source *src, vxt_bake_options *o, int quiet) {
    uint32_t dims[3];
    double sp[3], voxels = 0;
    vxt_volume_grid(in->volume, dims, sp, NULL);
    for (int k = 0; k < 3; k++) {
        double n = (src->box_max[k] - src->box_min[k]) / sp[k];
        voxels = n > voxels ? n : voxels;
    }
    long c = lround(voxels / VOLUME_VOXELS_PER_CELL);
    o->cells = (int)(c < VOLUME_MIN_CELLS ? VOLUME_MIN_CELLS : c > VOLUME_MAX_CELLS ? VOLUME_MAX_CELLS : c);
    o->max_error = VOLUME_BUDGET;
    if (!quiet)
        printf("a voxel grid: %d cells (%.0f voxels along the longest edge / %g), codec budget %g "
               "(--cells and --max-error choose otherwise)\n",
               o->cells, voxels, VOLUME_VOXELS_PER_CELL, VOLUME_BUDGET);
}

/* Which flags the command line gave (the options' own values sit in vxt_bake_options). */
typedef struct bake_flags {
    int quiet, box, param, cells, angles, half, part, perr, light, lcells, albedo1, phase, escale, ecolor;
    double albedo;
    const char *emission; /* --emission GRID (a volume flag) */
    char emission_name[64];
} bake_flags;

/* --albedo takes one value (grey) or three (R G B): three numbers after it
 * become the internal --albedo-rgb, so the table parser sees one form each. */
static void albedo_forms(int argc, char **argv) {
    for (int i = 1; i + 3 < argc; i++) {
        if (strcmp(argv[i], "--albedo")) continue;
        int three = 1;
        for (int k = 1; k <= 3 && three; k++) {
            char *end;
            strtod(argv[i + k], &end);
            three = end != argv[i + k] && !*end;
        }
        if (three) argv[i] = "--albedo-rgb";
    }
}

/* --emission and its scale: with radiance, before any work (the grid itself
 * is read, or refused, with the input). */
static void settle_emission(const vxt_bake_options *o, const bake_flags *f) {
    if (f->emission && !o->radiance)
        die_usage("%s", "--emission is stored in the radiance tables: add --radiance (and --light DX DY DZ)");
    if (f->escale && !f->emission) die_usage("%s", "--emission-scale scales --emission GRID: name the grid");
    if (!(o->emission_scale > 0) || !isfinite(o->emission_scale))
        die_usage("%s", "--emission-scale: expected a finite value > 0");
    if (f->ecolor && !f->emission) die_usage("%s", "--emission-color colours --emission GRID: name the grid");
    for (int c = 0; c < 3; c++)
        if (!(o->emission_color[c] >= 0) || !isfinite(o->emission_color[c]))
            die_usage("%s", "--emission-color: expected finite values >= 0");
}

/* --radiance and what it records: what they need, before any work. */
static void settle_radiance(vxt_bake_options *o, const bake_flags *f) {
    if (f->albedo1) o->albedo[0] = o->albedo[1] = o->albedo[2] = f->albedo;
    if (o->radiance && !f->light)
        die_usage("%s", "--radiance needs a light: --light DX DY DZ (the direction toward it)");
    const double *d = o->light_dir;
    if (f->light && !(sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) > 0 && isfinite(d[0] + d[1] + d[2])))
        die_usage("%s", "--light: expected a direction toward the light, not zero");
    if (!o->radiance &&
        (f->albedo1 || f->phase || o->light_color[0] != 1 || o->light_color[1] != 1 ||
         o->light_color[2] != 1 || o->albedo[0] != 1 || o->albedo[1] != 1 || o->albedo[2] != 1))
        die_usage("%s", "--light-color, --albedo and --phase-g describe radiance tables: add --radiance");
    for (int c = 0; c < 3; c++) {
        if (!(o->albedo[c] >= 0 && o->albedo[c] <= 1)) die_usage("%s", "--albedo: expected values in 0 .. 1");
        if (!(o->light_color[c] >= 0) || !isfinite(o->light_color[c]))
            die_usage("%s", "--light-color: expected finite values >= 0");
    }
    if (!(fabs(o->phase_g) < 1)) die_usage("%s", "--phase-g: expected -1 < G < 1");
    settle_emission(o, f);
    if (o->radiance && o->param != VXT_PARAM_PAIRS)
        die_usage("%s", "--radiance applies to face-pair tables (--param pairs), not to direction tables");
    if (o->light_cells > 0 && o->profiles && f->part)
        die_usage("%s", "--part: a part carries depth profiles or a light volume, not both (bake it whole)");
}

/* The flags' consequences and conflicts, before any work: the kind a
 * direction count asks for, defaults that depend on others, usage errors. */
static void settle_options(vxt_bake_options *o, const bake_flags *f, const bake_budget *b) {
    if (f->half) o->type = VXT_SAMPLE_F16;
    if (b->tau && b->metric_given && b->metric != VXT_ERROR_TAU)
        die_usage("%s", "--max-tau-error bounds tau: --error-metric applies to --max-error");
    o->error_metric = b->tau ? VXT_ERROR_TAU : b->metric_given ? b->metric : o->error_metric;
    /* face pairs are the default; a direction count or lines stored once asks
     * for per-face tables, which keep their own default of 32 cells */
    if (!f->param && (f->angles || o->lines_once)) o->param = VXT_PARAM_HEMIOCT;
    if (f->perr && !(o->profile_error > 0)) die_usage("%s", "--profile-error expects a tau > 0");
    if (f->lcells && !f->light) die_usage("%s", "--light-cells needs --light DX DY DZ");
    if (f->light && !f->lcells) o->light_cells = 64;
    settle_radiance(o, f);
    if (f->perr) o->profiles = 1;
    if (o->profiles && o->param != VXT_PARAM_PAIRS)
        die_usage("%s", "--profiles applies to face-pair tables (--param pairs), not to direction tables");
    if (o->param == VXT_PARAM_PAIRS && f->angles)
        die_usage("%s", "--angles applies to direction tables (--param hemioct or paper), not to face pairs");
    if (o->param != VXT_PARAM_PAIRS && !f->cells) o->cells = 32;
    /* an accuracy without a resolution: let the baker choose the resolution */
    o->auto_resolution = o->max_error > 0 && !f->cells && !f->angles;
    if (f->part && o->auto_resolution)
        die_usage("%s",
                  "--part needs the resolution: choose it first (vxt bake --max-error E on one machine, "
                  "then --cells from its vxt:auto.choice; README \"Bakes past one machine\")");
}

/* The input read, its box set (--box), the volume defaults applied: a part or the whole. */
static int bake_input(const char *scene_path, const char *out, vxt_bake_options *o, const bake_flags *f,
                      const double box[6], const part_arg *part, const volume_args *va) {
    input in;
    load_input(scene_path, va, &in);
    if (in.scene && vxt_scene_item_count(in.scene) == 0) {
        fprintf(stderr, "%s: %s has no gaussian, sphere or noise line: the file would hold only zeros\n",
                prog, scene_path);
        free_input(&in);
        return 1;
    }
    vxt_source src = in.src;
    if (in.emission) { /* read (or refused) with the input, before any work */
        o->emission = &in.emission->src;
        o->emission_name = f->emission_name;
    }
    if (f->box) {
        for (int k = 0; k < 3; k++)
            if (!(box[k] < box[k + 3])) die_usage("%s", "--box needs min < max on every axis");
        memcpy(src.box_min, box, sizeof src.box_min);
        memcpy(src.box_max, box + 3, sizeof src.box_max);
    }
    /* after auto_resolution was decided: the budget these defaults set codes
     * the chosen grid, it does not start a resolution search */
    if (in.volume && o->param == VXT_PARAM_PAIRS && !f->cells && !(o->max_error > 0) && !f->half)
        volume_defaults(&in, &src, o, f->quiet);
    int rc = f->part ? bake_part(&src, o, part, out, scene_path, &in, va, f->quiet)
                     : bake_whole(&src, o, out, scene_path, &in, va, f->quiet);
    free_input(&in);
    return rc;
}

int cmd_bake(int argc, char **argv) {
    const char *out = NULL;
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    volume_args va;
    volume_args_init(&va);
    bake_flags f = {0};
    bake_budget bud = {&o, 0, 0, VXT_ERROR_SCALES};
    part_arg part = {0, 1};
    double box[6];
    const char *pos[1] = {NULL};
    const opt opts[] = {
        {"-o", "--output", OPT_STRING, &out, 0, 0, 0, NULL, NULL, NULL},
        {"--part", NULL, OPT_CHOICE, &part, 0, 0, 0, &f.part, parse_part, "I/N with 0 <= I < N <= 65536"},
        {"--box", NULL, OPT_VEC6, box, 0, 0, 0, &f.box, NULL, NULL},
        {"--cells", NULL, OPT_INT, &o.cells, 1, 65536, 0, &f.cells, NULL, NULL},
        {"--angles", NULL, OPT_INT, &o.angles, 2, 4096, 0, &f.angles, NULL, NULL},
        {"--auto-rays", NULL, OPT_INT, &o.auto_rays, 100, 10000000, 0, NULL, NULL, NULL},
        {"--auto-check-rays", NULL, OPT_INT, &o.auto_check_rays, 100, 10000000, 0, NULL, NULL, NULL},
        {"--threads", NULL, OPT_INT, &o.threads, 0, 256, 0, NULL, NULL, NULL},
        {"--tile", NULL, OPT_INT, &o.tile_cells, 1, 65536, 0, NULL, NULL, NULL},
        {"--levels", NULL, OPT_INT, &o.levels, 0, 16, 0, NULL, NULL, NULL},
        {"--max-error", NULL, OPT_CHOICE, &bud, 0, 0, 0, NULL, parse_max_error, "a value > 0"},
        {"--max-tau-error", NULL, OPT_CHOICE, &bud, 0, 0, 0, NULL, parse_max_tau_error, "a value > 0"},
        {"--error-metric", NULL, OPT_CHOICE, &bud, 0, 0, 0, NULL, parse_metric,
         "'scales', 'transmittance' or 'tau'"},
        {"--half", NULL, OPT_SET, &f.half, 0, 0, 1, NULL, NULL, NULL},
        {"--lines-once", NULL, OPT_SET, &o.lines_once, 0, 0, 1, NULL, NULL, NULL},
        {"--profiles", NULL, OPT_SET, &o.profiles, 0, 0, 1, NULL, NULL, NULL},
        {"--profile-error", NULL, OPT_DOUBLE, &o.profile_error, 0, 0, 0, &f.perr, NULL, NULL},
        {"--sketch", NULL, OPT_INT, &o.sketch_cells, 1, 1023, 0, NULL, NULL, NULL},
        {"--light", NULL, OPT_VEC3, o.light_dir, 0, 0, 0, &f.light, NULL, NULL},
        {"--light-cells", NULL, OPT_INT, &o.light_cells, 1, 1023, 0, &f.lcells, NULL, NULL},
        {"--radiance", NULL, OPT_SET, &o.radiance, 0, 0, 1, NULL, NULL, NULL},
        {"--light-color", NULL, OPT_VEC3, o.light_color, 0, 0, 0, NULL, NULL, NULL},
        {"--albedo", NULL, OPT_DOUBLE, &f.albedo, 0, 0, 0, &f.albedo1, NULL, NULL},
        {"--albedo-rgb", NULL, OPT_VEC3, o.albedo, 0, 0, 0, NULL, NULL, NULL},
        {"--phase-g", NULL, OPT_DOUBLE, &o.phase_g, 0, 0, 0, &f.phase, NULL, NULL},
        {"--radiance-steps", NULL, OPT_INT, &o.radiance_steps, 1, 4096, 0, NULL, NULL, NULL},
        {"--emission-scale", NULL, OPT_DOUBLE, &o.emission_scale, 0, 0, 0, &f.escale, NULL, NULL},
        {"--emission-color", NULL, OPT_VEC3, o.emission_color, 0, 0, 0, &f.ecolor, NULL, NULL},
        {"--quiet", "-q", OPT_SET, &f.quiet, 0, 0, 1, NULL, NULL, NULL},
        {"--layout", NULL, OPT_CHOICE, &o.layout, 0, 0, 0, NULL, parse_layout, "'nodes' or 'centres'"},
        {"--interp", NULL, OPT_CHOICE, &o.interp, 0, 0, 0, NULL, parse_interp, "'bilinear' or 'cubic'"},
        {"--param", NULL, OPT_CHOICE, &o.param, 0, 0, 0, &f.param, parse_param,
         "'hemioct', 'paper' or 'pairs'"}};
    albedo_forms(argc, argv);
    parse_args("bake", argc, argv, opts, sizeof opts / sizeof *opts, &va, pos, 1);
    if (!pos[0] || !out)
        die_usage(
            "%s",
            "usage: vxt bake SCENE|VOLUME -o OUT.vxt [--cells N] [--angles N] [--param hemioct|paper|pairs] "
            "[--layout nodes|centres] [--interp bilinear|cubic] [--threads N] [--half] [--tile N] "
            "[--levels N] [--max-error E [--error-metric scales|transmittance|tau] | --max-tau-error E] "
            "[--profiles [--profile-error E]] [--sketch N] [--light DX DY DZ [--light-cells N]] "
            "[--radiance [--light-color R G B] [--albedo A | --albedo R G B] [--phase-g G] "
            "[--emission GRID [--emission-scale S] [--emission-color R G B]]]");
    f.emission = va.emission;
    if (f.emission) { /* recorded: a grid's name, or a file's name without its folders, at most 63 bytes */
        const char *slash = strrchr(f.emission, '/'), *name = slash ? slash + 1 : f.emission;
        snprintf(f.emission_name, sizeof f.emission_name, "%s", name);
    }
    settle_options(&o, &f, &bud);
    char err[512];
    if (tool_check_output(out, err, sizeof err) != 0) { /* before any work */
        fprintf(stderr, "%s: %s\n", prog, err);
        return 1;
    }
    return bake_input(pos[0], out, &o, &f, box, &part, &va);
}

/* ---------------------------------------------------------------- info / verify */
