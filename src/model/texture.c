/* The texture object: creation, metadata, transform and introspection. */
#include "kind.h"
#include "light.h"
#include "profile.h"
#include "radiance.h"
#include "sketch.h"
#include "store.h"

#include <math.h>
#include <stdatomic.h>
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
    t->level_count = 1;
    t->w2o_scale = 1;
    return VXT_OK;
}

vxt_result vxt__texture_alloc_tables(vxt_texture *t, vxt_diag *diag) {
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            uint64_t n = vxt__level_face_values(&t->lv[l], f);
            VXT__FAIL_IF(n > SIZE_MAX / sizeof(float), diag, VXT_ERR_NOMEM,
                         "level %d face %d table too large for this machine", l, f);
            t->lv[l].tab[f] = vxt__malloc(t->ap, (size_t)n * sizeof(float));
            VXT__FAIL_IF(!t->lv[l].tab[f], diag, VXT_ERR_NOMEM,
                         "out of memory for level %d face %d table (%llu values)", l, f,
                         (unsigned long long)n);
        }
    return VXT_OK;
}

vxt_result vxt__profiles_alloc(vxt_texture *t, vxt_diag *diag) {
    vxt__profiles_free(t);
    for (int f = 0; f < VXT_FACES; f++) {
        uint64_t n = vxt__level_face_values(&t->lv[0], f);
        VXT__FAIL_IF(n > SIZE_MAX / sizeof(vxt__profile), diag, VXT_ERR_NOMEM,
                     "face %d profiles too large for this machine", f);
        t->prof[f] = vxt__calloc(t->ap, (size_t)n, sizeof(vxt__profile));
        VXT__FAIL_IF(!t->prof[f], diag, VXT_ERR_NOMEM, "out of memory for face %d profiles (%llu lines)", f,
                     (unsigned long long)n);
    }
    t->prof_resident = 1;
    return VXT_OK;
}

void vxt__profiles_free(vxt_texture *t) {
    const vxt_allocator *a = t->ap;
    for (int f = 0; f < VXT_FACES; f++) {
        vxt__free(a, t->prof[f]);
        t->prof[f] = NULL;
    }
    t->prof_resident = 0;
}

int vxt__texture_prepare(vxt_texture *t) {
    if (t->level_count < 1 || t->level_count > VXT__MAX_LEVELS || t->tile_cells < 1) return 0;
    int nodes = t->layout == VXT_LAYOUT_NODES;
    for (int a = 0; a < 3; a++)
        t->face_tol[a] = 1e-9 * (t->hi[a] - t->lo[a]);
    t->pos_bias = nodes ? 0 : -0.5;
    for (int l = 0; l < t->level_count; l++) {
        vxt__level *L = &t->lv[l];
        if (l == 0) {
            for (int f = 0; f < VXT_FACES; f++)
                for (int e = 0; e < 2; e++)
                    L->grid[f][e] = t->faces[f].grid[e];
        } else { /* section 4.3: halve cells (nodes) or samples (centres), rounding up */
            const vxt__level *P = &t->lv[l - 1];
            L->na = (P->na - 1 + 1) / 2 + 1;
            L->nb = (P->nb - 1 + 1) / 2 + 1;
            for (int f = 0; f < VXT_FACES; f++)
                for (int e = 0; e < 2; e++)
                    L->grid[f][e] = nodes ? P->grid[f][e] / 2 + 1 : (P->grid[f][e] + 1) / 2;
        }
        L->dir_scale = t->lv[0].na > 1 ? (double)(L->na - 1) / (double)(t->lv[0].na - 1) : 1;
        vxt__kind_of(t)->layout_level(t, l);
        for (int f = 0; f < VXT_FACES; f++)
            for (int e = 0; e < 2; e++) {
                double n = (double)L->grid[f][e] - (nodes ? 1 : 0);
                L->pos_scale[f][e] = n > 0 ? n / t->faces[f].extent[e] : 0;
                L->tiles[f][e] = vxt__tiles_along(L->grid[f][e], t->tile_cells);
            }
    }
    size_t ci = 0; /* file order: coarsest level first, then faces, then tiles */
    for (int l = t->level_count - 1; l >= 0; l--)
        for (int f = 0; f < VXT_FACES; f++) {
            t->lv[l].chunk0[f] = ci;
            ci += (size_t)t->lv[l].tiles[f][0] * t->lv[l].tiles[f][1];
        }
    return 1;
}

void vxt_texture_free(vxt_texture *t) {
    if (!t) return;
    const vxt_allocator *a = t->ap;
    vxt_allocator copy;
    if (a) {
        copy = *a;
        a = &copy;
    }
    vxt__store_free(t);
    for (int l = 0; l < VXT__MAX_LEVELS; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            vxt__free(a, t->lv[l].tab[f]);
            vxt__free(a, t->lv[l].half[f]);
            vxt__free(a, t->lv[l].q8[f]);
            vxt__free(a, t->lv[l].q8p[f]);
        }
    vxt__profiles_free(t);
    vxt__sketch_free(t->sketch, a);
    vxt__light_free(t->light, a);
    vxt__radiance_free(t->rad, a);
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
    if (!t || !key) return NULL;
    for (size_t i = 0; i < t->meta_count; i++)
        if (!strcmp(t->meta_key[i], key)) return t->meta_val[i];
    return NULL;
}

size_t vxt_texture_meta_count(const vxt_texture *t) {
    return t ? t->meta_count : 0;
}

void vxt_texture_meta_at(const vxt_texture *t, size_t i, const char **key, const char **value) {
    int in = t && i < t->meta_count;
    *key = in ? t->meta_key[i] : NULL;
    *value = in ? t->meta_val[i] : NULL;
}

void vxt__texture_set_scale(vxt_texture *t) {
    const double *m = t->w2o;
    double det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
                 m[2] * (m[4] * m[9] - m[5] * m[8]);
    t->w2o_scale = det != 0 && isfinite(det) ? cbrt(fabs(det)) : 1;
}

vxt_result vxt_texture_set_transform(vxt_texture *t, const double m[12]) {
    double inv[12];
    if (!t || !m || !vxt__affine_invert(m, inv)) return VXT_ERR_INVALID_ARG;
    memcpy(t->o2w, m, sizeof t->o2w);
    memcpy(t->w2o, inv, sizeof t->w2o);
    t->has_transform = memcmp(m, IDENTITY, sizeof IDENTITY) != 0;
    vxt__texture_set_scale(t);
    return VXT_OK;
}

vxt_result vxt_texture_set_interp(vxt_texture *t, vxt_interp interp) {
    if (!t || (interp != VXT_INTERP_BILINEAR && interp != VXT_INTERP_CUBIC)) return VXT_ERR_INVALID_ARG;
    t->interp = interp;
    return VXT_OK;
}

vxt_result vxt_texture_set_oblique_exits(vxt_texture *t, int on) {
    if (!t || (on && (!vxt__kind_of(t)->oblique_exits || t->lines_once))) return VXT_ERR_INVALID_ARG;
    t->oblique_exits = on != 0;
    return VXT_OK;
}

vxt_result vxt_texture_set_error_budget(vxt_texture *t, vxt_error_metric metric, double max_error) {
    if (!t || !(max_error >= 0) || !isfinite(max_error) || (unsigned)metric > VXT_ERROR_SCALES)
        return VXT_ERR_INVALID_ARG;
    if (max_error > 0) {
        uint32_t m = t->lv[0].na - 1;
        if (vxt__kind_of(t)->budget_codec == VXT__CODEC_QUADTREE &&
            (t->lv[0].na != t->lv[0].nb || (m & (m - 1))))
            return VXT_ERR_INVALID_ARG;                            /* quadtrees need 2^L + 1 */
        if (t->type != VXT_SAMPLE_F32) return VXT_ERR_INVALID_ARG; /* they quantize for themselves */
    }
    t->max_error = max_error;
    t->error_metric = metric;
    t->format_minor = vxt__format_minor(t);
    return VXT_OK;
}

static void fill_info(const vxt_texture *t, vxt_info *info) {
    info->format_major = t->format_major;
    info->format_minor = t->format_minor;
    info->param = t->param;
    info->layout = t->layout;
    info->type = t->type;
    info->angles[0] = t->lv[0].na;
    info->angles[1] = t->lv[0].nb;
    memcpy(info->box_min, t->lo, sizeof t->lo);
    memcpy(info->box_max, t->hi, sizeof t->hi);
    memcpy(info->object_to_world, t->o2w, sizeof t->o2w);
    memcpy(info->world_to_object, t->w2o, sizeof t->w2o);
    info->has_transform = t->has_transform;
    info->tile_cells = t->tile_cells;
    info->interp = t->interp;
    info->lines_once = t->lines_once;
    info->oblique_exits = t->oblique_exits;
    info->max_error = t->max_error;
    info->error_metric = t->error_metric;
    info->level_count = t->level_count;
    info->profiles = t->profiles;
    info->profiles_ready = vxt__profiles_ready(t);
    info->profile_error = t->profile_error;
    info->half_tables = t->half != 0;
    info->resident = t->q8 ? VXT_RESIDENT_Q8 : t->half ? VXT_RESIDENT_F16 : VXT_RESIDENT_F32;
    info->resident_max_dtau = t->held_max_dtau;
    info->resident_max_dt = t->held_max_dt;
    if (t->sketch) {
        memcpy(info->sketch_nodes, t->sketch->g.n, sizeof info->sketch_nodes);
        info->sketch_scale = t->sketch->scale;
    }
    if (t->light) {
        memcpy(info->light_nodes, t->light->g.n, sizeof info->light_nodes);
        memcpy(info->light_dir, t->light->dir, sizeof info->light_dir);
    }
    if (t->rad) {
        info->radiance = 1;
        memcpy(info->light_color, t->rad->color, sizeof info->light_color);
        memcpy(info->albedo, t->rad->albedo, sizeof info->albedo);
        info->phase_g = t->rad->g;
        info->emission = t->rad->e[0][0] != NULL;
        info->emission_scale = t->rad->e_scale;
        memcpy(info->emission_name, t->rad->e_name, sizeof info->emission_name);
        memcpy(info->emission_color, t->rad->e_color, sizeof info->emission_color);
    }
    if (t->store)
        for (size_t i = 0; i < t->store->prof_count; i++)
            info->profile_bytes += VXT__CHUNK_LEADER + t->store->prof_chunks[i].stored_size;
    for (int f = 0; f < VXT_FACES; f++) {
        info->faces[f] = t->faces[f];
        info->value_count += vxt__face_values(t, f);
        info->values_per_sample[f] = t->lv[0].per_cell[f];
    }
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++)
            info->all_levels_value_count += vxt__level_face_values(&t->lv[l], f);
    info->decoded_bytes = info->value_count * vxt__sample_size(t->type);
}

vxt_result vxt_texture_info(const vxt_texture *t, vxt_info *info) {
    if (!info) return VXT_ERR_INVALID_ARG;
    vxt_info I = {.struct_size = sizeof I};
    memset(&I, 0, sizeof I);
    if (t) fill_info(t, &I);
    if (!vxt__put_sized(info, &I, sizeof I, VXT__SIZE_1_0(vxt_info, phase_g))) return VXT_ERR_INVALID_ARG;
    return t ? VXT_OK : VXT_ERR_INVALID_ARG;
}

float vxt_sample(const vxt_texture *t, int face, uint32_t j, uint32_t k, uint32_t a, uint32_t b) {
    return vxt_sample_at(t, 0, face, j, k, a, b);
}

vxt_result vxt_texture_hold(vxt_texture *t, vxt_resident form, vxt_diag *diag) {
    VXT__FAIL_IF(!t, diag, VXT_ERR_INVALID_ARG, "hold: no texture");
    VXT__FAIL_IF(form != VXT_RESIDENT_F32 && form != VXT_RESIDENT_F16 && form != VXT_RESIDENT_Q8, diag,
                 VXT_ERR_INVALID_ARG, "hold: form %d is not f32 (0), f16 (1) or q8 (2)", (int)form);
    vxt_resident now = t->q8 ? VXT_RESIDENT_Q8 : t->half ? VXT_RESIDENT_F16 : VXT_RESIDENT_F32;
    if (form == now) return VXT_OK;
    VXT__FAIL_IF(now != VXT_RESIDENT_F32, diag, VXT_ERR_UNSUPPORTED,
                 "hold %s: the tables are held as %s already; read the file again", vxt_resident_name(form),
                 vxt_resident_name(now));
    if (form == VXT_RESIDENT_F16) return vxt_texture_hold_half(t, diag);
    const vxt__kind *K = vxt__kind_of(t);
    VXT__FAIL_IF(!K->rules->hold_q8, diag, VXT_ERR_UNSUPPORTED,
                 "q8 tables: face-pair textures only (this one has %s tables)", vxt_param_name(t->param));
    return K->rules->hold_q8(t, diag);
}

vxt_result vxt_texture_hold_half(vxt_texture *t, vxt_diag *diag) {
    VXT__FAIL_IF(!t, diag, VXT_ERR_INVALID_ARG, "hold half: no texture");
    if (t->half) return VXT_OK;
    VXT__FAIL_IF(t->q8, diag, VXT_ERR_UNSUPPORTED,
                 "hold f16: the tables are held as q8 already; read the file again");
    const vxt__kind *K = vxt__kind_of(t);
    VXT__FAIL_IF(!K->rules->hold_half, diag, VXT_ERR_UNSUPPORTED,
                 "binary16 tables: face-pair textures only (this one has %s tables)",
                 vxt_param_name(t->param));
    return K->rules->hold_half(t, diag);
}

float vxt_sample_at(const vxt_texture *t, int level, int face, uint32_t j, uint32_t k, uint32_t a,
                    uint32_t b) {
    if (!t || level < 0 || level >= t->level_count || face < 0 || face >= VXT_FACES) return NAN;
    const vxt__level *L = &t->lv[level];
    if (j >= L->grid[face][0] || k >= L->grid[face][1]) return NAN;
    size_t s;
    if (!vxt__kind_of(t)->rules->sample_index(L, face, a, b, &s)) return NAN;
    vxt__cellref c;
    vxt__cells_lock(t);
    float v =
        vxt__cell_ref(t, level, face, j, k, &c) ? vxt__cellref_at(&c, s) : NAN; /* not in, not fetched */
    vxt__cells_unlock(t);
    return v;
}

float vxt_sample_line(const vxt_texture *t, int level, int fa, uint32_t ja, uint32_t ka, int fb, uint32_t jb,
                      uint32_t kb) {
    if (!t || level < 0 || level >= t->level_count || fa < 0 || fb < 0 || fa >= VXT_FACES ||
        fb >= VXT_FACES || fa == fb)
        return NAN;
    const vxt__kind_rules *K = vxt__kind_of(t)->rules;
    int f;
    uint32_t j, k, a;
    if (!K->line_sample || !K->line_sample(&t->lv[level], fa, ja, ka, fb, jb, kb, &f, &j, &k, &a)) return NAN;
    return vxt_sample_at(t, level, f, j, k, a, 0);
}

static void fill_level(const vxt_texture *t, int level, vxt_level_info *out) {
    const vxt__level *L = &t->lv[level];
    out->angles[0] = L->na;
    out->angles[1] = L->nb;
    for (int f = 0; f < VXT_FACES; f++) {
        out->grid[f][0] = L->grid[f][0];
        out->grid[f][1] = L->grid[f][1];
        out->value_count += vxt__level_face_values(L, f);
        out->values_per_sample[f] = L->per_cell[f];
        size_t n = (size_t)L->tiles[f][0] * L->tiles[f][1];
        const struct vxt__store *s = t->store;
        for (size_t i = 0; i < n && s; i++) {
            const vxt_chunk_info *c = &s->chunks[L->chunk0[f] + i];
            out->stored_bytes += c->stored_size + VXT__CHUNK_LEADER;
            out->chunks++;
            if (!s->ready || atomic_load_explicit(&s->ready[L->chunk0[f] + i], memory_order_acquire))
                out->chunks_ready++;
        }
    }
}

vxt_result vxt_texture_level(const vxt_texture *t, int level, vxt_level_info *out) {
    if (!t || !out || level < 0 || level >= t->level_count) return VXT_ERR_INVALID_ARG;
    vxt_level_info I = {.struct_size = sizeof I};
    memset(&I, 0, sizeof I);
    fill_level(t, level, &I);
    int ok = vxt__put_sized(out, &I, sizeof I, VXT__SIZE_1_0(vxt_level_info, values_per_sample));
    return ok ? VXT_OK : VXT_ERR_INVALID_ARG;
}

size_t vxt_texture_chunk_count(const vxt_texture *t) {
    return t ? vxt__chunk_count(t) : 0;
}

vxt_result vxt_texture_chunk(const vxt_texture *t, size_t i, vxt_chunk_info *out) {
    if (!t || !out || i >= vxt__chunk_count(t)) return VXT_ERR_INVALID_ARG;
    int ok = vxt__put_sized(out, vxt__chunk(t, i), sizeof *out, VXT__SIZE_1_0(vxt_chunk_info, crc));
    return ok ? VXT_OK : VXT_ERR_INVALID_ARG;
}

void vxt_sample_direction(const vxt_texture *t, uint32_t a, uint32_t b, double d[3]) {
    /* Both axes share one sample count in v1 (na == nb). */
    vxt_param_to_dir(t->param, t->lv[0].na, (double)a, (double)b, d);
}
