/* The texture object: creation, metadata, transform and introspection. */
#include "internal.h"

#include <math.h>
#include <stdlib.h>

static const double IDENTITY[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

vxt_result vxt__texture_new(const vxt_allocator *a, vxt_texture **out) {
    vxt_texture *t = vxt__calloc(a, 1, sizeof *t);
    *out = t;
    if (!t) return VXT_ERR_NOMEM;
    if (a) {
        t->alloc = *a;
        t->ap = &t->alloc;
    }
    memcpy(t->o2w, IDENTITY, sizeof IDENTITY);
    memcpy(t->w2o, IDENTITY, sizeof IDENTITY);
    t->format_major = VXT_FORMAT_MAJOR;
    t->format_minor = VXT_FORMAT_MINOR;
    return VXT_OK;
}

vxt_result vxt__texture_alloc_tables(vxt_texture *t, vxt_diag *diag) {
    for (int f = 0; f < VXT_FACES; f++) {
        uint64_t n = vxt__face_values(t, f);
        if (n > SIZE_MAX / sizeof(float))
            return vxt__fail(diag, VXT_ERR_NOMEM, "face %d table too large for this machine", f);
        t->tab[f] = vxt__malloc(t->ap, (size_t)n * sizeof(float));
        if (!t->tab[f])
            return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for face %d table (%llu values)", f,
                             (unsigned long long)n);
    }
    return VXT_OK;
}

void vxt__texture_prepare(vxt_texture *t) {
    int nodes = t->layout == VXT_LAYOUT_NODES;
    for (int f = 0; f < VXT_FACES; f++)
        for (int e = 0; e < 2; e++) {
            double n = (double)t->faces[f].grid[e] - (nodes ? 1 : 0);
            t->pos_scale[f][e] = n > 0 ? n / t->faces[f].extent[e] : 0;
        }
    t->pos_bias = nodes ? 0 : -0.5;
}

void vxt_sample_position(const vxt_texture *t, int face, uint32_t j, uint32_t k, double uv[2]) {
    uint32_t idx[2] = {j, k};
    for (int e = 0; e < 2; e++) {
        double s = t->pos_scale[face][e];
        uv[e] = s > 0 ? ((double)idx[e] - t->pos_bias) / s : 0.5 * t->faces[face].extent[e];
    }
}

void vxt_texture_free(vxt_texture *t) {
    if (!t) return;
    const vxt_allocator *a = t->ap;
    vxt_allocator copy;
    if (a) {
        copy = *a;
        a = &copy;
    }
    for (int f = 0; f < VXT_FACES; f++)
        vxt__free(a, t->tab[f]);
    vxt__free(a, t->chunks);
    for (size_t i = 0; i < t->meta_count; i++) {
        vxt__free(a, t->meta_key[i]);
        vxt__free(a, t->meta_val[i]);
    }
    vxt__free(a, t->meta_key);
    vxt__free(a, t->meta_val);
    vxt__free(a, t);
}

vxt_result vxt_texture_set_meta(vxt_texture *t, const char *key, const char *value) {
    if (!t || !key || !value || !*key) return VXT_ERR_INVALID_ARG;
    size_t lo = 0, hi = t->meta_count;
    while (lo < hi) { /* keep keys sorted: the container requires it */
        size_t mid = (lo + hi) / 2;
        int c = strcmp(t->meta_key[mid], key);
        if (c == 0) {
            char *v = vxt__strdup(t->ap, value);
            if (!v) return VXT_ERR_NOMEM;
            vxt__free(t->ap, t->meta_val[mid]);
            t->meta_val[mid] = v;
            return VXT_OK;
        }
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    if (t->meta_count == t->meta_cap) {
        size_t cap = t->meta_cap ? t->meta_cap * 2 : 8;
        char **k = vxt__realloc(t->ap, t->meta_key, cap * sizeof *k);
        if (!k) return VXT_ERR_NOMEM;
        t->meta_key = k;
        char **v = vxt__realloc(t->ap, t->meta_val, cap * sizeof *v);
        if (!v) return VXT_ERR_NOMEM;
        t->meta_val = v;
        t->meta_cap = cap;
    }
    char *k = vxt__strdup(t->ap, key), *v = vxt__strdup(t->ap, value);
    if (!k || !v) {
        vxt__free(t->ap, k);
        vxt__free(t->ap, v);
        return VXT_ERR_NOMEM;
    }
    memmove(t->meta_key + lo + 1, t->meta_key + lo, (t->meta_count - lo) * sizeof(char *));
    memmove(t->meta_val + lo + 1, t->meta_val + lo, (t->meta_count - lo) * sizeof(char *));
    t->meta_key[lo] = k;
    t->meta_val[lo] = v;
    t->meta_count++;
    return VXT_OK;
}

const char *vxt_texture_meta(const vxt_texture *t, const char *key) {
    for (size_t i = 0; i < t->meta_count; i++)
        if (!strcmp(t->meta_key[i], key)) return t->meta_val[i];
    return NULL;
}

size_t vxt_texture_meta_count(const vxt_texture *t) {
    return t->meta_count;
}

void vxt_texture_meta_at(const vxt_texture *t, size_t i, const char **key, const char **value) {
    *key = i < t->meta_count ? t->meta_key[i] : NULL;
    *value = i < t->meta_count ? t->meta_val[i] : NULL;
}

vxt_result vxt_texture_set_transform(vxt_texture *t, const double m[12]) {
    double inv[12];
    if (!t || !m || !vxt__affine_invert(m, inv)) return VXT_ERR_INVALID_ARG;
    memcpy(t->o2w, m, sizeof t->o2w);
    memcpy(t->w2o, inv, sizeof t->w2o);
    t->has_transform = memcmp(m, IDENTITY, sizeof IDENTITY) != 0;
    return VXT_OK;
}

vxt_result vxt_texture_set_error_budget(vxt_texture *t, vxt_error_metric metric, double max_error) {
    if (!t || !(max_error >= 0) || !isfinite(max_error) ||
        (metric != VXT_ERROR_TRANSMITTANCE && metric != VXT_ERROR_TAU))
        return VXT_ERR_INVALID_ARG;
    if (max_error > 0) {
        uint32_t m = t->na - 1;
        if (t->na != t->nb || (m & (m - 1))) return VXT_ERR_INVALID_ARG; /* quadtrees need 2^L + 1 */
        if (t->type != VXT_SAMPLE_F32) return VXT_ERR_INVALID_ARG;       /* they quantize for themselves */
    }
    t->max_error = max_error;
    t->error_metric = metric;
    return VXT_OK;
}

void vxt_texture_info(const vxt_texture *t, vxt_info *info) {
    memset(info, 0, sizeof *info);
    info->format_major = t->format_major;
    info->format_minor = t->format_minor;
    info->param = t->param;
    info->layout = t->layout;
    info->type = t->type;
    info->angles[0] = t->na;
    info->angles[1] = t->nb;
    memcpy(info->box_min, t->lo, sizeof t->lo);
    memcpy(info->box_max, t->hi, sizeof t->hi);
    memcpy(info->object_to_world, t->o2w, sizeof t->o2w);
    memcpy(info->world_to_object, t->w2o, sizeof t->w2o);
    info->has_transform = t->has_transform;
    info->tile_cells = t->tile_cells;
    info->max_error = t->max_error;
    info->error_metric = t->error_metric;
    for (int f = 0; f < VXT_FACES; f++) {
        info->faces[f] = t->faces[f];
        info->value_count += vxt__face_values(t, f);
    }
    info->decoded_bytes = info->value_count * vxt__sample_size(t->type);
}

float vxt_sample(const vxt_texture *t, int face, uint32_t j, uint32_t k, uint32_t a, uint32_t b) {
    if (face < 0 || face >= VXT_FACES) return NAN;
    const vxt_face_info *F = &t->faces[face];
    if (j >= F->grid[0] || k >= F->grid[1] || a >= t->na || b >= t->nb) return NAN;
    return t->tab[face][(((size_t)k * F->grid[0] + j) * t->nb + b) * t->na + a];
}

size_t vxt_texture_chunk_count(const vxt_texture *t) {
    return t->chunk_count;
}

int vxt_texture_chunk(const vxt_texture *t, size_t i, vxt_chunk_info *out) {
    if (i >= t->chunk_count) return 0;
    *out = t->chunks[i];
    return 1;
}

void vxt_sample_direction(const vxt_texture *t, uint32_t a, uint32_t b, double d[3]) {
    /* Both axes share one sample count in v1 (na == nb). */
    vxt_param_to_dir(t->param, t->na, (double)a, (double)b, d);
}
