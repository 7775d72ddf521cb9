/* What the vxt tool's subcommands share: flag parsing that exits with a usage
 * error, inputs (scene files and voxel grids), timing. */
#ifndef VXT_TOOL_H
#define VXT_TOOL_H

#include "vxt.h"

#include <stdio.h>

#define EXIT_USAGE  2
#define param_name  vxt_param_name
#define interp_name vxt_interp_name

extern const char *const prog;

/* Print "vxt: <fmt with arg>" and the hint to run vxt help; exit 2. */
void die_usage(const char *fmt, const char *arg);
double now_s(void);
/* A flag's integer in [lo, hi] or its double; a bad value is a usage error. */
long parse_long(const char *flag, const char *s, long lo, long hi);
double parse_double(const char *flag, const char *s);
/* The value after flag argv[*i] (advancing *i), or a usage error. */
const char *need(int argc, char **argv, int *i);
void read_vec3(int argc, char **argv, int *i, double v[3]);
/* Open a .vxt file or a scene file, or exit 1 with the reader's message. */
vxt_texture *open_or_die(const char *path);
vxt_scene *scene_or_die(const char *path);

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

void volume_args_init(volume_args *va);
/* Consume a volume flag at argv[*i]; 0 if it is not one. */
int volume_flag(int argc, char **argv, int *i, volume_args *va);

typedef struct input {
    vxt_scene *scene;
    vxt_volume *volume;
    vxt_source src;
    const char *kind;
} input;

/* A scene file or a voxel grid, by its name, as a source; exits 1 on failure. */
void load_input(const char *path, const volume_args *va, input *in);
void free_input(input *in);

/* The subcommands (one file each); argv holds the arguments after the verb. */
int cmd_bake(int argc, char **argv);
int cmd_info(int argc, char **argv);
int cmd_verify(int argc, char **argv);
int cmd_trace(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_eval(int argc, char **argv);

#endif
