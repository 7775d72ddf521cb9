/* What the tool's two EXR writers share (image.c: images; exr_tables.c: vxt
 * export): one part's scanlines from planes, and the finish that keeps a
 * failed write from leaving a file.  Only with OpenEXRCore (VXT_TOOL_EXR). */
#ifndef VXT_TOOL_EXR_WRITE_H
#define VXT_TOOL_EXR_WRITE_H

#include <openexr.h>
#include <stddef.h>

/* Encode every scanline chunk of `part` (w x h samples): the channel named
 * names[c] from planes[c], rows of w samples of `type` (half or float). */
exr_result_t vxt_tool_exr_scanlines(exr_context_t ctx, int part, int32_t w, int32_t h, int nch,
                                    const char *const *names, const void *const *planes,
                                    exr_pixel_type_t type);
/* Finish a write begun with EXR_INTERMEDIATE_TEMP_FILE: after a failure (rc)
 * the temporary file is removed.  0, or -1 with the reason in err. */
int vxt_tool_exr_finish(exr_context_t *ctx, exr_result_t rc, const char *path, char *err, size_t errsz);

#endif
