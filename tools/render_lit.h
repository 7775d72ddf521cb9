/* vxt render --lit (render_lit.c). */
#ifndef VXT_TOOL_RENDER_LIT_H
#define VXT_TOOL_RENDER_LIT_H

#include "tool.h"

/* A pinhole view: one unit world direction a pixel centre from eye. */
typedef struct lit_view {
    const double *eye, *dirs;
    const double *w2o; /* world to the reference's (the texture's object) space, or NULL */
    int w, h;
    int threads; /* 0: every core */
} lit_view;

/* Render R, G, B (the radiance a trace answers) and A = 1 - T to out; with
 * ref, the exact lit reference to ref_path, |dL| to err_path, and the image
 * statistics printed.  0 on success. */
int render_lit(const vxt_texture *t, const lit_view *v, const char *out, const input *ref,
               const vxt_lighting *L, const char *ref_path, const char *err_path);

#endif
