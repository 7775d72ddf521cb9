/* GPU export: a level's decoded tables as layers of one 2D texture array
 * (docs/gpu.md; shaders/vxt.glsl samples it).  A face-pair texture
 * has one layer per pair f < g, its texel (x, y) the line from entry node y of
 * f to exit node x of g; a per-face texture one layer per face, its texel
 * (x, y) direction sample x of spatial sample y.  Rows and columns are the
 * tables' own node order, so a shader blends exactly the samples the CPU
 * decoder blends.  Radiance tables export in level 0's layout, both ends'
 * values in one texel. */
#include "kind.h"
#include "store.h"

static void fill_layout(const vxt_texture *t, int level, vxt_export_layout *out);

vxt_result vxt_export_layout_of(const vxt_texture *t, int level, vxt_export_layout *out, vxt_diag *diag) {
    VXT__FAIL_IF(!t || !out, diag, VXT_ERR_INVALID_ARG, "export: NULL texture or layout");
    VXT__FAIL_IF(level < 0 || level >= t->level_count, diag, VXT_ERR_INVALID_ARG,
                 "export: level %d out of range (the texture has levels 0..%d)", level, t->level_count - 1);
    vxt_export_layout lay;
    memset(&lay, 0, sizeof lay);
    fill_layout(t, level, &lay);
    VXT__FAIL_IF(!vxt__put_sized(out, &lay, sizeof lay, VXT__SIZE_1_0(vxt_export_layout, oblique_exits)),
                 diag, VXT_ERR_INVALID_ARG, "export: layout struct_size %zu too small", out->struct_size);
    return VXT_OK;
}

static void fill_layout(const vxt_texture *t, int level, vxt_export_layout *out) {
    const vxt__level *L = &t->lv[level];
    out->level = level;
    out->param = t->param;
    out->interp = t->interp;
    for (int p = 0; p < VXT_EXPORT_MAX_LAYERS; p++)
        out->layer_faces[p][0] = out->layer_faces[p][1] = -1;
    vxt__kind_of(t)->rules->export_layers(L, out);
    for (int f = 0; f < VXT_FACES; f++)
        for (int e = 0; e < 2; e++) {
            out->grid[f][e] = L->grid[f][e];
            out->pos_scale[f][e] = L->pos_scale[f][e];
        }
    out->pos_bias = t->pos_bias;
    out->angles[0] = L->na;
    out->angles[1] = L->nb;
    out->dir_scale = L->dir_scale;
    out->param_samples = t->lv[0].na;
    out->lines_once = t->lines_once;
    out->oblique_exits = t->oblique_exits;
}

size_t vxt_export_size(const vxt_export_layout *in, vxt_sample_type type) {
    vxt_export_layout copy, *lay = &copy;
    memset(&copy, 0, sizeof copy);
    if (!in || !vxt__get_sized(&copy, in, sizeof copy, VXT__SIZE_1_0(vxt_export_layout, oblique_exits)))
        return 0;
    uint64_t n = (uint64_t)lay->width * lay->height * lay->layers * vxt__sample_size(type);
    return n > SIZE_MAX ? 0 : (size_t)n;
}

/* One table row (a spatial sample's values for one layer) into the image. */
static void put_row(const float *src, size_t n, vxt_sample_type type, void *dst, size_t at) {
    if (type == VXT_SAMPLE_F16) {
        uint16_t *h = (uint16_t *)dst + at;
        for (size_t i = 0; i < n; i++)
            h[i] = vxt__f32_to_f16(src[i]);
    } else {
        memcpy((float *)dst + at, src, n * sizeof *src);
    }
}

/* Layer p's rows from its face's samples: the whole run of a per-face table,
 * or exit face g's block of a face-pair run. */
static int fill_layer(const vxt_texture *t, const vxt_export_layout *lay, int p, vxt_sample_type type,
                      void *out) {
    const vxt__level *L = &t->lv[lay->level];
    int f = lay->layer_faces[p][0], g = lay->layer_faces[p][1];
    size_t off = g < 0 ? 0 : L->exit_off[f][g];
    size_t n = g < 0 ? L->per_cell[f] : (size_t)L->grid[g][0] * L->grid[g][1];
    uint32_t J = L->grid[f][0], K = L->grid[f][1];
    int ok = 1;
    vxt__cells_lock(t);
    for (uint32_t k = 0; k < K && ok; k++)
        for (uint32_t j = 0; j < J; j++) {
            const float *cell = vxt__cell(t, lay->level, f, j, k);
            if (!cell) {
                ok = 0;
                break;
            }
            size_t row = (size_t)p * lay->height + (size_t)k * J + j;
            put_row(cell + off, n, type, out, row * lay->width);
        }
    vxt__cells_unlock(t);
    return ok;
}

vxt_result vxt_export_tables(const vxt_texture *t, int level, vxt_sample_type type, void *out, size_t size,
                             vxt_diag *diag) {
    VXT__FAIL_IF(!out, diag, VXT_ERR_INVALID_ARG, "export: NULL buffer");
    VXT__FORWARD(vxt__need_float_tables(t, "export", diag));
    VXT__FAIL_IF(type != VXT_SAMPLE_F16 && type != VXT_SAMPLE_F32, diag, VXT_ERR_INVALID_ARG,
                 "export: sample type %d (expected VXT_SAMPLE_F16 or VXT_SAMPLE_F32)", (int)type);
    vxt_export_layout layout = {.struct_size = sizeof layout}, *lay = &layout;
    VXT__FORWARD(vxt_export_layout_of(t, level, lay, diag));
    size_t need = vxt_export_size(lay, type);
    VXT__FAIL_IF(need == 0 || size < need, diag, VXT_ERR_INVALID_ARG,
                 "export: buffer of %zu bytes, level %d needs %zu", size, level, need);
    memset(out, 0, need); /* the padding of layers smaller than the largest */
    for (int p = 0; p < (int)lay->layers; p++)
        if (!fill_layer(t, lay, p, type, out)) {
            VXT__FORWARD(vxt_texture_status(t, diag));
            return vxt__fail(diag, VXT_ERR_TRUNCATED,
                             "export: level %d of face %d is not in yet (a stream not complete)", lay->level,
                             lay->layer_faces[p][0]);
        }
    return VXT_OK;
}

/* Layer p of the radiance (or emission) tables v: R the light toward the
 * pair's face f, G toward g, at every texel of the tau layer's layout. */
static void fill_radiance_layer(const vxt_texture *t, float *const (*v)[VXT_FACES],
                                const vxt_export_layout *lay, int p, vxt_sample_type type, void *out) {
    const vxt__level *L = &t->lv[0];
    int f = lay->layer_faces[p][0], g = lay->layer_faces[p][1];
    size_t per = L->per_cell[f], off = L->exit_off[f][g], n = (size_t)L->grid[g][0] * L->grid[g][1];
    uint32_t J = L->grid[f][0], K = L->grid[f][1];
    for (uint32_t k = 0; k < K; k++)
        for (uint32_t j = 0; j < J; j++) {
            size_t cell = ((size_t)k * J + j) * per + off,
                   at = ((size_t)p * lay->height + (size_t)k * J + j) * lay->width;
            for (size_t x = 0; x < n; x++)
                for (int c = 0; c < 2; c++) {
                    float s = v[c][f][cell + x];
                    if (type == VXT_SAMPLE_F16)
                        ((uint16_t *)out)[2 * (at + x) + c] = vxt__f32_to_f16(s);
                    else
                        ((float *)out)[2 * (at + x) + c] = s;
                }
        }
}

/* Either pair of tables, v, in level 0's layout, two values a texel. */
static vxt_result export_pair(const vxt_texture *t, float *const (*v)[VXT_FACES], const char *what,
                              vxt_sample_type type, void *out, size_t size, vxt_diag *diag) {
    VXT__FAIL_IF(type != VXT_SAMPLE_F16 && type != VXT_SAMPLE_F32, diag, VXT_ERR_INVALID_ARG,
                 "export: sample type %d (expected VXT_SAMPLE_F16 or VXT_SAMPLE_F32)", (int)type);
    vxt_export_layout layout = {.struct_size = sizeof layout}, *lay = &layout;
    VXT__FORWARD(vxt_export_layout_of(t, 0, lay, diag));
    size_t need = 2 * vxt_export_size(lay, type);
    VXT__FAIL_IF(need == 0 || size < need, diag, VXT_ERR_INVALID_ARG,
                 "export: buffer of %zu bytes, the %s tables need %zu", size, what, need);
    memset(out, 0, need);
    for (int p = 0; p < (int)lay->layers; p++)
        fill_radiance_layer(t, v, lay, p, type, out);
    return VXT_OK;
}

vxt_result vxt_export_radiance(const vxt_texture *t, vxt_sample_type type, void *out, size_t size,
                               vxt_diag *diag) {
    VXT__FAIL_IF(!t || !out, diag, VXT_ERR_INVALID_ARG, "export: NULL texture or buffer");
    VXT__FAIL_IF(!t->rad, diag, VXT_ERR_INVALID_ARG,
                 "export: the texture has no radiance tables (bake it with a light and radiance)");
    return export_pair(t, (float *const(*)[VXT_FACES])t->rad->v, "radiance", type, out, size, diag);
}

vxt_result vxt_export_emission(const vxt_texture *t, vxt_sample_type type, void *out, size_t size,
                               vxt_diag *diag) {
    VXT__FAIL_IF(!t || !out, diag, VXT_ERR_INVALID_ARG, "export: NULL texture or buffer");
    VXT__FAIL_IF(!t->rad || !t->rad->e[0][0], diag, VXT_ERR_INVALID_ARG,
                 "export: the texture has no emission tables (bake it with radiance and an emission)");
    return export_pair(t, (float *const(*)[VXT_FACES])t->rad->e, "emission", type, out, size, diag);
}
