/* See host.h.  GL entry points come from eglGetProcAddress (core functions
 * included, EGL 1.5), so only libEGL is linked. */
#define _POSIX_C_SOURCE 200809L
#include "host.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>
#include <openexr.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define GL_FUNCS(X)                                                                                          \
    X(PFNGLGETSTRINGPROC, GetString)                                                                         \
    X(PFNGLGETERRORPROC, GetError)                                                                           \
    X(PFNGLGENTEXTURESPROC, GenTextures)                                                                     \
    X(PFNGLBINDTEXTUREPROC, BindTexture)                                                                     \
    X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                                                 \
    X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                                                 \
    X(PFNGLTEXIMAGE3DPROC, TexImage3D)                                                                       \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                                                     \
    X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                                               \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                                                                       \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                                                       \
    X(PFNGLBINDBUFFERBASEPROC, BindBufferBase)                                                               \
    X(PFNGLBUFFERDATAPROC, BufferData)                                                                       \
    X(PFNGLGETBUFFERSUBDATAPROC, GetBufferSubData)                                                           \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                                                 \
    X(PFNGLCREATESHADERPROC, CreateShader)                                                                   \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                                                   \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                                                 \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                                                     \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                                           \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                                                   \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                                                 \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                                                   \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                                                     \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                                                   \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                                         \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                                                       \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                                                 \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                                                       \
    X(PFNGLUNIFORM1UIPROC, Uniform1ui)                                                                       \
    X(PFNGLUNIFORM1FPROC, Uniform1f)                                                                         \
    X(PFNGLUNIFORM3FPROC, Uniform3f)                                                                         \
    X(PFNGLDISPATCHCOMPUTEPROC, DispatchCompute)                                                             \
    X(PFNGLMEMORYBARRIERPROC, MemoryBarrier)                                                                 \
    X(PFNGLFINISHPROC, Finish)                                                                               \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)

struct gpuh {
    EGLDisplay dpy;
    EGLContext ctx;
#define DECLARE(type, name) type name;
    GL_FUNCS(DECLARE)
#undef DECLARE
    GLuint tex, ubo, prog;
    int32_t size[2], layers; /* the tables' layout (gpuh_load_exr) */
    GLuint rtex;             /* the radiance tables (gpuh_load_radiance), 0 if none */
    GLuint etex;             /* the emission tables (the same, from part "emission"), 0 if none */
    double light[3], rgb[3], phase_g;
    double ergb[3]; /* the emission's colour (part "emission"'s vxtEmissionColor; white without) */
};

/* std140 VxtParams (shaders/vxt.glsl) */
typedef struct params {
    double box_lo[4], box_hi[4], w2o[3][4], face_scale[6][4];
    int32_t face_grid[6][4], mode[4], dirs[4];
    double misc[4];
} params;

static int fail(char *err, size_t n, const char *fmt, const char *a, const char *b) {
    snprintf(err, n, fmt, a, b);
    return GPUH_ERROR;
}

static int make_context(gpuh *g, char *err, size_t errsz) {
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!get_display) return fail(err, errsz, "%s%s", "EGL has no eglGetPlatformDisplayEXT", "");
    g->dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    EGLint maj, min;
    if (g->dpy == EGL_NO_DISPLAY || !eglInitialize(g->dpy, &maj, &min))
        return fail(err, errsz, "%s%s", "no EGL surfaceless display (Mesa's EGL_MESA_platform_surfaceless)",
                    "");
    if (!eglBindAPI(EGL_OPENGL_API)) return fail(err, errsz, "%s%s", "EGL cannot bind desktop OpenGL", "");
    const EGLint cfg_attr[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig cfg = NULL;
    EGLint ncfg = 0;
    if (!eglChooseConfig(g->dpy, cfg_attr, &cfg, 1, &ncfg) || ncfg < 1)
        cfg = NULL; /* EGL_KHR_no_config_context */
    const EGLint ctx_attr[] = {EGL_CONTEXT_MAJOR_VERSION,
                               4,
                               EGL_CONTEXT_MINOR_VERSION,
                               5,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
    g->ctx = eglCreateContext(g->dpy, cfg, EGL_NO_CONTEXT, ctx_attr);
    if (g->ctx == EGL_NO_CONTEXT)
        return fail(err, errsz, "%s%s", "no OpenGL 4.5 core context through EGL", "");
    if (!eglMakeCurrent(g->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, g->ctx))
        return fail(err, errsz, "%s%s", "eglMakeCurrent without a surface failed", "");
    return GPUH_OK;
}

int gpuh_open(gpuh **out, char *renderer, size_t rsz, char *err, size_t errsz) {
    *out = NULL;
    gpuh *g = calloc(1, sizeof *g);
    if (!g) return fail(err, errsz, "%s%s", "out of memory", "");
    g->dpy = EGL_NO_DISPLAY;
    g->ctx = EGL_NO_CONTEXT;
    if (make_context(g, err, errsz) != GPUH_OK) {
        gpuh_close(g);
        return GPUH_NO_GPU;
    }
#define LOAD(type, name)                                                                                     \
    g->name = (type)eglGetProcAddress("gl" #name);                                                           \
    if (!g->name) {                                                                                          \
        gpuh_close(g);                                                                                       \
        return fail(err, errsz, "%s%s", "missing GL entry point gl", #name);                                 \
    }
    GL_FUNCS(LOAD)
#undef LOAD
    if (renderer)
        snprintf(renderer, rsz, "%s | %s", (const char *)g->GetString(GL_RENDERER),
                 (const char *)g->GetString(GL_VERSION));
    *out = g;
    return GPUH_OK;
}

void gpuh_close(gpuh *g) {
    if (!g) return;
    if (g->ctx != EGL_NO_CONTEXT) {
        if (g->DeleteTextures && g->tex) g->DeleteTextures(1, &g->tex);
        if (g->DeleteTextures && g->rtex) g->DeleteTextures(1, &g->rtex);
        if (g->DeleteTextures && g->etex) g->DeleteTextures(1, &g->etex);
        if (g->DeleteBuffers && g->ubo) g->DeleteBuffers(1, &g->ubo);
        if (g->DeleteProgram && g->prog) g->DeleteProgram(g->prog);
        eglMakeCurrent(g->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(g->dpy, g->ctx);
    }
    if (g->dpy != EGL_NO_DISPLAY) eglTerminate(g->dpy);
    free(g);
}

/* ---- the export's attributes (README "GPU export") ---- */
static int kind_code(const char *s) {
    return !strcmp(s, "hemioct") ? 0 : !strcmp(s, "paper") ? 1 : !strcmp(s, "pairs") ? 2 : -1;
}

static int read_params(exr_const_context_t c, int part, params *P, int32_t *layers, int32_t size[2]) {
    memset(P, 0, sizeof *P);
    const char *kind = NULL, *interp = NULL;
    exr_attr_v3d_t lo, hi;
    exr_attr_m44d_t m;
    exr_attr_v2i_t wh, ang;
    int32_t has_t, lines_once, nparam, oblique = 0;
    double bias, dscale;
    exr_result_t rc = exr_attr_get_string(c, part, "vxtKind", NULL, &kind);
    if (!rc) rc = exr_attr_get_string(c, part, "vxtInterp", NULL, &interp);
    if (!rc) rc = exr_attr_get_int(c, part, "vxtLayers", layers);
    if (!rc) rc = exr_attr_get_v2i(c, part, "vxtLayerSize", &wh);
    if (!rc) rc = exr_attr_get_v3d(c, part, "vxtBoxMin", &lo);
    if (!rc) rc = exr_attr_get_v3d(c, part, "vxtBoxMax", &hi);
    if (!rc) rc = exr_attr_get_m44d(c, part, "vxtWorldToObject", &m);
    if (!rc) rc = exr_attr_get_int(c, part, "vxtHasTransform", &has_t);
    if (!rc) rc = exr_attr_get_int(c, part, "vxtLinesOnce", &lines_once);
    if (!rc) rc = exr_attr_get_int(c, part, "vxtParamSamples", &nparam);
    if (!rc && exr_attr_get_int(c, part, "vxtObliqueExits", &oblique) != EXR_ERR_SUCCESS)
        oblique = 0; /* exports before the rule existed */
    if (!rc) rc = exr_attr_get_v2i(c, part, "vxtAngles", &ang);
    if (!rc) rc = exr_attr_get_double(c, part, "vxtPosBias", &bias);
    if (!rc) rc = exr_attr_get_double(c, part, "vxtDirScale", &dscale);
    for (int f = 0; f < 6 && !rc; f++) {
        char key[64];
        exr_attr_v2i_t grid;
        exr_attr_v2d_t s;
        snprintf(key, sizeof key, "vxtFace%dGrid", f);
        rc = exr_attr_get_v2i(c, part, key, &grid);
        snprintf(key, sizeof key, "vxtFace%dPosScale", f);
        if (!rc) rc = exr_attr_get_v2d(c, part, key, &s);
        P->face_grid[f][0] = grid.x;
        P->face_grid[f][1] = grid.y;
        P->face_scale[f][0] = s.x;
        P->face_scale[f][1] = s.y;
    }
    if (rc || kind_code(kind) < 0) return -1;
    for (int i = 0; i < 3; i++) {
        P->box_lo[i] = lo.arr[i];
        P->box_hi[i] = hi.arr[i];
        for (int k = 0; k < 4; k++)
            P->w2o[i][k] = m.m[i * 4 + k];
    }
    P->mode[0] = kind_code(kind);
    P->mode[1] = !strcmp(interp, "cubic");
    P->mode[2] = has_t;
    P->mode[3] = lines_once;
    P->dirs[0] = ang.x;
    P->dirs[1] = ang.y;
    P->dirs[2] = nparam;
    P->dirs[3] = oblique;
    P->misc[0] = bias;
    P->misc[1] = dscale;
    size[0] = wh.x;
    size[1] = wh.y;
    return 0;
}

/* Every scanline chunk of the part's nch channels (named in names, in the order
 * they are interleaved in px; 2 or 4 bytes a sample) into px. */
static exr_result_t read_pixels(exr_const_context_t c, int part, int32_t w, int32_t h, int bpe, int nch,
                                const char *const *names, uint8_t *px) {
    int32_t lines = 1;
    exr_result_t rc = exr_get_scanlines_per_chunk(c, part, &lines);
    exr_decode_pipeline_t dec;
    memset(&dec, 0, sizeof dec);
    int have = 0;
    for (int32_t y = 0; y < h && !rc; y += lines) {
        exr_chunk_info_t ci;
        rc = exr_read_scanline_chunk_info(c, part, y, &ci);
        if (rc) break;
        rc = have ? exr_decoding_update(c, part, &ci, &dec) : exr_decoding_initialize(c, part, &ci, &dec);
        if (rc) break;
        if (dec.channel_count != nch) {
            rc = EXR_ERR_INVALID_ATTR;
            break;
        }
        for (int k = 0; k < nch; k++) {
            exr_coding_channel_info_t *ch = &dec.channels[k];
            int at = -1;
            for (int j = 0; j < nch; j++)
                if (!strcmp(ch->channel_name, names[j])) at = j;
            if (at < 0 || ch->bytes_per_element != bpe) {
                rc = EXR_ERR_INVALID_ATTR;
                break;
            }
            ch->decode_to_ptr = px + (size_t)(ci.start_y) * w * bpe * nch + (size_t)at * bpe;
            ch->user_pixel_stride = bpe * nch;
            ch->user_line_stride = w * bpe * nch;
            ch->user_bytes_per_element = (int16_t)bpe;
            ch->user_data_type = bpe == 2 ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT;
        }
        if (rc) break;
        if (!have) rc = exr_decoding_choose_default_routines(c, part, &dec);
        have = 1;
        if (!rc) rc = exr_decoding_run(c, part, &dec);
    }
    if (have) exr_decoding_destroy(c, &dec);
    return rc;
}

/* A 2D texture array of `channels` (1: R, 2: RG) half or float samples a
 * texel into texture unit `unit`, nearest filtering, unit 0 left active. */
static void upload_array(gpuh *g, GLuint *tex, int unit, int channels, int32_t w, int32_t h, int32_t layers,
                         int half, const void *px) {
    if (!*tex) g->GenTextures(1, tex);
    g->ActiveTexture(GL_TEXTURE0 + unit);
    g->BindTexture(GL_TEXTURE_2D_ARRAY, *tex);
    g->TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    g->TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    g->PixelStorei(GL_UNPACK_ALIGNMENT, half ? 2 : 4);
    GLint internal = channels == 2 ? (half ? GL_RG16F : GL_RG32F) : (half ? GL_R16F : GL_R32F);
    g->TexImage3D(GL_TEXTURE_2D_ARRAY, 0, internal, w, h, layers, 0, channels == 2 ? GL_RG : GL_RED,
                  half ? GL_HALF_FLOAT : GL_FLOAT, px);
    g->ActiveTexture(GL_TEXTURE0);
}

static void upload(gpuh *g, const params *P, int32_t w, int32_t h, int32_t layers, int half, const void *px) {
    upload_array(g, &g->tex, 0, 1, w, h, layers, half, px);
    if (!g->ubo) g->GenBuffers(1, &g->ubo);
    g->BindBuffer(GL_UNIFORM_BUFFER, g->ubo);
    g->BufferData(GL_UNIFORM_BUFFER, sizeof *P, P, GL_STATIC_DRAW);
    g->BindBufferBase(GL_UNIFORM_BUFFER, 0, g->ubo);
}

int gpuh_load_exr(gpuh *g, const char *path, int part, size_t *bytes, char *err, size_t errsz) {
    exr_context_t c = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    if (exr_start_read(&c, path, &init) != EXR_ERR_SUCCESS)
        return fail(err, errsz, "%s: %s", path, "not an EXR");
    params P;
    int32_t layers = 0, size[2] = {0, 0};
    const exr_attr_chlist_t *chl = NULL;
    int nparts = 0;
    exr_get_count(c, &nparts);
    if (part < 0 || part >= nparts || read_params(c, part, &P, &layers, size) != 0 ||
        exr_get_channels(c, part, &chl) != EXR_ERR_SUCCESS || chl->num_channels != 1 ||
        strcmp(chl->entries[0].name.str, "tau") != 0) {
        exr_finish(&c);
        return fail(err, errsz, "%s: %s", path, "not a vxt export (vxt* attributes, channel tau)");
    }
    /* the attributes must describe the pixels, within this GL's limits, before anything is allocated */
    GLint max_size = 0, max_layers = 0;
    g->GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    g->GetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
    exr_attr_box2i_t dw;
    if (exr_get_data_window(c, part, &dw) != EXR_ERR_SUCCESS || (layers != 6 && layers != 15) ||
        size[0] < 1 || size[1] < 1 || size[0] > max_size || size[1] > max_size || layers > max_layers ||
        dw.min.x != 0 || dw.min.y != 0 || dw.max.x != size[0] - 1 ||
        (int64_t)dw.max.y + 1 != (int64_t)size[1] * layers) {
        exr_finish(&c);
        return fail(err, errsz, "%s: %s", path,
                    "vxtLayers/vxtLayerSize do not match the data window, or exceed GL_MAX_TEXTURE_SIZE");
    }
    int half = chl->entries[0].pixel_type == EXR_PIXEL_HALF, bpe = half ? 2 : 4;
    size_t n = (size_t)size[0] * (size_t)size[1] * (size_t)layers * (size_t)bpe;
    uint8_t *px = malloc(n);
    static const char *const tau[1] = {"tau"};
    exr_result_t rc =
        px ? read_pixels(c, part, size[0], size[1] * layers, bpe, 1, tau, px) : EXR_ERR_OUT_OF_MEMORY;
    exr_finish(&c);
    if (rc != EXR_ERR_SUCCESS) {
        free(px);
        return fail(err, errsz, "%s: OpenEXR: %s", path, exr_get_default_error_message(rc));
    }
    upload(g, &P, size[0], size[1], layers, half, px);
    free(px);
    g->size[0] = size[0], g->size[1] = size[1], g->layers = layers;
    if (bytes) *bytes = n;
    return g->GetError() == GL_NO_ERROR ? 0 : fail(err, errsz, "%s: %s", path, "GL error while uploading");
}

/* The part named `want` ("radiance", "emission": docs/gpu.md "Radiance"), or -1. */
static int named_part(exr_const_context_t c, const char *want) {
    int n = 0;
    exr_get_count(c, &n);
    for (int p = 0; p < n; p++) {
        const char *name = NULL;
        if (exr_get_name(c, p, &name) == EXR_ERR_SUCCESS && name && !strcmp(name, want)) return p;
    }
    return -1;
}

/* What the radiance was baked for: light direction, colour x albedo, phase g. */
static int read_light(exr_const_context_t c, int part, gpuh *g) {
    exr_attr_v3d_t l, col, alb;
    exr_result_t rc = exr_attr_get_v3d(c, part, "vxtLightDir", &l);
    if (!rc) rc = exr_attr_get_v3d(c, part, "vxtLightColor", &col);
    if (!rc) rc = exr_attr_get_v3d(c, part, "vxtAlbedo", &alb);
    if (!rc) rc = exr_attr_get_double(c, part, "vxtPhaseG", &g->phase_g);
    for (int k = 0; k < 3 && !rc; k++) {
        g->light[k] = l.arr[k];
        g->rgb[k] = col.arr[k] * alb.arr[k];
    }
    return rc ? -1 : 0;
}

/* Part `name` of the export at path (two channels NAME.f, NAME.g in the
 * tables' layout) uploaded as texture unit `unit`; its bytes added to *bytes. */
static int load_pair(gpuh *g, exr_context_t c, const char *path, const char *name, int unit, GLuint *tex,
                     size_t *bytes, char *err, size_t errsz) {
    int part = named_part(c, name);
    params P;
    int32_t layers = 0, size[2] = {0, 0};
    const exr_attr_chlist_t *chl = NULL;
    exr_attr_box2i_t dw;
    /* the same layout as the tables loaded, two channels of one type, the whole data window */
    if (part < 0 || read_params(c, part, &P, &layers, size) != 0 ||
        (unit == 1 && read_light(c, part, g) != 0) || exr_get_channels(c, part, &chl) != EXR_ERR_SUCCESS ||
        chl->num_channels != 2 || chl->entries[0].pixel_type != chl->entries[1].pixel_type ||
        layers != g->layers || size[0] != g->size[0] || size[1] != g->size[1] ||
        exr_get_data_window(c, part, &dw) != EXR_ERR_SUCCESS || dw.min.x != 0 || dw.min.y != 0 ||
        dw.max.x != size[0] - 1 || (int64_t)dw.max.y + 1 != (int64_t)size[1] * layers)
        return fail(err, errsz,
                    "%s: no %s part in the tables' layout (vxt export of a lit file, after "
                    "gpuh_load_exr)",
                    path, name);
    int half = chl->entries[0].pixel_type == EXR_PIXEL_HALF, bpe = half ? 2 : 4;
    size_t n = 2 * (size_t)size[0] * (size_t)size[1] * (size_t)layers * (size_t)bpe;
    uint8_t *px = malloc(n);
    char ch[2][32];
    snprintf(ch[0], sizeof ch[0], "%s.f", name);
    snprintf(ch[1], sizeof ch[1], "%s.g", name);
    const char *const names[2] = {ch[0], ch[1]};
    exr_result_t rc =
        px ? read_pixels(c, part, size[0], size[1] * layers, bpe, 2, names, px) : EXR_ERR_OUT_OF_MEMORY;
    if (rc != EXR_ERR_SUCCESS) {
        free(px);
        return fail(err, errsz, "%s: OpenEXR: %s", path, exr_get_default_error_message(rc));
    }
    upload_array(g, tex, unit, 2, size[0], size[1], layers, half, px);
    free(px);
    if (bytes) *bytes += n;
    return g->GetError() == GL_NO_ERROR ? 0 : fail(err, errsz, "%s: %s", path, "GL error while uploading");
}

int gpuh_load_radiance(gpuh *g, const char *path, size_t *bytes, char *err, size_t errsz) {
    exr_context_t c = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    if (exr_start_read(&c, path, &init) != EXR_ERR_SUCCESS)
        return fail(err, errsz, "%s: %s", path, "not an EXR");
    if (bytes) *bytes = 0;
    int rc = load_pair(g, c, path, "radiance", 1, &g->rtex, bytes, err, errsz),
        ep = named_part(c, "emission");
    if (rc == 0 && ep >= 0) rc = load_pair(g, c, path, "emission", 2, &g->etex, bytes, err, errsz);
    exr_attr_v3d_t ec;
    for (int k = 0; k < 3; k++) /* exports before 1.4 record no colour: white */
        g->ergb[k] =
            ep >= 0 && exr_attr_get_v3d(c, ep, "vxtEmissionColor", &ec) == EXR_ERR_SUCCESS ? ec.arr[k] : 1;
    exr_finish(&c);
    return rc;
}

int gpuh_has_emission(const gpuh *g) {
    return g->etex != 0;
}

/* ---- the compute shader around shaders/vxt.glsl ---- */
static const char prologue[] = "#version 450\n#define VXT_PARAMS_BINDING 0\n#define VXT_TABLES_BINDING 0\n";
/* One compute invocation a ray: `out` the answer buffer's declaration, `put`
 * the statement that fills element i from ray (o, d). */
#define KERNEL(out, put)                                                                                     \
    "layout(local_size_x = 64) in;\n"                                                                        \
    "layout(std430, binding = 1) readonly buffer Rays { float rays[]; };\n"                                  \
    "layout(std430, binding = 2) writeonly buffer Out { " out " };\n"                                        \
    "uniform uint n_rays;\n"                                                                                 \
    "void main() {\n"                                                                                        \
    "    uint i = gl_GlobalInvocationID.x;\n"                                                                \
    "    if (i >= n_rays) return;\n"                                                                         \
    "    vec3 o = vec3(rays[6 * i], rays[6 * i + 1], rays[6 * i + 2]);\n"                                    \
    "    vec3 d = vec3(rays[6 * i + 3], rays[6 * i + 4], rays[6 * i + 5]);\n"                                \
    "    " put "\n"                                                                                          \
    "}\n"
static const char kernel[] = KERNEL("float T[];", "T[i] = vxt_transmittance(o, d);");
/* the lit kernel: vxt_lit(o, d) = (radiance, tau), the light in uniforms */
static const char kernel_lit[] = KERNEL("vec4 L[];", "L[i] = vxt_lit(o, d);");

static char *read_text(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *s = NULL;
    if (fseek(f, 0, SEEK_END) == 0) {
        long n = ftell(f);
        if (n >= 0 && fseek(f, 0, SEEK_SET) == 0 && (s = malloc((size_t)n + 1)) != NULL) {
            size_t got = fread(s, 1, (size_t)n, f);
            s[got] = 0;
        }
    }
    fclose(f);
    return s;
}

static int build(gpuh *g, const char *glsl_path, const char *main_text, char *err, size_t errsz) {
    char *lib = read_text(glsl_path);
    if (!lib) return fail(err, errsz, "%s: %s", glsl_path, "cannot read the shader library");
    const GLchar *src[3] = {prologue, lib, main_text};
    GLuint sh = g->CreateShader(GL_COMPUTE_SHADER);
    g->ShaderSource(sh, 3, src, NULL);
    g->CompileShader(sh);
    free(lib);
    GLint ok = 0;
    char log[2048] = "";
    g->GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        g->GetShaderInfoLog(sh, sizeof log, NULL, log);
        g->DeleteShader(sh);
        return fail(err, errsz, "%s: %s", glsl_path, log);
    }
    g->prog = g->CreateProgram();
    g->AttachShader(g->prog, sh);
    g->LinkProgram(g->prog);
    g->DeleteShader(sh);
    g->GetProgramiv(g->prog, GL_LINK_STATUS, &ok);
    if (!ok) {
        g->GetProgramInfoLog(g->prog, sizeof log, NULL, log);
        return fail(err, errsz, "%s: %s", glsl_path, log);
    }
    return 0;
}

int gpuh_build(gpuh *g, const char *glsl_path, char *err, size_t errsz) {
    return build(g, glsl_path, kernel, err, errsz);
}

int gpuh_build_lit(gpuh *g, const char *glsl_path, char *err, size_t errsz) {
    return build(g, glsl_path, kernel_lit, err, errsz);
}

/* The dispatch over n rays, `per` floats an answer into out. */
static int run(gpuh *g, size_t n, const float *rays, float *out, size_t per, double *seconds, char *err,
               size_t errsz) {
    GLuint buf[2];
    g->GenBuffers(2, buf);
    g->BindBuffer(GL_SHADER_STORAGE_BUFFER, buf[0]);
    g->BufferData(GL_SHADER_STORAGE_BUFFER, (GLsizeiptr)(n * 6 * sizeof(float)), rays, GL_STATIC_DRAW);
    g->BindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, buf[0]);
    g->BindBuffer(GL_SHADER_STORAGE_BUFFER, buf[1]);
    g->BufferData(GL_SHADER_STORAGE_BUFFER, (GLsizeiptr)(n * per * sizeof(float)), NULL, GL_DYNAMIC_READ);
    g->BindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, buf[1]);
    g->UseProgram(g->prog);
    g->Uniform1ui(g->GetUniformLocation(g->prog, "n_rays"), (GLuint)n);
    if (per == 4) {
        g->Uniform3f(g->GetUniformLocation(g->prog, "vxt_light_dir"), (float)g->light[0], (float)g->light[1],
                     (float)g->light[2]);
        g->Uniform3f(g->GetUniformLocation(g->prog, "vxt_light_rgb"), (float)g->rgb[0], (float)g->rgb[1],
                     (float)g->rgb[2]);
        g->Uniform1f(g->GetUniformLocation(g->prog, "vxt_phase_g"), (float)g->phase_g);
        if (g->etex)
            g->Uniform3f(g->GetUniformLocation(g->prog, "vxt_emission_rgb"), (float)g->ergb[0],
                         (float)g->ergb[1], (float)g->ergb[2]);
    }
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    g->DispatchCompute((GLuint)((n + 63) / 64), 1, 1);
    g->MemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    g->Finish();
    clock_gettime(CLOCK_MONOTONIC, &b);
    g->GetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, (GLsizeiptr)(n * per * sizeof(float)), out);
    g->DeleteBuffers(2, buf);
    if (seconds) *seconds = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
    return g->GetError() == GL_NO_ERROR ? 0 : fail(err, errsz, "%s%s", "GL error in the dispatch", "");
}

int gpuh_run(gpuh *g, size_t n, const float *rays, float *T, double *seconds, char *err, size_t errsz) {
    return run(g, n, rays, T, 1, seconds, err, errsz);
}

int gpuh_run_lit(gpuh *g, size_t n, const float *rays, float *L, double *seconds, char *err, size_t errsz) {
    if (!g->rtex) return fail(err, errsz, "%s%s", "gpuh_run_lit: no radiance tables loaded", "");
    return run(g, n, rays, L, 4, seconds, err, errsz);
}
