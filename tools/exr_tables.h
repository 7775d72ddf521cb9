/* vxt export's EXR writer: a texture's exported levels as the parts of one
 * OpenEXR file (docs/gpu.md). */
#ifndef VXT_TOOL_EXR_TABLES_H
#define VXT_TOOL_EXR_TABLES_H

#include "vxt.h"

#include <stddef.h>

/* One level: its layout and width x (height * layers) samples of `type`; or,
 * with toward_g set, the radiance (or emission) tables in level 0's layout:
 * pixels toward the pair's face f, toward_g toward g, the part named `name`. */
typedef struct vxt_tool_table_part {
    const vxt_export_layout *layout;
    vxt_sample_type type;
    const void *pixels;
    const void *toward_g;
    const char *name; /* with toward_g: "radiance" or "emission" */
} vxt_tool_table_part;

/* Write the parts (named level<L>, channel "tau"; the radiance part
 * "radiance", channels "radiance.f" and "radiance.g", the emission part the
 * same as "emission.*"; the geometry in vxt* attributes) atomically.  0 on
 * success, else -1 with the reason in err. */
int vxt_tool_write_table_exr(const char *path, const vxt_info *in, int nparts,
                             const vxt_tool_table_part *parts, char *err, size_t errsz);

#endif
