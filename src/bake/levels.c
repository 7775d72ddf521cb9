/* Levels of detail: each coarse level is prefiltered from the next finer one
 * by the table kind (kind.h); this file owns the pyramid's lifetime. */
#include "kind.h"
#include "store.h"

vxt_result vxt__build_levels(vxt_texture *t, int count, vxt_diag *diag) {
    VXT__FAIL_IF(count < 0 || count > VXT__MAX_LEVELS, diag, VXT_ERR_INVALID_ARG,
                 "levels = %d: expected 0 (default) .. %d", count, VXT__MAX_LEVELS);
    for (int l = 1; l < VXT__MAX_LEVELS; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            vxt__free(t->ap, t->lv[l].tab[f]);
            t->lv[l].tab[f] = NULL;
        }
    vxt__store_free(t); /* a file's chunk index and flags no longer describe these levels */
    t->level_count = count ? count : vxt__kind_of(t)->default_levels(t);
    VXT__FAIL_IF(!vxt__texture_prepare(t), diag, VXT_ERR_INVALID_ARG, "levels: invalid geometry");
    for (int l = 1; l < t->level_count; l++) {
        for (int f = 0; f < VXT_FACES; f++) {
            uint64_t n = vxt__level_face_values(&t->lv[l], f);
            t->lv[l].tab[f] = vxt__malloc(t->ap, (size_t)n * sizeof(float));
            VXT__FAIL_IF(!t->lv[l].tab[f], diag, VXT_ERR_NOMEM, "out of memory for level %d face %d", l, f);
        }
        VXT__FORWARD(vxt__kind_of(t)->build_level(t, l, diag));
    }
    return VXT_OK;
}

vxt_result vxt_texture_build_levels(vxt_texture *t, int count, vxt_diag *diag) {
    VXT__FAIL_IF(!t, diag, VXT_ERR_INVALID_ARG, "texture is NULL");
    VXT__FAIL_IF(vxt__incomplete(t), diag, VXT_ERR_INVALID_ARG,
                 "levels: the texture is lazy or still streaming");
    VXT__FORWARD(vxt__need_float_tables(t, "levels", diag));
    VXT__FAIL_IF(t->dont_care_held, diag, VXT_ERR_UNSUPPORTED,
                 "levels: the file stores each line once, so its tables hold arbitrary values where "
                 "the line is stored at its other end; rebuild levels from a bake");
    vxt_result r = vxt__build_levels(t, count, diag);
    if (r != VXT_OK) { /* leave a valid single-level texture */
        for (int l = 1; l < VXT__MAX_LEVELS; l++)
            for (int f = 0; f < VXT_FACES; f++) {
                vxt__free(t->ap, t->lv[l].tab[f]);
                t->lv[l].tab[f] = NULL;
            }
        t->level_count = 1;
        vxt__texture_prepare(t);
    }
    return r;
}

int vxt__default_levels(const vxt_texture *t) {
    return vxt__kind_of(t)->default_levels(t);
}
