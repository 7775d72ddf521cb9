/* A part's light volume and radiance tables baked (format-spec 12, version
 * 3): every part bakes the whole light volume (small, and the same bytes in
 * each), and its own lines' radiance and emission. */
#include "light.h"
#include "part.h"
#include "radiance.h"

vxt_result vxt__part_bake_lit(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt, vxt_part *P,
                              vxt_diag *diag) {
    VXT__FAIL_IF(P->profiles, diag, VXT_ERR_INVALID_ARG,
                 "a part carries depth profiles or a light volume, not both (bake it whole)");
    VXT__FORWARD(vxt__bake_light(src, t, opt, diag));
    vxt__buf b = {NULL, 0, 0, P->ap, 0};
    vxt__light_put(t->light, &b);
    if (b.failed) {
        vxt__free(P->ap, b.p);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for the light volume");
    }
    P->light_bytes = b.p;
    P->light_len = b.len;
    if (!opt->radiance) return VXT_OK;
    VXT__FORWARD(vxt__bake_radiance_cells(src, t, opt, P->cell_begin, P->cell_end, diag));
    for (int w = 0; w < 2; w++) {
        P->rad[w] = vxt__malloc(P->ap, (P->value_count ? P->value_count : 1) * sizeof(float));
        VXT__FAIL_IF(!P->rad[w], diag, VXT_ERR_NOMEM, "out of memory for %llu radiance values",
                     (unsigned long long)P->value_count);
        vxt__part_runs(t, P, (void *const *)t->rad->v[w], P->rad[w], sizeof(float), 0);
    }
    if (!opt->emission) return VXT_OK;
    P->emission = vxt__emission_colored(t->rad) ? 2 : 1; /* white: the bytes of parts before colour */
    P->emis_scale = t->rad->e_scale;
    memcpy(P->emis_name, t->rad->e_name, sizeof P->emis_name);
    memcpy(P->emis_color, t->rad->e_color, sizeof P->emis_color);
    for (int w = 0; w < 2; w++) {
        P->emis[w] = vxt__malloc(P->ap, (P->value_count ? P->value_count : 1) * sizeof(float));
        VXT__FAIL_IF(!P->emis[w], diag, VXT_ERR_NOMEM, "out of memory for %llu emission values",
                     (unsigned long long)P->value_count);
        vxt__part_runs(t, P, (void *const *)t->rad->e[w], P->emis[w], sizeof(float), 0);
    }
    return VXT_OK;
}
