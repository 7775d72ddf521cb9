/* Flag parsing and inputs shared by the subcommands. */
#include "tool.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

const char *const prog = "vxt";

void die_usage(const char *fmt, const char *arg) {
    fprintf(stderr, "%s: ", prog);
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n(run '%s help' for usage)\n", prog);
    exit(EXIT_USAGE);
}

long parse_long(const char *flag, const char *s, long lo, long hi) {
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

double parse_double(const char *flag, const char *s) {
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
const char *need(int argc, char **argv, int *i) {
    if (*i + 1 >= argc) die_usage("%s needs a value", argv[*i]);
    return argv[++*i];
}

void read_vec3(int argc, char **argv, int *i, double v[3]) {
    const char *flag = argv[*i];
    for (int k = 0; k < 3; k++) {
        if (*i + 1 >= argc) die_usage("%s needs three numbers", flag);
        v[k] = parse_double(flag, argv[++*i]);
    }
}

int parse_resident(const char *s, void *dst) {
    for (int f = VXT_RESIDENT_F32; f <= VXT_RESIDENT_Q8; f++)
        if (!strcmp(s, vxt_resident_name((vxt_resident)f))) {
            *(int *)dst = f;
            return 0;
        }
    return -1;
}

vxt_texture *open_or_die(const char *path, int resident) {
    vxt_texture *t = NULL;
    vxt_diag d;
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.resident = resident;
    vxt_result r = vxt_open_file(path, &oo, &t, &d);
    if (r != VXT_OK) {
        fprintf(stderr, "%s: %s (%s)\n", prog, d.message, vxt_strerror(r));
        exit(1);
    }
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    if (resident && in.resident == VXT_RESIDENT_F32)
        fprintf(stderr,
                "%s: %s: per-face tables, read as float32 (--resident and --half hold face-pair tables)\n",
                prog, path);
    return t;
}

vxt_texture *open_lazy_or_die(const char *path) {
    vxt_texture *t = NULL;
    vxt_diag d;
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.lazy = 1;
    vxt_result r = vxt_open_file(path, &oo, &t, &d);
    if (r != VXT_OK) {
        fprintf(stderr, "%s: %s (%s)\n", prog, d.message, vxt_strerror(r));
        exit(1);
    }
    return t;
}

vxt_scene *scene_or_die(const char *path) {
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

/* ---------------------------------------------------------------- inputs */

void volume_args_init(volume_args *va) {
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
int volume_flag(int argc, char **argv, int *i, volume_args *va) {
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
    } else if (!strcmp(a, "--emission")) {
        va->emission = need(argc, argv, i);
    } else {
        return 0;
    }
    return 1;
}

static int ends_with(const char *s, const char *suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && !strcmp(s + n - m, suffix);
}

/* --emission GRID: a file GRID names (any input), else grid GRID of the
 * OpenVDB input at path; read with the default volume options. */
static input *load_emission(const char *grid, const char *path) {
    input *e = calloc(1, sizeof *e);
    if (!e) exit(1);
    volume_args ev;
    volume_args_init(&ev);
    if (access(grid, R_OK) == 0) {
        load_input(grid, &ev, e);
        return e;
    }
    char msg[1024];
    if (!ends_with(path, ".vdb")) {
        snprintf(msg, sizeof msg, "%s: no such file, and %s is not an OpenVDB file whose grid it could name",
                 grid, path);
        die_usage("--emission %s", msg);
    }
    vxt_diag d;
    if (vxt_volume_load_vdb(path, grid, &ev.opt, &e->volume, &d) != VXT_OK) {
        snprintf(msg, sizeof msg, "%s: %s", grid, d.message);
        die_usage("--emission %s", msg);
    }
    e->kind = "vdb";
    vxt_source_from_volume(e->volume, &e->src);
    return e;
}

void lit_lighting(const vxt_info *in, input *ref, const char *ref_path, vxt_lighting *L) {
    vxt_lighting_init(L);
    memcpy(L->dir, in->light_dir, sizeof L->dir);
    memcpy(L->color, in->light_color, sizeof L->color);
    memcpy(L->albedo, in->albedo, sizeof L->albedo);
    L->phase_g = in->phase_g;
    if (!in->emission) return;
    if (!ref->emission && ends_with(ref_path, ".vdb") && in->emission_name[0])
        ref->emission = load_emission(in->emission_name, ref_path);
    if (!ref->emission)
        die_usage("the file's radiance includes emission (grid '%s'): name its source for the reference with "
                  "--emission GRID",
                  in->emission_name);
    L->emission = &ref->emission->src;
    L->emission_scale = in->emission_scale;
    memcpy(L->emission_color, in->emission_color, sizeof L->emission_color);
}

/* A scene file, a NRRD (.nhdr/.nrrd) or a raw volume (.raw with --dims/--type). */
void load_input(const char *path, const volume_args *va, input *in) {
    memset(in, 0, sizeof *in);
    vxt_diag d;
    vxt_result r = VXT_OK;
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
    }
    if (r != VXT_OK) {
        fprintf(stderr, "%s: %s\n", prog, d.message);
        exit(1);
    }
    if (in->volume) vxt_source_from_volume(in->volume, &in->src);
    if (va->emission) in->emission = load_emission(va->emission, path);
}

void free_input(input *in) {
    vxt_scene_free(in->scene);
    vxt_volume_free(in->volume);
    if (in->emission) {
        free_input(in->emission);
        free(in->emission);
        in->emission = NULL;
    }
}

/* ---------------------------------------------------------------- bake */

static const opt *find_opt(const opt *opts, size_t n, const char *a) {
    for (size_t k = 0; k < n; k++)
        if (!strcmp(a, opts[k].name) || (opts[k].alias && !strcmp(a, opts[k].alias))) return &opts[k];
    return NULL;
}

static void take_opt(const opt *o, int argc, char **argv, int *i) {
    const char *a = argv[*i];
    switch (o->kind) {
    case OPT_SET: *(int *)o->dst = o->value; break;
    case OPT_INT: *(int *)o->dst = (int)parse_long(a, need(argc, argv, i), o->lo, o->hi); break;
    case OPT_LONG: *(long *)o->dst = parse_long(a, need(argc, argv, i), o->lo, o->hi); break;
    case OPT_DOUBLE: *(double *)o->dst = parse_double(a, need(argc, argv, i)); break;
    case OPT_STRING: *(const char **)o->dst = need(argc, argv, i); break;
    case OPT_VEC3: read_vec3(argc, argv, i, o->dst); break;
    case OPT_VEC4:
        read_vec3(argc, argv, i, o->dst);
        ((double *)o->dst)[3] = parse_double(a, need(argc, argv, i));
        break;
    case OPT_VEC6:
        read_vec3(argc, argv, i, o->dst);
        read_vec3(argc, argv, i, (double *)o->dst + 3);
        break;
    case OPT_PAIR:
        for (int k = 0; k < 2; k++) {
            const char *v = need(argc, argv, i);
            if (o->hi >= o->lo)
                ((int *)o->dst)[k] = (int)parse_long(a, v, o->lo, o->hi);
            else
                ((double *)o->dst)[k] = parse_double(a, v);
        }
        break;
    case OPT_CHOICE: {
        const char *v = need(argc, argv, i);
        if (o->parse(v, o->dst)) {
            char msg[160];
            snprintf(msg, sizeof msg, "%s expects %s, got '%%s'", o->name, o->expects);
            die_usage(msg, v);
        }
        break;
    }
    }
    if (o->seen) *o->seen = 1;
}

void parse_args(const char *verb, int argc, char **argv, const opt *opts, size_t nopts, volume_args *va,
                const char **pos, int npos) {
    int have = 0;
    char msg[96];
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            tool_usage_of(verb, stdout);
            exit(0);
        }
        if (va && volume_flag(argc, argv, &i, va)) continue;
        const opt *o = find_opt(opts, nopts, a);
        if (o) {
            take_opt(o, argc, argv, &i);
        } else if (a[0] == '-' && a[1]) {
            snprintf(msg, sizeof msg, "%s: unknown option '%%s'", verb);
            die_usage(msg, a);
        } else if (have < npos) {
            pos[have++] = a;
        } else {
            snprintf(msg, sizeof msg, "%s: unexpected argument '%%s'", verb);
            die_usage(msg, a);
        }
    }
}
