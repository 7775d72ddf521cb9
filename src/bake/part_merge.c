/* The merge of a bake's parts (format-spec 12): the parts checked as one set,
 * their values placed, then the texture vxt_bake would have made, bit for bit
 * (same tables, then the same levels, metadata and writer). */
#include "kind.h"
#include "part.h"

#include <math.h>
#include <stdio.h>

/* What differs between two parts that should be of one bake, or NULL. */
static const char *differs(const vxt_part *a, const vxt_part *b) {
    uint8_t x[VXT__PART_OPTION_BYTES], y[VXT__PART_OPTION_BYTES];
    vxt__part_put_options(x, a);
    vxt__part_put_options(y, b);
    if (a->fingerprint != b->fingerprint) return "the source fingerprint";
    if (memcmp(x, y, sizeof x)) return "the bake options";
    if (a->count != b->count) return "the part count";
    if (a->has_transform != b->has_transform || memcmp(a->transform, b->transform, sizeof a->transform))
        return "the transform";
    if ((a->profiles != NULL) != (b->profiles != NULL) || a->profile_error != b->profile_error)
        return "the depth profiles";
    const char *lit = vxt__part_lit_differs(a, b);
    if (lit) return lit;
    if (a->meta_count != b->meta_count) return "the metadata";
    for (size_t i = 0; i < a->meta_count; i++)
        if (strcmp(a->meta_key[i], b->meta_key[i]) || strcmp(a->meta_val[i], b->meta_val[i]))
            return "the metadata";
    return NULL;
}

/* Each part's cells into the level-0 tables (and profiles). */
static void place(vxt_texture *t, const vxt_part *P) {
    vxt__part_runs(t, P, (void *const *)t->lv[0].tab, P->values, sizeof(float), 1);
    if (P->profiles) vxt__part_runs(t, P, (void *const *)t->prof, P->profiles, sizeof(vxt__profile), 1);
}

static vxt_result check_set(const vxt_part *const *parts, size_t n, vxt_diag *diag) {
    const vxt_part *A = parts[0];
    for (size_t i = 1; i < n; i++) {
        const char *what = differs(A, parts[i]);
        VXT__FAIL_IF(what, diag, VXT_ERR_INVALID_ARG,
                     "part argument %zu (part %u of %u) is not of the bake of argument 1: %s differs", i + 1,
                     parts[i]->index, parts[i]->count, what);
    }
    size_t *seen = vxt__calloc(A->ap, A->count, sizeof *seen);
    VXT__FAIL_IF(!seen, diag, VXT_ERR_NOMEM, "out of memory");
    vxt_result r = VXT_OK;
    for (size_t i = 0; i < n && r == VXT_OK; i++) {
        uint32_t x = parts[i]->index;
        if (seen[x])
            r = vxt__fail(diag, VXT_ERR_INVALID_ARG, "arguments %zu and %zu are both part %u of %u", seen[x],
                          i + 1, x, A->count);
        seen[x] = i + 1;
    }
    for (uint32_t x = 0; x < A->count && r == VXT_OK; x++)
        if (!seen[x])
            r = vxt__fail(diag, VXT_ERR_INVALID_ARG, "part %u of %u is missing (%zu parts given)", x,
                          A->count, n);
    vxt__free(A->ap, seen);
    return r;
}

vxt_result vxt_merge_parts(const vxt_part *const *parts, size_t n, vxt_texture **out, vxt_diag *diag) {
    VXT__FAIL_IF(!out || !parts || n == 0, diag, VXT_ERR_INVALID_ARG, "no parts to merge");
    *out = NULL;
    for (size_t i = 0; i < n; i++)
        VXT__FAIL_IF(!parts[i], diag, VXT_ERR_INVALID_ARG, "part argument %zu is NULL", i + 1);
    VXT__FORWARD(check_set(parts, n, diag));
    const vxt_part *A = parts[0];
    vxt_texture *t = NULL;
    VXT__FORWARD(vxt__part_geometry(A, &t, diag));
    vxt_result r = vxt__texture_alloc_tables(t, diag);
    if (r == VXT_OK && A->profiles) {
        r = vxt__profiles_alloc(t, diag);
        t->profiles = 1;
        t->profile_error = A->profile_error;
        t->format_minor = vxt__format_minor(t);
    }
    for (size_t i = 0; i < n && r == VXT_OK; i++)
        place(t, parts[i]);
    if (r == VXT_OK) r = vxt__part_lit_place(t, parts, n, diag);
    if (r == VXT_OK) r = vxt__build_levels(t, A->opt.levels, diag);
    if (r == VXT_OK) r = vxt__bake_meta(t, &A->opt, A->exact, diag);
    vxt_result m = VXT_OK; /* what the caller set on the parts after baking them, in order */
    for (size_t i = 0; i < A->meta_count && r == VXT_OK && m == VXT_OK; i++)
        m = vxt_texture_set_meta(t, A->meta_key[i], A->meta_val[i]);
    if (r == VXT_OK && m == VXT_OK && A->has_transform) m = vxt_texture_set_transform(t, A->transform);
    if (r == VXT_OK && m != VXT_OK)
        r = vxt__fail(diag, m, "merge: metadata or transform: %s", vxt_strerror(m));
    if (r != VXT_OK) {
        vxt_texture_free(t);
        return r;
    }
    *out = t;
    return VXT_OK;
}
