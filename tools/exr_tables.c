/* vxt export's image: one EXR part per exported level, its layers stacked
 * top to bottom in one channel "tau", the geometry a shader needs in vxt*
 * header attributes (docs/gpu.md).  Written through OpenEXRCore with
 * a temporary file, so a failed write leaves nothing. */
#include "exr_tables.h"

#include <stdio.h>
#include <string.h>

#ifdef VXT_TOOL_EXR
#include "exr_write.h"

static const char *face_key(char *buf, size_t n, int f, const char *what) {
    snprintf(buf, n, "vxtFace%d%s", f, what);
    return buf;
}

/* Every attribute a reader needs to sample one part without libvxt. */
static exr_result_t part_attributes(exr_context_t ctx, int part, const vxt_info *in,
                                    const vxt_export_layout *L) {
    exr_result_t rc = exr_attr_set_string(ctx, part, "vxtKind", vxt_param_name(L->param));
    if (!rc) rc = exr_attr_set_string(ctx, part, "vxtInterp", vxt_interp_name(L->interp));
    if (!rc) rc = exr_attr_set_int(ctx, part, "vxtLevel", L->level);
    if (!rc) rc = exr_attr_set_int(ctx, part, "vxtLayers", (int32_t)L->layers);
    exr_attr_v2i_t wh = {{{(int32_t)L->width, (int32_t)L->height}}};
    if (!rc) rc = exr_attr_set_v2i(ctx, part, "vxtLayerSize", &wh);
    exr_attr_v3d_t lo = {{{in->box_min[0], in->box_min[1], in->box_min[2]}}};
    exr_attr_v3d_t hi = {{{in->box_max[0], in->box_max[1], in->box_max[2]}}};
    if (!rc) rc = exr_attr_set_v3d(ctx, part, "vxtBoxMin", &lo);
    if (!rc) rc = exr_attr_set_v3d(ctx, part, "vxtBoxMax", &hi);
    exr_attr_m44d_t m;
    memset(&m, 0, sizeof m);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++)
            m.m[r * 4 + c] = in->world_to_object[r * 4 + c];
    m.m[15] = 1;
    if (!rc) rc = exr_attr_set_m44d(ctx, part, "vxtWorldToObject", &m);
    if (!rc) rc = exr_attr_set_int(ctx, part, "vxtHasTransform", in->has_transform);
    if (!rc) rc = exr_attr_set_double(ctx, part, "vxtPosBias", L->pos_bias);
    exr_attr_v2i_t ang = {{{(int32_t)L->angles[0], (int32_t)L->angles[1]}}};
    if (!rc) rc = exr_attr_set_v2i(ctx, part, "vxtAngles", &ang);
    if (!rc) rc = exr_attr_set_double(ctx, part, "vxtDirScale", L->dir_scale);
    if (!rc) rc = exr_attr_set_int(ctx, part, "vxtParamSamples", (int32_t)L->param_samples);
    if (!rc) rc = exr_attr_set_int(ctx, part, "vxtLinesOnce", L->lines_once);
    if (!rc) rc = exr_attr_set_int(ctx, part, "vxtObliqueExits", L->oblique_exits);
    char key[64];
    for (int f = 0; f < 6 && !rc; f++) {
        exr_attr_v2i_t g = {{{(int32_t)L->grid[f][0], (int32_t)L->grid[f][1]}}};
        exr_attr_v2d_t s = {{{L->pos_scale[f][0], L->pos_scale[f][1]}}};
        rc = exr_attr_set_v2i(ctx, part, face_key(key, sizeof key, f, "Grid"), &g);
        if (!rc) rc = exr_attr_set_v2d(ctx, part, face_key(key, sizeof key, f, "PosScale"), &s);
    }
    char faces[16 * 8] = "";
    for (uint32_t p = 0; p < L->layers; p++) {
        char one[16];
        snprintf(one, sizeof one, "%s%d:%d", p ? " " : "", L->layer_faces[p][0], L->layer_faces[p][1]);
        strncat(faces, one, sizeof faces - strlen(faces) - 1);
    }
    if (!rc) rc = exr_attr_set_string(ctx, part, "vxtLayerFaces", faces);
    return rc;
}

/* What the radiance part was baked for (vxt_info; docs/gpu.md "Radiance"). */
static exr_result_t light_attributes(exr_context_t ctx, int part, const vxt_info *in) {
    exr_attr_v3d_t l = {{{in->light_dir[0], in->light_dir[1], in->light_dir[2]}}};
    exr_attr_v3d_t c = {{{in->light_color[0], in->light_color[1], in->light_color[2]}}};
    exr_attr_v3d_t a = {{{in->albedo[0], in->albedo[1], in->albedo[2]}}};
    exr_result_t rc = exr_attr_set_v3d(ctx, part, "vxtLightDir", &l);
    if (!rc) rc = exr_attr_set_v3d(ctx, part, "vxtLightColor", &c);
    if (!rc) rc = exr_attr_set_v3d(ctx, part, "vxtAlbedo", &a);
    if (!rc) rc = exr_attr_set_double(ctx, part, "vxtPhaseG", in->phase_g);
    return rc;
}

/* A pair part's channels: NAME.f and NAME.g. */
static void pair_channels(const char *name, char ch[2][32]) {
    snprintf(ch[0], sizeof ch[0], "%s.f", name);
    snprintf(ch[1], sizeof ch[1], "%s.g", name);
}

static exr_result_t write_part(exr_context_t ctx, int part, const vxt_tool_table_part *P) {
    const vxt_export_layout *L = P->layout;
    static const char *const tau[1] = {"tau"};
    char ch[2][32];
    pair_channels(P->toward_g ? P->name : "", ch);
    const char *const pair[2] = {ch[0], ch[1]};
    const void *planes[2] = {P->pixels, P->toward_g};
    return vxt_tool_exr_scanlines(ctx, part, (int32_t)L->width, (int32_t)(L->height * L->layers),
                                  P->toward_g ? 2 : 1, P->toward_g ? pair : tau, planes,
                                  P->type == VXT_SAMPLE_F16 ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT);
}

int vxt_tool_write_table_exr(const char *path, const vxt_info *in, int nparts,
                             const vxt_tool_table_part *parts, char *err, size_t errsz) {
    exr_context_t ctx = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_result_t rc = exr_start_write(&ctx, path, EXR_INTERMEDIATE_TEMP_FILE, &init);
    /* a multi-part file's parts share one display window (OpenEXR's rule):
     * the largest part's, each part's data window its own */
    exr_attr_box2i_t display;
    memset(&display, 0, sizeof display);
    for (int i = 0; i < nparts; i++) {
        const vxt_export_layout *L = parts[i].layout;
        int32_t w = (int32_t)L->width - 1, h = (int32_t)(L->height * L->layers) - 1;
        if (w > display.max.x) display.max.x = w;
        if (h > display.max.y) display.max.y = h;
    }
    for (int i = 0; i < nparts && rc == EXR_ERR_SUCCESS; i++) {
        const vxt_export_layout *L = parts[i].layout;
        char name[32];
        if (parts[i].toward_g)
            snprintf(name, sizeof name, "%s", parts[i].name);
        else
            snprintf(name, sizeof name, "level%d", L->level);
        int part = 0;
        rc = exr_add_part(ctx, name, EXR_STORAGE_SCANLINE, &part);
        if (!rc)
            rc = exr_initialize_required_attr_simple(ctx, part, (int32_t)L->width,
                                                     (int32_t)(L->height * L->layers), EXR_COMPRESSION_ZIP);
        exr_pixel_type_t pt = parts[i].type == VXT_SAMPLE_F16 ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT;
        if (!rc) rc = exr_set_display_window(ctx, part, &display);
        if (!rc && parts[i].toward_g) {
            char ch[2][32];
            pair_channels(parts[i].name, ch);
            rc = exr_add_channel(ctx, part, ch[0], pt, EXR_PERCEPTUALLY_LINEAR, 1, 1);
            if (!rc) rc = exr_add_channel(ctx, part, ch[1], pt, EXR_PERCEPTUALLY_LINEAR, 1, 1);
            if (!rc && !strcmp(parts[i].name, "radiance")) rc = light_attributes(ctx, part, in);
            if (!rc && !strcmp(parts[i].name, "emission")) {
                exr_attr_v3d_t ec = {{{in->emission_color[0], in->emission_color[1], in->emission_color[2]}}};
                rc = exr_attr_set_double(ctx, part, "vxtEmissionScale", in->emission_scale);
                if (!rc) rc = exr_attr_set_v3d(ctx, part, "vxtEmissionColor", &ec);
            }
        } else if (!rc) {
            rc = exr_add_channel(ctx, part, "tau", pt, EXR_PERCEPTUALLY_LINEAR, 1, 1);
        }
        if (!rc) rc = part_attributes(ctx, part, in, L);
    }
    if (rc == EXR_ERR_SUCCESS) rc = exr_write_header(ctx);
    for (int i = 0; i < nparts && rc == EXR_ERR_SUCCESS; i++)
        rc = write_part(ctx, i, &parts[i]);
    return vxt_tool_exr_finish(&ctx, rc, path, err, errsz);
}
#else
int vxt_tool_write_table_exr(const char *path, const vxt_info *in, int nparts,
                             const vxt_tool_table_part *parts, char *err, size_t errsz) {
    (void)in, (void)nparts, (void)parts;
    snprintf(err, errsz, "%s: this vxt was built without OpenEXR (install libopenexr-dev and rebuild)", path);
    return -1;
}
#endif
