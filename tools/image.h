/* Image export for the vxt tool: OpenEXR (float, through OpenEXRCore) and PNG. */
#ifndef VXT_TOOL_IMAGE_H
#define VXT_TOOL_IMAGE_H

#include <stddef.h>

/* Write `nch` float32 planes of w*h pixels named `names` as a ZIP-compressed
 * scanline EXR (atomically: temporary file, then rename).  0 on success, else
 * an error message is written to `err`. */
int vxt_tool_write_exr(const char *path, int w, int h, int nch, const char *const *names,
                       const float *const *planes, char *err, size_t errsz);
/* Read the depth channel ("Z", else "depth") of part 0 of a scanline EXR
 * whose data window is w x h into z (float); 0, or -1 with the reason. */
int vxt_tool_read_exr_depth(const char *path, int w, int h, float *z, char *err, size_t errsz);
/* Write an 8-bit grey PNG of v in [0, 1], sRGB-encoded (atomically). */
int vxt_tool_write_png(const char *path, int w, int h, const float *v, char *err, size_t errsz);
/* The same for RGB (3 interleaved floats a pixel). */
int vxt_tool_write_png_rgb(const char *path, int w, int h, const float *rgb, char *err, size_t errsz);
/* Write premultiplied R, G, B, A planes by extension: an EXR with channels R, G,
 * B, A, or a PNG of the colour over black (clipped at 1, sRGB-encoded). */
int vxt_tool_write_rgba(const char *path, int w, int h, const float *const planes[4], char *err,
                        size_t errsz);
/* Whether path can take an image: a known extension this vxt was built to
 * write, in a directory that exists and is writable.  0 if so, else -1 with
 * the reason in err.  Called before any work is done. */
int vxt_tool_check_image_path(const char *path, char *err, size_t errsz);
/* Write by extension (.exr or .png); anything else is an error. */
int vxt_tool_write_image(const char *path, int w, int h, const float *v, char *err, size_t errsz);

#endif
