/* vxt: bake, inspect, verify, trace and render volumetric textures. */
#include "vxt.h"
#include "image.h"
#include "stats.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define EXIT_USAGE 2

static const char *prog = "vxt";

static void die_usage(const char *fmt, const char *arg) {
    fprintf(stderr, "%s: ", prog);
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n(run '%s help' for usage)\n", prog);
    exit(EXIT_USAGE);
}

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static long parse_long(const char *flag, const char *s, long lo, long hi) {
    char *e;
    errno = 0;
    long v = s ? strtol(s, &e, 10) : 0;
    if (!s || *e || e == s || errno || v < lo || v > hi) {
        fprintf(stderr, "%s: %s expects an integer in %ld .. %ld, got '%s'\n", prog, flag, lo, hi,
                s ? s : "(nothing)");
        exit(EXIT_USAGE);
    }
    return v;
}

static double parse_double(const char *flag, const char *s) {
    char *e;
    errno = 0;
    double v = s ? strtod(s, &e) : 0;
    if (!s || *e || e == s || errno || !isfinite(v)) {
        fprintf(stderr, "%s: %s expects a finite number, got '%s'\n", prog, flag, s ? s : "(nothing)");
        exit(EXIT_USAGE);
    }
    return v;
}

/* Flags taking values consume argv entries; returns the value or exits. */
static const char *need(int argc, char **argv, int *i) {
    if (*i + 1 >= argc) die_usage("%s needs a value", argv[*i]);
    return argv[++*i];
}

static void read_vec3(int argc, char **argv, int *i, double v[3]) {
    const char *flag = argv[*i];
    for (int k = 0; k < 3; k++) {
        if (*i + 1 >= argc) die_usage("%s needs three numbers", flag);
        v[k] = parse_double(flag, argv[++*i]);
    }
}

static vxt_texture *open_or_die(const char *path) {
    vxt_texture *t = NULL;
    vxt_diag d;
    vxt_result r = vxt_open_file(path, NULL, &t, &d);
    if (r != VXT_OK) {
        fprintf(stderr, "%s: %s (%s)\n", prog, d.message, vxt_strerror(r));
        exit(1);
    }
    return t;
}

static vxt_scene *scene_or_die(const char *path) {
    vxt_scene *s = NULL;
    vxt_diag d;
    if (vxt_scene_create(NULL, &s) != VXT_OK) {
        fprintf(stderr, "%s: out of memory\n", prog);
        exit(1);
    }
    if (vxt_scene_load(s, path, &d) != VXT_OK) {
        fprintf(stderr, "%s: %s\n", prog, d.message);
        exit(1);
    }
    return s;
}

#define param_name  vxt_param_name
#define interp_name vxt_interp_name

/* ---------------------------------------------------------------- inputs */

/* How to read a volume: flags shared by bake, render and eval. */
typedef struct volume_args {
    vxt_volume_options opt;
    uint32_t dims[3];
    int have_dims, big;
    vxt_voxel_type type;
    double spacing[3], origin[3];
    double tv[64], te[64];
    const char *grid; /* OpenVDB grid name */
} volume_args;

static void volume_args_init(volume_args *va) {
    memset(va, 0, sizeof *va);
    vxt_volume_options_init(&va->opt);
    va->spacing[0] = va->spacing[1] = va->spacing[2] = 1;
}

static void parse_transfer(const char *s, volume_args *va) {
    /* "v0:e0,v1:e1,...": normalized value -> extinction */
    size_t n = 0;
    const char *p = s;
    while (*p) {
        char *e;
        if (n == 64) die_usage("--transfer takes at most 64 points: '%s'", s);
        va->tv[n] = strtod(p, &e);
        if (e == p || *e != ':') die_usage("--transfer expects v:e,v:e,..., got '%s'", s);
        p = e + 1;
        va->te[n] = strtod(p, &e);
        if (e == p || (*e && *e != ',')) die_usage("--transfer expects v:e,v:e,..., got '%s'", s);
        n++;
        p = *e ? e + 1 : e;
    }
    va->opt.transfer_values = va->tv;
    va->opt.transfer_extinction = va->te;
    va->opt.transfer_count = n;
}

/* Consume one volume flag at argv[*i]; returns 0 if it is not one. */
static int volume_flag(int argc, char **argv, int *i, volume_args *va) {
    const char *a = argv[*i];
    if (!strcmp(a, "--scale")) {
        va->opt.scale = parse_double(a, need(argc, argv, i));
        if (va->opt.scale < 0) die_usage("--scale expects a value >= 0, got '%s'", argv[*i]);
    } else if (!strcmp(a, "--filter")) {
        const char *f = need(argc, argv, i);
        if (!strcmp(f, "trilinear"))
            va->opt.filter = VXT_FILTER_TRILINEAR;
        else if (!strcmp(f, "nearest"))
            va->opt.filter = VXT_FILTER_NEAREST;
        else
            die_usage("--filter expects 'trilinear' or 'nearest', got '%s'", f);
    } else if (!strcmp(a, "--dims")) {
        for (int k = 0; k < 3; k++)
            va->dims[k] = (uint32_t)parse_long(a, need(argc, argv, i), 1, 1 << 20);
        va->have_dims = 1;
    } else if (!strcmp(a, "--type")) {
        const char *t = need(argc, argv, i);
        if (!strcmp(t, "u8"))
            va->type = VXT_VOXEL_U8;
        else if (!strcmp(t, "u16"))
            va->type = VXT_VOXEL_U16;
        else if (!strcmp(t, "i16"))
            va->type = VXT_VOXEL_I16;
        else if (!strcmp(t, "f32"))
            va->type = VXT_VOXEL_F32;
        else
            die_usage("--type expects u8, u16, i16 or f32, got '%s'", t);
    } else if (!strcmp(a, "--endian")) {
        const char *e = need(argc, argv, i);
        if (!strcmp(e, "big"))
            va->big = 1;
        else if (!strcmp(e, "little"))
            va->big = 0;
        else
            die_usage("--endian expects little or big, got '%s'", e);
    } else if (!strcmp(a, "--spacing")) {
        read_vec3(argc, argv, i, va->spacing);
    } else if (!strcmp(a, "--origin")) {
        read_vec3(argc, argv, i, va->origin);
    } else if (!strcmp(a, "--transfer")) {
        parse_transfer(need(argc, argv, i), va);
    } else if (!strcmp(a, "--grid")) {
        va->grid = need(argc, argv, i);
    } else {
        return 0;
    }
    return 1;
}

typedef struct input {
    vxt_scene *scene;
    vxt_volume *volume;
    vxt_source src;
    const char *kind;
} input;

static int ends_with(const char *s, const char *suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && !strcmp(s + n - m, suffix);
}

/* A scene file, a NRRD (.nhdr/.nrrd) or a raw volume (.raw with --dims/--type). */
static void load_input(const char *path, const volume_args *va, input *in) {
    memset(in, 0, sizeof *in);
    vxt_diag d;
    vxt_result r;
    if (ends_with(path, ".nhdr") || ends_with(path, ".nrrd")) {
        in->kind = "nrrd";
        r = vxt_volume_load_nrrd(path, &va->opt, &in->volume, &d);
    } else if (ends_with(path, ".raw")) {
        if (!va->have_dims || !va->type)
            die_usage("%s: a raw volume needs --dims X Y Z and --type u8|u16|i16|f32", path);
        in->kind = "raw";
        r = vxt_volume_load_raw(path, va->dims, va->type, va->big, va->spacing, va->origin, &va->opt,
                                &in->volume, &d);
    } else if (ends_with(path, ".vdb")) {
        in->kind = "vdb";
        r = vxt_volume_load_vdb(path, va->grid, &va->opt, &in->volume, &d);
    } else {
        in->kind = "scene";
        in->scene = scene_or_die(path);
        vxt_source_from_scene(in->scene, &in->src);
        return;
    }
    if (r != VXT_OK) {
        fprintf(stderr, "%s: %s\n", prog, d.message);
        exit(1);
    }
    vxt_source_from_volume(in->volume, &in->src);
}

static void free_input(input *in) {
    vxt_scene_free(in->scene);
    vxt_volume_free(in->volume);
}

/* ---------------------------------------------------------------- bake */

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
    double el = now_s() - p->start;
    fprintf(stderr, "\rbaking [%.*s%*s] %3d%%  %.1fs", bar,
            "========================================", 40 - bar, "", pct, el);
    if (f >= 1) fputc('\n', stderr);
    return 0;
}

static int cmd_bake(int argc, char **argv) {
    const char *scene_path = NULL, *out = NULL;
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    volume_args va;
    volume_args_init(&va);
    int quiet = 0, have_box = 0, have_res = 0, have_param = 0, have_cells = 0, have_angles = 0;
    double box[6];
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (volume_flag(argc, argv, &i, &va)) continue;
        if (!strcmp(a, "-o") || !strcmp(a, "--output"))
            out = need(argc, argv, &i);
        else if (!strcmp(a, "--box")) {
            read_vec3(argc, argv, &i, box);
            read_vec3(argc, argv, &i, box + 3);
            have_box = 1;
        } else if (!strcmp(a, "--cells")) {
            o.cells = (int)parse_long(a, need(argc, argv, &i), 1, 65536);
            have_res = have_cells = 1;
        } else if (!strcmp(a, "--angles")) {
            o.angles = (int)parse_long(a, need(argc, argv, &i), 2, 4096);
            have_res = have_angles = 1;
        } else if (!strcmp(a, "--auto-rays"))
            o.auto_rays = (int)parse_long(a, need(argc, argv, &i), 100, 10000000);
        else if (!strcmp(a, "--threads"))
            o.threads = (int)parse_long(a, need(argc, argv, &i), 0, 256);
        else if (!strcmp(a, "--tile"))
            o.tile_cells = (int)parse_long(a, need(argc, argv, &i), 1, 65536);
        else if (!strcmp(a, "--levels"))
            o.levels = (int)parse_long(a, need(argc, argv, &i), 0, 16);
        else if (!strcmp(a, "--max-error")) {
            o.max_error = parse_double(a, need(argc, argv, &i));
            o.error_metric = VXT_ERROR_TRANSMITTANCE;
            if (!(o.max_error > 0)) die_usage("--max-error expects a value > 0, got '%s'", argv[i]);
        } else if (!strcmp(a, "--max-tau-error")) {
            o.max_error = parse_double(a, need(argc, argv, &i));
            o.error_metric = VXT_ERROR_TAU;
            if (!(o.max_error > 0)) die_usage("--max-tau-error expects a value > 0, got '%s'", argv[i]);
        } else if (!strcmp(a, "--half"))
            o.type = VXT_SAMPLE_F16;
        else if (!strcmp(a, "--lines-once"))
            o.lines_once = 1;
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q"))
            quiet = 1;
        else if (!strcmp(a, "--layout")) {
            const char *p = need(argc, argv, &i);
            if (!strcmp(p, "nodes"))
                o.layout = VXT_LAYOUT_NODES;
            else if (!strcmp(p, "centres") || !strcmp(p, "centers"))
                o.layout = VXT_LAYOUT_CENTRES;
            else
                die_usage("--layout expects 'nodes' or 'centres', got '%s'", p);
        } else if (!strcmp(a, "--interp")) {
            const char *p = need(argc, argv, &i);
            if (vxt_interp_from_name(p, &o.interp))
                die_usage("--interp expects 'bilinear' or 'cubic', got '%s'", p);
        } else if (!strcmp(a, "--param")) {
            const char *p = need(argc, argv, &i);
            if (vxt_param_from_name(p, &o.param))
                die_usage("--param expects 'hemioct', 'paper' or 'pairs', got '%s'", p);
            have_param = 1;
        } else if (a[0] == '-' && a[1])
            die_usage("bake: unknown option '%s'", a);
        else if (!scene_path)
            scene_path = a;
        else
            die_usage("bake: unexpected argument '%s'", a);
    }
    if (!scene_path || !out)
        die_usage(
            "%s",
            "usage: vxt bake SCENE|VOLUME -o OUT.vxt [--cells N] [--angles N] [--param hemioct|paper|pairs] "
            "[--layout nodes|centres] [--interp bilinear|cubic] [--threads N] [--half] [--tile N] "
            "[--levels N]");
    /* face pairs are the default; a direction count or lines stored once asks
     * for per-face tables, which keep their own default of 32 cells */
    if (!have_param && (have_angles || o.lines_once)) o.param = VXT_PARAM_HEMIOCT;
    if (o.param == VXT_PARAM_PAIRS && have_angles)
        die_usage("%s", "--angles applies to direction tables (--param hemioct or paper), not to face pairs");
    if (o.param != VXT_PARAM_PAIRS && !have_cells) o.cells = 32;
    input in;
    load_input(scene_path, &va, &in);
    vxt_source src = in.src;
    if (have_box) {
        for (int k = 0; k < 3; k++)
            if (!(box[k] < box[k + 3])) die_usage("%s", "--box needs min < max on every axis");
        memcpy(src.box_min, box, sizeof src.box_min);
        memcpy(src.box_max, box + 3, sizeof src.box_max);
    }
    /* an accuracy without a resolution: let the baker choose the resolution */
    o.auto_resolution = o.max_error > 0 && !have_res;
    if (o.auto_resolution && !quiet)
        fprintf(stderr, "choosing %s for p99 %s <= %g on held-out lines...\n",
                o.param == VXT_PARAM_PAIRS ? "the cells" : "cells and angles",
                o.error_metric == VXT_ERROR_TAU ? "|dtau|" : "|dT|", o.max_error);
    progress_state ps = {isatty(2) && !quiet, now_s(), -1};
    o.progress = on_progress;
    o.progress_user = &ps;
    vxt_texture *t = NULL;
    vxt_diag d;
    double t0 = now_s();
    vxt_result r = vxt_bake(&src, &o, &t, &d);
    double el = now_s() - t0;
    if (r != VXT_OK) {
        fprintf(stderr, "%s: bake failed: %s\n", prog, d.message);
        free_input(&in);
        return 1;
    }
    const char *base = strrchr(scene_path, '/');
    vxt_texture_set_meta(t, "vxt:source", base ? base + 1 : scene_path);
    vxt_texture_set_meta(t, "vxt:tool", "vxt " VXT_VERSION_STRING);
    vxt_texture_set_meta(t, "vxt:source.kind", in.kind);
    if (in.volume) {
        char buf[160];
        uint32_t dims[3];
        double sp[3];
        vxt_volume_grid(in.volume, dims, sp, NULL);
        snprintf(buf, sizeof buf, "%u %u %u spacing %g %g %g scale %g filter %s", dims[0], dims[1], dims[2],
                 sp[0], sp[1], sp[2], va.opt.scale,
                 va.opt.filter == VXT_FILTER_NEAREST ? "nearest" : "trilinear");
        vxt_texture_set_meta(t, "vxt:source.grid", buf);
    }
    vxt_texture_set_meta(t, "vxt:bake.param", param_name(o.param));
    vxt_texture_set_meta(t, "vxt:bake.layout", o.layout == VXT_LAYOUT_NODES ? "nodes" : "centres");
    r = vxt_write_file(t, out, &d);
    if (r != VXT_OK) {
        fprintf(stderr, "%s: %s\n", prog, d.message);
        vxt_texture_free(t);
        free_input(&in);
        return 1;
    }
    vxt_info info;
    vxt_texture_info(t, &info);
    struct stat st;
    long long fsize = stat(out, &st) == 0 ? (long long)st.st_size : -1;
    if (!quiet) {
        char dirs[64] = "face-pair tables";
        if (info.param != VXT_PARAM_PAIRS)
            snprintf(dirs, sizeof dirs, "%u x %u directions (%s)", info.angles[0], info.angles[1],
                     param_name(info.param));
        printf("baked %s: %u x %u spatial samples on face 4, %s, %llu values, %lld bytes, %.2f s (%.3g "
               "rays/s)\n",
               out, info.faces[4].grid[0], info.faces[4].grid[1], dirs, (unsigned long long)info.value_count,
               fsize, el, (double)info.value_count / (el > 0 ? el : 1e-9));
    }
    if (!quiet && vxt_texture_meta(t, "vxt:auto.choice"))
        printf("auto resolution: %s; %s\n", vxt_texture_meta(t, "vxt:auto.choice"),
               vxt_texture_meta(t, "vxt:auto.measured"));
    vxt_texture_free(t);
    free_input(&in);
    return 0;
}

/* ---------------------------------------------------------------- info / verify */

static const char *face_name[6] = {"-X", "+X", "-Y", "+Y", "-Z", "+Z"};

static void json_str(const char *s) {
    putchar('"');
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            printf("\\%c", c);
        else if (c < 0x20)
            printf("\\u%04x", c);
        else
            putchar(c);
    }
    putchar('"');
}

static int cmd_info(int argc, char **argv) {
    const char *path = NULL;
    int json = 0, chunks = 0;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "--json"))
            json = 1;
        else if (!strcmp(argv[i], "--chunks"))
            chunks = 1;
        else if (argv[i][0] == '-' && argv[i][1])
            die_usage("info: unknown option '%s'", argv[i]);
        else if (!path)
            path = argv[i];
        else
            die_usage("info: unexpected argument '%s'", argv[i]);
    }
    if (!path) die_usage("%s", "usage: vxt info FILE [--json] [--chunks]");
    vxt_texture *t = open_or_die(path);
    vxt_info in;
    vxt_texture_info(t, &in);
    struct stat st;
    long long fsize = stat(path, &st) == 0 ? (long long)st.st_size : -1;
    const char *ty = in.type == VXT_SAMPLE_F16 ? "float16" : "float32";
    if (json) {
        printf("{\"file\": ");
        json_str(path);
        printf(", \"file_bytes\": %lld, \"format\": \"%d.%d\", \"param\": \"%s\", \"angles\": [%u, %u], "
               "\"layout\": \"%s\", \"interp\": \"%s\", \"lines_once\": %s, \"sample_type\": \"%s\", "
               "\"channel\": \"tau\", "
               "\"box_min\": [%.17g, "
               "%.17g, %.17g], "
               "\"box_max\": [%.17g, %.17g, %.17g], \"has_transform\": %s, \"tile_cells\": %u, "
               "\"max_error\": %g, \"error_metric\": \"%s\", "
               "\"value_count\": %llu, \"decoded_bytes\": %llu, \"level_count\": %d, \"faces\": [",
               fsize, in.format_major, in.format_minor, param_name(in.param), in.angles[0], in.angles[1],
               in.layout == VXT_LAYOUT_NODES ? "nodes" : "centres", interp_name(in.interp),
               in.lines_once ? "true" : "false", ty, in.box_min[0], in.box_min[1], in.box_min[2],
               in.box_max[0], in.box_max[1], in.box_max[2], in.has_transform ? "true" : "false",
               in.tile_cells, in.max_error, in.error_metric == VXT_ERROR_TAU ? "tau" : "transmittance",
               (unsigned long long)in.value_count, (unsigned long long)in.decoded_bytes, in.level_count);
        for (int f = 0; f < 6; f++) {
            const vxt_face_info *F = &in.faces[f];
            printf("%s{\"face\": %d, \"name\": \"%s\", \"grid\": [%u, %u], \"S\": [%g, %g, %g], "
                   "\"Up\": [%g, %g, %g], \"N\": [%g, %g, %g], \"origin\": [%.17g, %.17g, %.17g], "
                   "\"extent\": [%.17g, %.17g]}",
                   f ? ", " : "", f, face_name[f], F->grid[0], F->grid[1], F->S[0], F->S[1], F->S[2],
                   F->Up[0], F->Up[1], F->Up[2], F->N[0], F->N[1], F->N[2], F->origin[0], F->origin[1],
                   F->origin[2], F->extent[0], F->extent[1]);
        }
        printf("], \"levels\": [");
        for (int l = 0; l < in.level_count; l++) {
            vxt_level_info li;
            vxt_texture_level(t, l, &li);
            printf("%s{\"level\": %d, \"angles\": [%u, %u], \"grid\": [%u, %u], \"value_count\": %llu, "
                   "\"stored_bytes\": %llu, \"chunks\": %zu}",
                   l ? ", " : "", l, li.angles[0], li.angles[1], li.grid[0][0], li.grid[0][1],
                   (unsigned long long)li.value_count, (unsigned long long)li.stored_bytes, li.chunks);
        }
        printf("], \"meta\": {");
        for (size_t i = 0; i < vxt_texture_meta_count(t); i++) {
            const char *k, *v;
            vxt_texture_meta_at(t, i, &k, &v);
            printf("%s", i ? ", " : "");
            json_str(k);
            printf(": ");
            json_str(v);
        }
        printf("}");
        if (chunks) {
            printf(", \"chunks\": [");
            for (size_t i = 0; i < vxt_texture_chunk_count(t); i++) {
                vxt_chunk_info c;
                vxt_texture_chunk(t, i, &c);
                printf("%s{\"level\": %u, \"face\": %u, \"j0\": %u, \"k0\": %u, \"nj\": %u, \"nk\": %u, "
                       "\"codec\": %u, \"offset\": %llu, \"stored_size\": %llu, \"raw_size\": %llu}",
                       i ? ", " : "", c.level, c.face, c.j0, c.k0, c.nj, c.nk, c.codec,
                       (unsigned long long)c.offset, (unsigned long long)c.stored_size,
                       (unsigned long long)c.raw_size);
            }
            printf("]");
        }
        printf("}\n");
    } else {
        printf("file:          %s (%lld bytes)\n", path, fsize);
        printf("format:        vxt %d.%d\n", in.format_major, in.format_minor);
        int pairs = in.param == VXT_PARAM_PAIRS;
        if (pairs)
            printf("kind:          pairs: tau between every node of one face and every node of another "
                   "(15 face pairs)\n");
        else
            printf("directions:    %s, %u x %u samples (tangent directions included)\n", param_name(in.param),
                   in.angles[0], in.angles[1]);
        printf("channel:       tau (optical depth), %s\n", ty);
        if (pairs)
            printf("interpolation: %s over entry and exit nodes\n",
                   in.interp == VXT_INTERP_CUBIC ? "Catmull-Rom (borders extrapolated)" : "quadrilinear");
        else
            printf("interpolation: %s over directions, bilinear over positions\n", interp_name(in.interp));
        printf("lines:         %s\n", pairs ? "each stored once (lower face of the pair first)"
                                      : in.lines_once
                                          ? "each stored once (rays with d.x < 0 read where they leave)"
                                          : "stored at both ends");
        printf("box:           [%g, %g, %g] - [%g, %g, %g]\n", in.box_min[0], in.box_min[1], in.box_min[2],
               in.box_max[0], in.box_max[1], in.box_max[2]);
        printf("transform:     %s\n", in.has_transform ? "object-to-world affine" : "identity");
        printf("positions:     %s\n", in.layout == VXT_LAYOUT_NODES
                                          ? "nodes (grid corners, face borders included)"
                                          : "centres (the paper's cell centres)");
        printf("tiles:         %u x %u spatial samples per chunk\n", in.tile_cells, in.tile_cells);
        if (vxt_texture_meta(t, "vxt:auto.choice"))
            printf("resolution:    chosen by the baker for %s: %s; measured %s\n",
                   vxt_texture_meta(t, "vxt:auto.target"), vxt_texture_meta(t, "vxt:auto.choice"),
                   vxt_texture_meta(t, "vxt:auto.measured") ? vxt_texture_meta(t, "vxt:auto.measured") : "?");
        if (in.max_error > 0)
            printf("tables:        quadtree, within %g in %s at every table sample\n", in.max_error,
                   in.error_metric == VXT_ERROR_TAU ? "optical depth" : "transmittance");
        else
            printf("tables:        flat (every sample stored)\n");
        for (int f = 0; f < 6; f++) {
            const vxt_face_info *F = &in.faces[f];
            printf("face %d (%s):   %u x %u samples, S (%g %g %g) Up (%g %g %g) N (%g %g %g)\n", f,
                   face_name[f], F->grid[0], F->grid[1], F->S[0], F->S[1], F->S[2], F->Up[0], F->Up[1],
                   F->Up[2], F->N[0], F->N[1], F->N[2]);
        }
        printf("values:        %llu (%llu bytes decoded, %.2fx compression)\n",
               (unsigned long long)in.value_count, (unsigned long long)in.decoded_bytes,
               fsize > 0 ? (double)in.decoded_bytes / (double)fsize : 0.0);
        printf("levels:        %d (0 finest; stored coarsest first)\n", in.level_count);
        for (int l = 0; l < in.level_count; l++) {
            vxt_level_info li;
            vxt_texture_level(t, l, &li);
            char dirs[48] = "";
            if (!pairs) snprintf(dirs, sizeof dirs, "%u x %u directions, ", li.angles[0], li.angles[1]);
            printf("  level %-2d     %sface 0 %u x %u samples, %llu values, %llu bytes in %zu chunks\n", l,
                   dirs, li.grid[0][0], li.grid[0][1], (unsigned long long)li.value_count,
                   (unsigned long long)li.stored_bytes, li.chunks);
        }
        for (size_t i = 0; i < vxt_texture_meta_count(t); i++) {
            const char *k, *v;
            vxt_texture_meta_at(t, i, &k, &v);
            printf("meta:          %s = %s\n", k, v);
        }
        printf("chunks:        %zu (--chunks lists them)\n", vxt_texture_chunk_count(t));
        if (chunks) {
            static const char *codec[] = {"stored", "zlib", "quadtree", "qt-opac"};
            printf("  #     level face  j0    k0    tile    codec     offset        stored      raw\n");
            for (size_t i = 0; i < vxt_texture_chunk_count(t); i++) {
                vxt_chunk_info c;
                vxt_texture_chunk(t, i, &c);
                printf("  %-5zu %-5u %-5u %-5u %-5u %3ux%-4u %-9s %-13llu %-11llu %llu\n", i, c.level, c.face,
                       c.j0, c.k0, c.nj, c.nk, c.codec < 4 ? codec[c.codec] : "?",
                       (unsigned long long)c.offset, (unsigned long long)c.stored_size,
                       (unsigned long long)c.raw_size);
            }
        }
    }
    vxt_texture_free(t);
    return 0;
}

static int cmd_verify(int argc, char **argv) {
    if (argc < 1) die_usage("%s", "usage: vxt verify FILE...");
    int bad = 0;
    for (int i = 0; i < argc; i++) {
        vxt_texture *t = NULL;
        vxt_diag d;
        vxt_result r = vxt_open_file(argv[i], NULL, &t, &d);
        if (r != VXT_OK) {
            printf("%s: FAILED: %s (%s)\n", argv[i], d.message, vxt_strerror(r));
            bad = 1;
            continue;
        }
        vxt_info in;
        vxt_texture_info(t, &in);
        printf("%s: OK (%llu values, every chunk CRC-checked and decoded)\n", argv[i],
               (unsigned long long)in.value_count);
        vxt_texture_free(t);
    }
    return bad;
}

/* ---------------------------------------------------------------- trace */

/* Read the texture from a pipe through the incremental decoder. */
static vxt_texture *stream_stdin_or_die(int partial) {
    vxt_stream *s;
    vxt_diag d;
    if (vxt_stream_create(NULL, &s, &d) != VXT_OK) {
        fprintf(stderr, "%s: %s\n", prog, d.message);
        exit(1);
    }
    static uint8_t buf[1 << 16];
    size_t n;
    vxt_result r = VXT_OK;
    while (r == VXT_OK && (n = fread(buf, 1, sizeof buf, stdin)) > 0)
        r = vxt_stream_feed(s, buf, n, &d);
    if (r == VXT_OK && ferror(stdin)) {
        fprintf(stderr, "%s: stdin: read error: %s\n", prog, strerror(errno));
        exit(1);
    }
    if (r == VXT_OK) r = vxt_stream_finish(s, &d);
    vxt_stream_status st;
    vxt_stream_get_status(s, &st);
    if (r != VXT_OK) {
        if (r != VXT_ERR_TRUNCATED || !partial || !st.have_texture) {
            fprintf(stderr, "%s: stdin: %s (%s)%s\n", prog, d.message, vxt_strerror(r),
                    r == VXT_ERR_TRUNCATED && !partial ? "; --partial answers from what arrived" : "");
            exit(1);
        }
        fprintf(stderr,
                "%s: stdin: partial input: %llu of %llu bytes (%.1f %%), %zu of %zu chunks, finest complete "
                "level %d\n",
                prog, (unsigned long long)st.bytes_fed, (unsigned long long)st.file_size,
                st.file_size ? 100.0 * (double)st.bytes_fed / (double)st.file_size : 0.0, st.chunks_done,
                st.chunk_count, st.finest_complete);
    }
    vxt_texture *t = vxt_stream_take(s);
    vxt_stream_destroy(s);
    return t;
}

static int cmd_trace(int argc, char **argv) {
    const char *path = NULL, *rays = NULL;
    int verbose = 0, partial = 0, lazy = 0, have_fp = 0;
    double fp[2] = {0, 0};
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--hit"))
            verbose = 1;
        else if (!strcmp(a, "--partial"))
            partial = 1;
        else if (!strcmp(a, "--lazy"))
            lazy = 1;
        else if (!strcmp(a, "--rays"))
            rays = need(argc, argv, &i);
        else if (!strcmp(a, "--footprint")) {
            fp[0] = parse_double(a, need(argc, argv, &i));
            fp[1] = parse_double(a, need(argc, argv, &i));
            if (!(fp[0] >= 0 && fp[1] >= 0)) die_usage("%s", "--footprint expects WIDTH SPREAD >= 0");
            have_fp = 1;
        } else if (a[0] == '-' && a[1])
            die_usage("trace: unknown option '%s'", a);
        else if (!path)
            path = a;
        else
            die_usage("trace: unexpected argument '%s'", a);
    }
    if (!path)
        die_usage("%s",
                  "usage: vxt trace FILE|- [--rays RAYS] [--hit] [--partial] [--lazy] "
                  "[--footprint WIDTH SPREAD] (rays: ox oy oz dx dy dz per line, from stdin without --rays)");
    int from_pipe = !strcmp(path, "-");
    if (from_pipe && !rays)
        die_usage("%s", "trace -: the texture comes from stdin, so the rays need --rays FILE");
    if (partial && !from_pipe) die_usage("%s", "--partial applies to a texture read from stdin ('-')");
    FILE *rf = stdin;
    const char *rname = "stdin";
    if (rays && strcmp(rays, "-")) {
        rf = fopen(rays, "r");
        rname = rays;
        if (!rf) {
            fprintf(stderr, "%s: %s: cannot open: %s\n", prog, rays, strerror(errno));
            return 1;
        }
    }
    vxt_texture *t;
    if (from_pipe) {
        t = stream_stdin_or_die(partial);
    } else if (lazy) {
        vxt_open_options oo;
        vxt_open_options_init(&oo);
        oo.lazy = 1;
        vxt_diag d;
        if (vxt_open_file(path, &oo, &t, &d) != VXT_OK) {
            fprintf(stderr, "%s: %s\n", prog, d.message);
            return 1;
        }
    } else {
        t = open_or_die(path);
    }
    char line[1024];
    long ln = 0;
    int rc = 0;
    while (fgets(line, sizeof line, rf)) {
        ln++;
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '#' || *p == '\n' || *p == '\r' || !*p) continue;
        double v[6];
        int n = 0;
        char *e = p;
        for (; n < 6; n++) {
            errno = 0;
            v[n] = strtod(e, &p);
            if (p == e || errno || !isfinite(v[n])) break;
            e = p;
        }
        while (*e == ' ' || *e == '\t' || *e == '\r' || *e == '\n')
            e++;
        if (n != 6 || *e) {
            fprintf(stderr, "%s: %s:%ld: expected 6 finite numbers 'ox oy oz dx dy dz'\n", prog, rname, ln);
            rc = 1;
            break;
        }
        vxt_hit h;
        if (have_fp)
            vxt_trace_footprint(t, v, v + 3, fp[0], fp[1], &h);
        else
            vxt_trace(t, v, v + 3, &h);
        if (verbose)
            printf("%.9g %.9g face=%d u=%.6g v=%.6g alpha=%.6g beta=%.6g flags=%u level=%g\n", h.tau,
                   h.transmittance, h.face, h.u, h.v, h.alpha, h.beta, h.flags, h.level);
        else
            printf("%.9g %.9g\n", h.tau, h.transmittance);
    }
    if (rf != stdin) fclose(rf);
    if (lazy) {
        vxt_io_stats io;
        vxt_texture_io_stats(t, &io);
        struct stat st;
        long long fsize = stat(path, &st) == 0 ? (long long)st.st_size : -1;
        fprintf(stderr, "%s: lazy: read %llu of %lld bytes (%llu chunks fetched of %zu)\n", prog,
                (unsigned long long)io.bytes_read, fsize, (unsigned long long)io.chunks_fetched,
                vxt_texture_chunk_count(t));
        vxt_diag d;
        if (vxt_texture_status(t, &d) != VXT_OK) {
            fprintf(stderr, "%s: %s\n", prog, d.message);
            rc = 1;
        }
    }
    vxt_texture_free(t);
    return rc;
}

/* ---------------------------------------------------------------- render */

typedef struct camera {
    double eye[3], fwd[3], right[3], up[3], tanh;
    int w, h;
} camera;

static void normalize3(double v[3]) {
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0)
        for (int i = 0; i < 3; i++)
            v[i] /= l;
}

static int camera_setup(camera *c, const double eye[3], const double at[3], const double up[3], double fov,
                        int w, int h) {
    memcpy(c->eye, eye, sizeof c->eye);
    for (int i = 0; i < 3; i++)
        c->fwd[i] = at[i] - eye[i];
    normalize3(c->fwd);
    const double *f = c->fwd;
    double r[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
    if (sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) < 1e-9) return -1;
    normalize3(r);
    memcpy(c->right, r, sizeof r);
    double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
    memcpy(c->up, u, sizeof u);
    c->tanh = tan(0.5 * fov * 3.14159265358979323846 / 180);
    c->w = w;
    c->h = h;
    return 0;
}

static void camera_ray(const camera *c, double px, double py, double d[3]) {
    double sx = (2 * px / c->w - 1) * c->tanh * c->w / c->h, sy = (1 - 2 * py / c->h) * c->tanh;
    for (int i = 0; i < 3; i++)
        d[i] = c->fwd[i] + sx * c->right[i] + sy * c->up[i];
    normalize3(d);
}

static char *suffixed(const char *path, const char *suffix) {
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash)) dot = path + strlen(path);
    size_t n = (size_t)(dot - path);
    char *s = malloc(n + strlen(suffix) + strlen(dot) + 1);
    if (!s) exit(1);
    memcpy(s, path, n);
    strcpy(s + n, suffix);
    strcat(s, dot);
    return s;
}

static int cmd_render(int argc, char **argv) {
    const char *path = NULL, *out = NULL, *ref = NULL;
    int w = 512, h = 512, have_eye = 0, have_at = 0, footprint = 0, spp = 1;
    double level = -1;
    double eye[3], at[3], up[3] = {0, 1, 0}, fov = 40;
    volume_args va;
    volume_args_init(&va);
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (volume_flag(argc, argv, &i, &va)) continue;
        if (!strcmp(a, "-o") || !strcmp(a, "--output"))
            out = need(argc, argv, &i);
        else if (!strcmp(a, "--size")) {
            w = (int)parse_long(a, need(argc, argv, &i), 1, 16384);
            h = (int)parse_long(a, need(argc, argv, &i), 1, 16384);
        } else if (!strcmp(a, "--eye"))
            read_vec3(argc, argv, &i, eye), have_eye = 1;
        else if (!strcmp(a, "--at"))
            read_vec3(argc, argv, &i, at), have_at = 1;
        else if (!strcmp(a, "--up"))
            read_vec3(argc, argv, &i, up);
        else if (!strcmp(a, "--fov"))
            fov = parse_double(a, need(argc, argv, &i));
        else if (!strcmp(a, "--reference"))
            ref = need(argc, argv, &i);
        else if (!strcmp(a, "--reference-spp"))
            spp = (int)parse_long(a, need(argc, argv, &i), 1, 64);
        else if (!strcmp(a, "--footprint"))
            footprint = 1;
        else if (!strcmp(a, "--level")) {
            level = parse_double(a, need(argc, argv, &i));
            if (!(level >= 0)) die_usage("--level expects a level >= 0, got '%s'", argv[i]);
        } else if (a[0] == '-' && a[1])
            die_usage("render: unknown option '%s'", a);
        else if (!path)
            path = a;
        else
            die_usage("render: unexpected argument '%s'", a);
    }
    if (!path || !out)
        die_usage("%s", "usage: vxt render FILE -o IMG.exr|IMG.png [--size W H] [--eye x y z] [--at x y z] "
                        "[--up x y z] [--fov DEG] [--footprint | --level L] [--reference SCENE|VOLUME "
                        "[--reference-spp N]]");
    if (!(fov > 0 && fov < 180)) {
        fprintf(stderr, "%s: --fov expects degrees in (0, 180), got %g\n", prog, fov);
        return EXIT_USAGE;
    }
    vxt_texture *t = open_or_die(path);
    vxt_info in;
    vxt_texture_info(t, &in);
    double c[3], ext = 0;
    for (int i = 0; i < 3; i++) {
        c[i] = 0.5 * (in.box_min[i] + in.box_max[i]);
        double e = in.box_max[i] - in.box_min[i];
        ext = e > ext ? e : ext;
    }
    if (!have_at) memcpy(at, c, sizeof at);
    if (!have_eye) { /* a three-quarter view that frames the box */
        double dir[3] = {0.45, 0.35, 1};
        normalize3(dir);
        for (int i = 0; i < 3; i++)
            eye[i] = c[i] + 2.2 * ext * dir[i];
    }
    camera cam;
    if (camera_setup(&cam, eye, at, up, fov, w, h) != 0) {
        fprintf(stderr, "%s: render: --up is parallel to the view direction\n", prog);
        return EXIT_USAGE;
    }
    size_t np = (size_t)w * h;
    float *img = malloc(np * sizeof(float));
    double *dirs = malloc(np * 3 * sizeof(double)), *taus = malloc(np * sizeof(double));
    double *origins = malloc(np * 3 * sizeof(double));
    if (!img || !dirs || !taus || !origins) {
        fprintf(stderr, "%s: out of memory\n", prog);
        return 1;
    }
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            camera_ray(&cam, x + 0.5, y + 0.5, dirs + 3 * i);
            memcpy(origins + 3 * i, eye, sizeof eye);
        }
    double t0 = now_s();
    /* a pixel's cone: its width grows by the pixel's size at unit focal distance */
    double spread = 2 * cam.tanh / h;
    if (footprint)
        for (size_t i = 0; i < np; i++)
            taus[i] = vxt_trace_footprint(t, origins + 3 * i, dirs + 3 * i, 0, spread, NULL);
    else if (level >= 0)
        for (size_t i = 0; i < np; i++)
            taus[i] = vxt_trace_level(t, origins + 3 * i, dirs + 3 * i, level, NULL);
    else
        vxt_trace_batch(t, np, origins, dirs, taus, NULL);
    double tv = now_s() - t0;
    for (size_t i = 0; i < np; i++)
        img[i] = (float)exp(-taus[i]);
    char err[512];
    int rc = 0;
    if (vxt_tool_write_image(out, w, h, img, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        rc = 1;
    }
    printf("rendered %s: %d x %d, vxt %.1f ns/ray%s\n", out, w, h, 1e9 * tv / (double)np,
           footprint ? " (footprint lookups)" : "");
    if (ref && rc == 0) {
        input refin;
        load_input(ref, &va, &refin);
        float *rimg = malloc(np * sizeof(float)), *eimg = malloc(np * sizeof(float));
        double *errs = malloc(np * sizeof(double));
        if (!rimg || !eimg || !errs) exit(1);
        t0 = now_s();
        for (int y = 0; y < h; y++) /* the pixel's mean transmittance over spp x spp stratified rays */
            for (int x = 0; x < w; x++) {
                double sum = 0, d[3];
                for (int sy = 0; sy < spp; sy++)
                    for (int sx = 0; sx < spp; sx++) {
                        if (spp == 1)
                            memcpy(d, dirs + 3 * ((size_t)y * w + x), sizeof d);
                        else
                            camera_ray(&cam, x + (sx + 0.5) / spp, y + (sy + 0.5) / spp, d);
                        sum += exp(-vxt_source_integrate(&refin.src, eye, d, 0, INFINITY));
                    }
                rimg[(size_t)y * w + x] = (float)(sum / (spp * spp));
            }
        double tr = now_s() - t0;
        double se = 0;
        for (size_t i = 0; i < np; i++) {
            errs[i] = (double)img[i] - rimg[i];
            se += errs[i] * errs[i];
            eimg[i] = (float)fabs(errs[i]);
        }
        vxt_errstats es;
        vxt_errstats_compute(errs, np, &es);
        double mse = se / (double)np;
        double psnr = mse > 0 ? 10 * log10(1 / mse) : INFINITY;
        char *rp = suffixed(out, "-ref"), *ep = suffixed(out, "-err");
        /* the error image is scaled x10 in the PNG so small errors show */
        if (strstr(out, ".png"))
            for (size_t i = 0; i < np; i++)
                eimg[i] = eimg[i] * 10 > 1 ? 1 : eimg[i] * 10;
        if (vxt_tool_write_image(rp, w, h, rimg, err, sizeof err) != 0 ||
            vxt_tool_write_image(ep, w, h, eimg, err, sizeof err) != 0) {
            fprintf(stderr, "%s: %s\n", prog, err);
            rc = 1;
        }
        printf("reference %s (exact, %d spp, %.1f ns/ray), error %s%s\n", rp, spp * spp,
               1e9 * tr / ((double)np * spp * spp), ep, strstr(out, ".png") ? " (|dT| x 10)" : " (|dT|)");
        printf("image |dT|: mean %.3g, p99 %.3g, max %.3g, PSNR %.2f dB\n", es.mean, es.p99, es.max, psnr);
        free(rp);
        free(ep);
        free(rimg);
        free(eimg);
        free(errs);
        free_input(&refin);
    }
    free(img);
    free(dirs);
    free(taus);
    free(origins);
    vxt_texture_free(t);
    return rc;
}

/* ---------------------------------------------------------------- eval */

static int cmd_eval(int argc, char **argv) {
    const char *path = NULL, *ref = NULL;
    long n = 100000, seed = 1;
    int json = 0;
    volume_args va;
    volume_args_init(&va);
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (volume_flag(argc, argv, &i, &va)) continue;
        if (!strcmp(a, "--reference"))
            ref = need(argc, argv, &i);
        else if (!strcmp(a, "--rays"))
            n = parse_long(a, need(argc, argv, &i), 1, 100000000);
        else if (!strcmp(a, "--seed"))
            seed = parse_long(a, need(argc, argv, &i), 0, 2147483647);
        else if (!strcmp(a, "--json"))
            json = 1;
        else if (a[0] == '-' && a[1])
            die_usage("eval: unknown option '%s'", a);
        else if (!path)
            path = a;
        else
            die_usage("eval: unexpected argument '%s'", a);
    }
    if (!path || !ref)
        die_usage("%s", "usage: vxt eval FILE --reference SCENE [--rays N] [--seed S] [--json]");
    vxt_texture *t = open_or_die(path);
    input src;
    load_input(ref, &va, &src);
    vxt_info in;
    vxt_texture_info(t, &in);
    double *o = malloc((size_t)n * 3 * sizeof(double)), *d = malloc((size_t)n * 3 * sizeof(double));
    double *tv = malloc((size_t)n * sizeof(double)), *te = malloc((size_t)n * sizeof(double));
    double *e1 = malloc((size_t)n * sizeof(double)), *e2 = malloc((size_t)n * sizeof(double));
    if (!o || !d || !tv || !te || !e1 || !e2) {
        fprintf(stderr, "%s: out of memory\n", prog);
        return 1;
    }
    vxt_rng rng = {(uint64_t)seed * 0x9E3779B97F4A7C15ull + 12345};
    for (long i = 0; i < n; i++)
        vxt_random_ray(&rng, in.box_min, in.box_max, o + 3 * i, d + 3 * i);
    /* Best of three passes: the first also pays for page faults on the outputs. */
    double time_vxt = INFINITY, time_ref = INFINITY;
    for (int pass = 0; pass < 3; pass++) {
        double t0 = now_s();
        vxt_trace_batch(t, (size_t)n, o, d, tv, NULL);
        double el = now_s() - t0;
        time_vxt = el < time_vxt ? el : time_vxt;
        t0 = now_s();
        for (long i = 0; i < n; i++)
            te[i] = vxt_source_integrate(&src.src, o + 3 * i, d + 3 * i, 0, INFINITY);
        el = now_s() - t0;
        time_ref = el < time_ref ? el : time_ref;
    }
    double mean_tau = 0, max_tau = 0;
    for (long i = 0; i < n; i++) {
        e1[i] = tv[i] - te[i];
        e2[i] = exp(-tv[i]) - exp(-te[i]);
        mean_tau += te[i];
        if (te[i] > max_tau) max_tau = te[i];
    }
    mean_tau /= (double)n;
    /* Error by incidence angle from the entry face's normal: where grazing hurts. */
    static const double edges[5] = {0, 30, 60, 80, 90.0001};
    double bmax[4] = {0}, bsum2[4] = {0};
    long bcount[4] = {0};
    for (long i = 0; i < n; i++) {
        vxt_hit h;
        vxt_trace(t, o + 3 * i, d + 3 * i, &h);
        if (h.face < 0) continue;
        double ta = tan(h.alpha), tb = tan(h.beta);
        double inc = acos(1 / sqrt(1 + ta * ta + tb * tb)) * 180 / 3.14159265358979323846;
        if (!isfinite(inc)) inc = 90;
        for (int b = 0; b < 4; b++)
            if (inc >= edges[b] && inc < edges[b + 1]) {
                double e = fabs(e2[i]);
                bmax[b] = e > bmax[b] ? e : bmax[b];
                bsum2[b] += e * e;
                bcount[b]++;
            }
    }
    vxt_errstats st, sT;
    vxt_errstats_compute(e1, (size_t)n, &st);
    vxt_errstats_compute(e2, (size_t)n, &sT);
    struct stat fs;
    long long fsize = stat(path, &fs) == 0 ? (long long)fs.st_size : -1;
    if (json)
        printf("{\"file\": \"%s\", \"file_bytes\": %lld, \"rays\": %ld, \"param\": \"%s\", \"angles\": %u, "
               "\"tau_mean\": %.6g, \"tau_max\": %.6g, "
               "\"dtau\": {\"max\": %.6g, \"p99\": %.6g, \"p50\": %.6g, \"rms\": %.6g}, "
               "\"dT\": {\"max\": %.6g, \"p99\": %.6g, \"p50\": %.6g, \"rms\": %.6g}, "
               "\"ns_per_ray_vxt\": %.2f, \"ns_per_ray_exact\": %.2f, "
               "\"dT_max_by_incidence\": [%.6g, %.6g, %.6g, %.6g]}\n",
               path, fsize, n, param_name(in.param), in.angles[0], mean_tau, max_tau, st.max, st.p99, st.p50,
               st.rms, sT.max, sT.p99, sT.p50, sT.rms, 1e9 * time_vxt / (double)n, 1e9 * time_ref / (double)n,
               bmax[0], bmax[1], bmax[2], bmax[3]);
    else {
        char kind[64] = "face-pair tables";
        if (in.param != VXT_PARAM_PAIRS)
            snprintf(kind, sizeof kind, "%s %u x %u directions", param_name(in.param), in.angles[0],
                     in.angles[1]);
        printf("%s: %lld bytes, %s, %ld random lines through the box (tau mean %.3g, max %.3g)\n", path,
               fsize, kind, n, mean_tau, max_tau);
        printf("  |dtau|: max %.4g  p99 %.4g  p50 %.4g  rms %.4g\n", st.max, st.p99, st.p50, st.rms);
        printf("  |dT|:   max %.4g  p99 %.4g  p50 %.4g  rms %.4g\n", sT.max, sT.p99, sT.p50, sT.rms);
        for (int b = 0; b < 4; b++)
            printf("  |dT| at incidence %2.0f-%2.0f deg: max %.4g  rms %.4g  (%ld rays)\n", edges[b],
                   floor(edges[b + 1]), bmax[b], bcount[b] ? sqrt(bsum2[b] / (double)bcount[b]) : 0.0,
                   bcount[b]);
        printf("  time:   vxt %.1f ns/ray, exact %s %.1f ns/ray (one thread, best of 3)\n",
               1e9 * time_vxt / (double)n, src.scene ? "closed form" : "voxel integral",
               1e9 * time_ref / (double)n);
    }
    free(o);
    free(d);
    free(tv);
    free(te);
    free(e1);
    free(e2);
    free_input(&src);
    vxt_texture_free(t);
    return 0;
}

static void usage(FILE *f) {
    fprintf(
        f,
        "vxt %s: volumetric textures (optical depth on the faces of a box)\n\n"
        "usage:\n"
        "  vxt bake SCENE|VOLUME -o OUT.vxt [--cells N] [--angles N] [--param hemioct|paper|pairs]\n"
        "           [--layout nodes|centres] [--interp bilinear|cubic] [--threads N] [--half] [--tile N]\n"
        "           [--box x0 y0 z0 x1 y1 z1]\n"
        "           [--max-error E | --max-tau-error E]  (quadtree tables; angles 2^L + 1; without\n"
        "            --cells/--angles the baker picks them: p99 error <= E on held-out lines)\n"
        "           [--auto-rays N]  (held-out lines for that choice, default 3000)\n"
        "           [--lines-once]  (store each line at one end only: about half the bytes)\n"
        "           [--levels N]  (levels of detail, 0 = default pyramid, 1 = finest only)\n"
        "           [--quiet] [volume flags]\n"
        "  vxt info FILE [--json] [--chunks]\n"
        "  vxt verify FILE...\n"
        "  vxt trace FILE [--hit] [--lazy] [--footprint WIDTH SPREAD] [--rays RAYS]\n"
        "           rays (ox oy oz dx dy dz a line) from RAYS or stdin; --lazy reads only the chunks needed\n"
        "  vxt trace - --rays RAYS [--partial] [--hit]   the texture streamed from stdin (a pipe)\n"
        "  vxt render FILE -o IMG.exr|IMG.png [--size W H] [--eye x y z] [--at x y z]\n"
        "           [--up x y z] [--fov DEG] [--footprint | --level L] [--reference SCENE|VOLUME\n"
        "           [--reference-spp N]] [volume flags]\n"
        "  vxt eval FILE --reference SCENE|VOLUME [--rays N] [--seed S] [--json] [volume flags]\n"
        "  vxt help | --version\n\n"
        "SCENE is text, one item a line ('#' comments):\n"
        "  box xmin ymin zmin xmax ymax zmax\n"
        "  gaussian cx cy cz sigma density\n"
        "  sphere cx cy cz radius density\n"
        "  noise cx cy cz rx ry rz density octaves seed   (procedural cloud)\n"
        "VOLUME is a NRRD (.nhdr, .nrrd), a raw file (.raw, with --dims and --type) or an\n"
        "OpenVDB float grid (.vdb, --grid NAME; when built with OpenVDB).\n"
        "volume flags: --scale S  --filter trilinear|nearest  --dims X Y Z  --type u8|u16|i16|f32\n"
        "  --endian little|big  --spacing x y z  --origin x y z  --transfer v:e,v:e,...  --grid NAME\n",
        VXT_VERSION_STRING);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[1];
    int n = argc - 2;
    char **rest = argv + 2;
    if (!strcmp(cmd, "bake")) return cmd_bake(n, rest);
    if (!strcmp(cmd, "info")) return cmd_info(n, rest);
    if (!strcmp(cmd, "verify")) return cmd_verify(n, rest);
    if (!strcmp(cmd, "trace")) return cmd_trace(n, rest);
    if (!strcmp(cmd, "render")) return cmd_render(n, rest);
    if (!strcmp(cmd, "eval")) return cmd_eval(n, rest);
    if (!strcmp(cmd, "help") || !strcmp(cmd, "--help") || !strcmp(cmd, "-h")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(cmd, "--version")) {
        printf("vxt %s (container %d.%d)\n", VXT_VERSION_STRING, VXT_FORMAT_MAJOR, VXT_FORMAT_MINOR);
        return 0;
    }
    fprintf(stderr, "%s: unknown command '%s'\n", prog, cmd);
    usage(stderr);
    return EXIT_USAGE;
}
