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
    double el = now_s() - p->start;
    fprintf(stderr, "\rbaking [%.*s%*s] %3d%%  %.1fs", bar,
            "========================================", 40 - bar, "", pct, el);
    if (f >= 1) fputc('\n', stderr);
    return 0;
}

int cmd_bake(int argc, char **argv) {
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
