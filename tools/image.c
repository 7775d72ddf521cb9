/* Image export: EXR through OpenEXR's C API, PNG through libpng.  Either may be
 * missing at configure time (VXT_TOOL_EXR, VXT_TOOL_PNG unset): the tool then
 * refuses that format by name instead of failing to build. */
#include "image.h"
#include "stats.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef VXT_TOOL_EXR
#include "exr_write.h"

exr_result_t vxt_tool_exr_scanlines(exr_context_t ctx, int part, int32_t w, int32_t h, int nch,
                                    const char *const *names, const void *const *planes,
                                    exr_pixel_type_t type) {
    int32_t lines = 1, bpe = type == EXR_PIXEL_HALF ? 2 : 4;
    exr_result_t rc = exr_get_scanlines_per_chunk(ctx, part, &lines);
    exr_encode_pipeline_t enc;
    memset(&enc, 0, sizeof enc);
    int have_enc = 0;
    for (int32_t y = 0; y < h && rc == EXR_ERR_SUCCESS; y += lines) {
        exr_chunk_info_t ci;
        rc = exr_write_scanline_chunk_info(ctx, part, y, &ci);
        if (rc != EXR_ERR_SUCCESS) break;
        rc = have_enc ? exr_encoding_update(ctx, part, &ci, &enc)
                      : exr_encoding_initialize(ctx, part, &ci, &enc);
        if (rc != EXR_ERR_SUCCESS) break;
        for (int c = 0; c < enc.channel_count; c++) {
            exr_coding_channel_info_t *ch = &enc.channels[c];
            int src = 0;
            for (int k = 0; k < nch; k++)
                if (!strcmp(ch->channel_name, names[k])) src = k;
            ch->encode_from_ptr = (const uint8_t *)planes[src] + (size_t)ci.start_y * w * bpe;
            ch->user_pixel_stride = bpe;
            ch->user_line_stride = w * bpe;
            ch->user_bytes_per_element = (int16_t)bpe;
            ch->user_data_type = type;
        }
        if (!have_enc) rc = exr_encoding_choose_default_routines(ctx, part, &enc);
        have_enc = 1;
        if (rc == EXR_ERR_SUCCESS) rc = exr_encoding_run(ctx, part, &enc);
    }
    if (have_enc) exr_encoding_destroy(ctx, &enc);
    return rc;
}

int vxt_tool_exr_finish(exr_context_t *ctx, exr_result_t rc, const char *path, char *err, size_t errsz) {
    if (rc == EXR_ERR_SUCCESS)
        rc = exr_finish(ctx);
    else
        exr_finish(ctx); /* with a failed write pending, this removes the temporary file */
    if (rc == EXR_ERR_SUCCESS) return 0;
    snprintf(err, errsz, "%s: OpenEXR: %s", path, exr_get_default_error_message(rc));
    return -1;
}

int vxt_tool_write_exr(const char *path, int w, int h, int nch, const char *const *names,
                       const float *const *planes, char *err, size_t errsz) {
    exr_context_t ctx = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    int part = 0;
    exr_result_t rc = exr_start_write(&ctx, path, EXR_INTERMEDIATE_TEMP_FILE, &init);
    if (rc == EXR_ERR_SUCCESS) rc = exr_add_part(ctx, "main", EXR_STORAGE_SCANLINE, &part);
    if (rc == EXR_ERR_SUCCESS) rc = exr_initialize_required_attr_simple(ctx, part, w, h, EXR_COMPRESSION_ZIP);
    for (int c = 0; c < nch && rc == EXR_ERR_SUCCESS; c++)
        rc = exr_add_channel(ctx, part, names[c], EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1);
    if (rc == EXR_ERR_SUCCESS) rc = exr_write_header(ctx);
    if (rc == EXR_ERR_SUCCESS)
        rc =
            vxt_tool_exr_scanlines(ctx, part, w, h, nch, names, (const void *const *)planes, EXR_PIXEL_FLOAT);
    return vxt_tool_exr_finish(&ctx, rc, path, err, errsz);
}
/* Each scanline chunk's `ci`-th channel into z (float, rows of w). */
static exr_result_t read_channel(exr_const_context_t c, int ci, int32_t w, int32_t h, float *z) {
    int32_t lines = 1;
    exr_result_t rc = exr_get_scanlines_per_chunk(c, 0, &lines);
    exr_decode_pipeline_t dec;
    memset(&dec, 0, sizeof dec);
    int have = 0;
    for (int32_t y = 0; y < h && rc == EXR_ERR_SUCCESS; y += lines) {
        exr_chunk_info_t info;
        rc = exr_read_scanline_chunk_info(c, 0, y, &info);
        if (rc == EXR_ERR_SUCCESS)
            rc = have ? exr_decoding_update(c, 0, &info, &dec) : exr_decoding_initialize(c, 0, &info, &dec);
        if (rc != EXR_ERR_SUCCESS) break;
        for (int k = 0; k < dec.channel_count; k++) /* only the depth channel is decoded */
            dec.channels[k].decode_to_ptr = NULL;
        exr_coding_channel_info_t *ch = &dec.channels[ci];
        ch->decode_to_ptr = (uint8_t *)(z + (size_t)info.start_y * w);
        ch->user_pixel_stride = 4;
        ch->user_line_stride = w * 4;
        ch->user_bytes_per_element = 4;
        ch->user_data_type = EXR_PIXEL_FLOAT;
        if (!have) rc = exr_decoding_choose_default_routines(c, 0, &dec);
        have = 1;
        if (rc == EXR_ERR_SUCCESS) rc = exr_decoding_run(c, 0, &dec);
    }
    if (have) exr_decoding_destroy(c, &dec);
    return rc;
}

int vxt_tool_read_exr_depth(const char *path, int w, int h, float *z, char *err, size_t errsz) {
    exr_context_t c = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.flags |= EXR_CONTEXT_FLAG_SILENT_HEADER_PARSE;
    exr_result_t rc = exr_start_read(&c, path, &init);
    if (rc != EXR_ERR_SUCCESS) {
        snprintf(err, errsz, "%s: not an OpenEXR file we can read (%s)", path,
                 exr_get_default_error_message(rc));
        return -1;
    }
    const exr_attr_chlist_t *chl = NULL;
    exr_attr_box2i_t dw;
    exr_storage_t st;
    int ci = -1;
    rc = exr_get_channels(c, 0, &chl);
    for (int k = 0; rc == EXR_ERR_SUCCESS && k < chl->num_channels && ci < 0; k++)
        if (!strcmp(chl->entries[k].name.str, "Z") || !strcmp(chl->entries[k].name.str, "depth")) ci = k;
    if (rc == EXR_ERR_SUCCESS) rc = exr_get_data_window(c, 0, &dw);
    if (rc == EXR_ERR_SUCCESS) rc = exr_get_storage(c, 0, &st);
    const char *why = rc != EXR_ERR_SUCCESS ? exr_get_default_error_message(rc)
                      : ci < 0              ? "no channel named Z or depth"
                      : st != EXR_STORAGE_SCANLINE
                          ? "part 0 is not scanline (tiled and deep depth are not read)"
                      : chl->entries[ci].x_sampling != 1 || chl->entries[ci].y_sampling != 1
                          ? "the depth channel is subsampled"
                      : (int64_t)dw.max.x - dw.min.x + 1 != w || (int64_t)dw.max.y - dw.min.y + 1 != h
                          ? "its data window is not the image size (--size)"
                          : NULL;
    if (!why && (rc = read_channel(c, ci, w, h, z)) != EXR_ERR_SUCCESS)
        why = exr_get_default_error_message(rc);
    exr_finish(&c);
    if (why) {
        snprintf(err, errsz, "%s: depth: %s", path, why);
        return -1;
    }
    return 0;
}
#else
int vxt_tool_read_exr_depth(const char *path, int w, int h, float *z, char *err, size_t errsz) {
    (void)w, (void)h, (void)z;
    snprintf(err, errsz, "%s: this vxt was built without OpenEXR (install libopenexr-dev and rebuild)", path);
    return -1;
}
int vxt_tool_write_exr(const char *path, int w, int h, int nch, const char *const *names,
                       const float *const *planes, char *err, size_t errsz) {
    (void)w, (void)h, (void)nch, (void)names, (void)planes;
    snprintf(err, errsz, "%s: this vxt was built without OpenEXR (install libopenexr-dev and rebuild)", path);
    return -1;
}
#endif

#ifdef VXT_TOOL_PNG
#include <png.h>

static uint8_t srgb8(float v) {
    if (!(v > 0)) return 0;
    if (v >= 1) return 255;
    double s = v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1 / 2.4) - 0.055;
    return (uint8_t)(s * 255 + 0.5);
}

/* An 8-bit sRGB PNG of nch (1: grey, 3: RGB) interleaved planes in [0, 1]. */
static int write_png(const char *path, int w, int h, int nch, const float *v, char *err, size_t errsz) {
    size_t n = strlen(path);
    char *tmp = malloc(n + 16);
    uint8_t *row = malloc((size_t)w * nch);
    if (!tmp || !row) {
        free(tmp);
        free(row);
        snprintf(err, errsz, "%s: out of memory", path);
        return -1;
    }
    memcpy(tmp, path, n);
    memcpy(tmp + n, ".tmp.XXXXXX", 12);
    int fd = mkstemp(tmp);
    FILE *f = fd >= 0 ? fdopen(fd, "wb") : NULL;
    if (!f) {
        snprintf(err, errsz, "%s: cannot create: %s", path, strerror(errno));
        if (fd >= 0) close(fd), unlink(tmp);
        free(tmp);
        free(row);
        return -1;
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    volatile int ok = png && info;
    if (ok && setjmp(png_jmpbuf(png)))
        ok = 0;
    else if (ok) {
        png_init_io(png, f);
        png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8,
                     nch == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                     PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
        png_write_info(png, info);
        for (int y = 0; y < h; y++) {
            for (int x = 0; x < w * nch; x++)
                row[x] = srgb8(v[(size_t)y * w * nch + x]);
            png_write_row(png, row);
        }
        png_write_end(png, NULL);
    }
    png_destroy_write_struct(&png, &info);
    if (fclose(f) != 0) ok = 0;
    if (ok && rename(tmp, path) != 0) ok = 0;
    if (!ok) {
        snprintf(err, errsz, "%s: PNG write failed", path);
        unlink(tmp);
    } else {
        chmod(path, 0644);
    }
    free(tmp);
    free(row);
    return ok ? 0 : -1;
}

int vxt_tool_write_png(const char *path, int w, int h, const float *v, char *err, size_t errsz) {
    return write_png(path, w, h, 1, v, err, errsz);
}

int vxt_tool_write_png_rgb(const char *path, int w, int h, const float *rgb, char *err, size_t errsz) {
    return write_png(path, w, h, 3, rgb, err, errsz);
}
#else
int vxt_tool_write_png_rgb(const char *path, int w, int h, const float *rgb, char *err, size_t errsz) {
    return vxt_tool_write_png(path, w, h, rgb, err, errsz);
}
int vxt_tool_write_png(const char *path, int w, int h, const float *v, char *err, size_t errsz) {
    (void)w, (void)h, (void)v;
    snprintf(err, errsz, "%s: this vxt was built without libpng (install libpng-dev and rebuild)", path);
    return -1;
}
#endif

int vxt_tool_check_image_path(const char *path, char *err, size_t errsz) {
    size_t n = strlen(path);
    int exr = n > 4 && !strcmp(path + n - 4, ".exr"), png = n > 4 && !strcmp(path + n - 4, ".png");
    if (!exr && !png) {
        snprintf(err, errsz, "%s: unknown image type (expected .exr or .png)", path);
        return -1;
    }
#ifndef VXT_TOOL_EXR
    if (exr) {
        snprintf(err, errsz, "%s: this vxt was built without OpenEXR (install libopenexr-dev and rebuild)",
                 path);
        return -1;
    }
#endif
#ifndef VXT_TOOL_PNG
    if (png) {
        snprintf(err, errsz, "%s: this vxt was built without libpng (install libpng-dev and rebuild)", path);
        return -1;
    }
#endif
    return tool_check_output(path, err, errsz);
}

int vxt_tool_write_image(const char *path, int w, int h, const float *v, char *err, size_t errsz) {
    size_t n = strlen(path);
    if (n > 4 && !strcmp(path + n - 4, ".exr")) {
        const char *names[1] = {"Y"};
        const float *planes[1] = {v};
        return vxt_tool_write_exr(path, w, h, 1, names, planes, err, errsz);
    }
    if (n > 4 && !strcmp(path + n - 4, ".png")) return vxt_tool_write_png(path, w, h, v, err, errsz);
    snprintf(err, errsz, "%s: unknown image type (expected .exr or .png)", path);
    return -1;
}

int vxt_tool_write_rgba(const char *path, int w, int h, const float *const planes[4], char *err,
                        size_t errsz) {
    size_t n = strlen(path), np = (size_t)w * h;
    if (n > 4 && !strcmp(path + n - 4, ".exr")) {
        const char *names[4] = {"R", "G", "B", "A"};
        return vxt_tool_write_exr(path, w, h, 4, names, planes, err, errsz);
    }
    float *rgb = malloc(3 * np * sizeof *rgb);
    if (!rgb) {
        snprintf(err, errsz, "%s: out of memory", path);
        return -1;
    }
    for (size_t i = 0; i < np; i++) /* over black: the premultiplied colour, clipped at 1 */
        for (int c = 0; c < 3; c++)
            rgb[3 * i + c] = planes[c][i];
    int r = vxt_tool_write_png_rgb(path, w, h, rgb, err, errsz);
    free(rgb);
    return r;
}
