/* Baking one part: its share of level-0 cells (and their profiles, light and
 * radiance) and the fingerprint that ties the parts of one bake together.  The
 * baker's side of part.c, out of reach of a file's contents. */
#include "kind.h"
#include "part.h"
#include "profile.h"

#define PART_PROBES 16

/* FNV-1a, 64 bits */
static uint64_t fnv(uint64_t h, const void *data, size_t n) {
    const uint8_t *p = data;
    for (size_t i = 0; i < n; i++)
        h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

/* The options, the box and the exact optical depth of a few fixed lines: two
 * bakes of different sources (or options) share it only by accident. */
static uint64_t fingerprint(const vxt_part *P, const vxt_source *src) {
    uint8_t o[VXT__PART_OPTION_BYTES];
    vxt__part_put_options(o, P);
    uint64_t h = fnv(0xcbf29ce484222325ull, o, sizeof o), seed = 0x9a7f1e5d;
    for (int i = 0; i < PART_PROBES; i++) {
        double org[3], d[3], t0, t1, tau = 0;
        vxt_random_line(&seed, src->box_min, src->box_max, org, d);
        if (vxt__clip_box(src->box_min, src->box_max, org, d, &t0, &t1) && t1 > t0)
            tau = vxt_source_integrate(src, org, d, t0, t1);
        uint8_t b[8];
        vxt__wrf64(b, tau);
        h = fnv(h, b, 8);
    }
    return h;
}

/* The part's lines' depth profiles, as the whole bake fits them. */
static vxt_result part_profiles(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                                vxt_part *P, vxt_diag *diag) {
    P->profiles = vxt__malloc(P->ap, (P->value_count ? P->value_count : 1) * sizeof *P->profiles);
    VXT__FAIL_IF(!P->profiles, diag, VXT_ERR_NOMEM, "out of memory for %llu profiles",
                 (unsigned long long)P->value_count);
    P->profile_error = vxt__profile_budget(opt);
    return vxt__bake_profile_cells(src, t, opt, P->cell_begin, P->cell_end, P->profiles, diag);
}

vxt_result vxt_bake_part(const vxt_source *src, const vxt_bake_options *opt_in, uint32_t index,
                         uint32_t count, vxt_part **out, vxt_diag *diag) {
    VXT__FAIL_IF(!out, diag, VXT_ERR_INVALID_ARG, "out is NULL");
    *out = NULL;
    VXT__FAIL_IF(count < 1 || count > VXT__PART_MAX_COUNT || index >= count, diag, VXT_ERR_INVALID_ARG,
                 "part %u of %u: expected 0 <= index < count <= %u", index, count, VXT__PART_MAX_COUNT);
    vxt_bake_options opt;
    VXT__FORWARD(vxt__bake_options_take(src, opt_in, &opt, diag));
    VXT__FAIL_IF(opt.auto_resolution, diag, VXT_ERR_INVALID_ARG,
                 "a part needs the resolution: choose it first (README \"Bakes past one machine\")");
    VXT__FAIL_IF(opt.sketch_cells > 0, diag, VXT_ERR_INVALID_ARG,
                 "sketch_cells = %d: parts do not carry a density sketch (bake it whole, or use profiles)",
                 opt.sketch_cells);
    VXT__FAIL_IF(opt.light_cells > 0 && opt.profiles, diag, VXT_ERR_INVALID_ARG,
                 "a part carries depth profiles or a light volume, not both (bake it whole)");
    vxt_part *P = vxt__part_new(opt.alloc);
    VXT__FAIL_IF(!P, diag, VXT_ERR_NOMEM, "out of memory");
    P->opt = opt;
    memcpy(P->box_min, src->box_min, sizeof P->box_min);
    memcpy(P->box_max, src->box_max, sizeof P->box_max);
    P->exact = src->integrate != NULL;
    P->index = index;
    P->count = count;
    vxt_texture *t = NULL;
    vxt_result r = vxt__part_geometry(P, &t, diag);
    if (r == VXT_OK) {
        P->cell_count = vxt__cell_count(t);
        P->cell_begin = vxt__part_split_point(t, index, count);
        P->cell_end = vxt__part_split_point(t, index + 1, count);
        P->value_count = vxt__cell_values_before(t, P->cell_end) - vxt__cell_values_before(t, P->cell_begin);
        P->values = vxt__malloc(P->ap, (P->value_count ? P->value_count : 1) * sizeof(float));
        if (!P->values)
            r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for %llu values",
                          (unsigned long long)P->value_count);
    }
    if (r == VXT_OK && opt.profiles) r = part_profiles(src, t, &opt, P, diag); /* refuses direction tables */
    if (r == VXT_OK) r = vxt__bake_cells(src, t, &opt, P->cell_begin, P->cell_end, P->values, diag);
    if (r == VXT_OK && opt.light_cells > 0) r = vxt__part_bake_lit(src, t, &opt, P, diag);
    if (r == VXT_OK) P->fingerprint = fingerprint(P, src);
    vxt_texture_free(t);
    if (r != VXT_OK) {
        vxt_part_free(P);
        return r;
    }
    *out = P;
    return VXT_OK;
}
