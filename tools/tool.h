/* What the vxt tool's subcommands share: flag parsing that exits with a usage
 * error, inputs (scene files and voxel grids), timing. */
#ifndef VXT_TOOL_H
#define VXT_TOOL_H

#include "stats.h"
#include "vxt.h"

#include <stdio.h>

#define EXIT_USAGE  2
#define param_name  vxt_param_name
#define interp_name vxt_interp_name

extern const char *const prog;

/* Print the whole usage, or one subcommand's (vxt help VERB, vxt VERB --help). */
void tool_usage(FILE *f);
void tool_usage_of(const char *verb, FILE *f);
/* Print "vxt: <fmt with arg>" and the hint to run vxt help; exit 2. */
void die_usage(const char *fmt, const char *arg);
/* A flag's integer in [lo, hi] or its double; a bad value is a usage error. */
long parse_long(const char *flag, const char *s, long lo, long hi);
double parse_double(const char *flag, const char *s);
/* The value after flag argv[*i] (advancing *i), or a usage error. */
const char *need(int argc, char **argv, int *i);
void read_vec3(int argc, char **argv, int *i, double v[3]);
/* Open a .vxt file or a scene file, or exit 1 with the reader's message. */
/* Open header, blocks and index only (chunks on demand); exits 1 on failure. */
vxt_texture *open_lazy_or_die(const char *path);
/* Open a file whole (half: face-pair tables held as binary16), or exit 1 with its error. */
/* Open a file whole, its face-pair tables held as `resident` (vxt_resident); exits on failure. */
vxt_texture *open_or_die(const char *path, int resident);
/* OPT_CHOICE parser of --resident f32|f16|q8 into an int. */
int parse_resident(const char *s, void *dst);
vxt_scene *scene_or_die(const char *path);

/* How to read a volume: flags shared by bake, render and eval. */
typedef struct volume_args {
    vxt_volume_options opt;
    uint32_t dims[3];
    int have_dims, big;
    vxt_voxel_type type;
    double spacing[3], origin[3];
    double tv[64], te[64];
    const char *grid;     /* OpenVDB grid name */
    const char *emission; /* --emission GRID: a file of its own, or a grid of the OpenVDB input */
} volume_args;

void volume_args_init(volume_args *va);
/* Consume a volume flag at argv[*i]; 0 if it is not one. */
int volume_flag(int argc, char **argv, int *i, volume_args *va);

typedef struct input {
    vxt_scene *scene;
    vxt_volume *volume;
    vxt_source src;
    const char *kind;
    struct input *emission; /* --emission's source (NULL: none), in the same frame */
} input;

/* A scene file or a voxel grid, by its name, as a source (with --emission,
 * the emission's too); exits 1 on failure, 2 when --emission names nothing. */
void load_input(const char *path, const volume_args *va, input *in);
void free_input(input *in);
/* The exact lit reference's light: what the file recorded, its emission from
 * ref's --emission or, for an OpenVDB reference, the grid the file names;
 * exits 2 when the file has emission tables and the reference has none. */
void lit_lighting(const vxt_info *in, input *ref, const char *ref_path, vxt_lighting *L);

/* A subcommand's options, parsed by one table: each names its flag (and an
 * alias), what it takes and where it goes.  `seen` (may be NULL) is set to 1
 * when the flag is given. */
typedef enum opt_kind {
    OPT_SET,    /* no value: *(int *)dst = value */
    OPT_INT,    /* a long in [lo, hi] into *(int *)dst */
    OPT_LONG,   /* the same into *(long *)dst */
    OPT_DOUBLE, /* *(double *)dst */
    OPT_STRING, /* *(const char **)dst */
    OPT_VEC3,   /* three doubles into (double *)dst */
    OPT_VEC4,   /* four */
    OPT_VEC6,   /* six */
    OPT_PAIR,   /* two numbers: lo..hi longs into ((int *)dst)[0..1], or with hi < lo two doubles */
    OPT_CHOICE  /* parse(value, dst) returns 0 if the name is known; `expects` says which are */
} opt_kind;

typedef struct opt {
    const char *name, *alias;
    opt_kind kind;
    void *dst;
    long lo, hi;
    int value;
    int *seen;
    int (*parse)(const char *s, void *dst);
    const char *expects;
} opt;

/* Parse a subcommand's arguments: options from the table (volume flags too
 * when va is not NULL), the rest positional into pos[0 .. npos-1] in order.
 * Unknown options and extra arguments are usage errors naming the verb. */
void parse_args(const char *verb, int argc, char **argv, const opt *opts, size_t nopts, volume_args *va,
                const char **pos, int npos);

/* The subcommands (one file each); argv holds the arguments after the verb. */
int cmd_bake(int argc, char **argv);
int cmd_info(int argc, char **argv);
int cmd_verify(int argc, char **argv);
int cmd_trace(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_eval(int argc, char **argv);
int cmd_export(int argc, char **argv);
int cmd_merge(int argc, char **argv);

#endif
