/* Radiance tables at bake time (format-spec 16): the options checked and the
 * tables made ready for the kind's integrator (kinds/pairs_bake.c). */
#include "radiance.h"

#include <math.h>
#include <string.h>

vxt_result vxt__radiance_check(const vxt_bake_options *opt, vxt_diag *diag) {
    for (int c = 0; c < 3; c++) {
        VXT__FAIL_IF(!(opt->light_color[c] >= 0) || !isfinite(opt->light_color[c]), diag, VXT_ERR_INVALID_ARG,
                     "light_color[%d] = %g: expected a finite value >= 0", c, opt->light_color[c]);
        VXT__FAIL_IF(!(opt->albedo[c] >= 0 && opt->albedo[c] <= 1), diag, VXT_ERR_INVALID_ARG,
                     "albedo[%d] = %g: expected 0 .. 1", c, opt->albedo[c]);
    }
    VXT__FAIL_IF(!(fabs(opt->phase_g) < 1), diag, VXT_ERR_INVALID_ARG, "phase_g = %g: expected -1 < g < 1",
                 opt->phase_g);
    VXT__FAIL_IF(opt->emission && (!opt->emission->density || !(opt->emission_scale > 0) ||
                                   !isfinite(opt->emission_scale)),
                 diag, VXT_ERR_INVALID_ARG, "emission: %s",
                 !opt->emission->density ? "the source has no density callback"
                                         : "emission_scale must be finite and > 0");
    for (int c = 0; c < 3; c++)
        VXT__FAIL_IF(!(opt->emission_color[c] >= 0) || !isfinite(opt->emission_color[c]), diag,
                     VXT_ERR_INVALID_ARG, "emission_color[%d] = %g: expected a finite value >= 0", c,
                     opt->emission_color[c]);
    VXT__FAIL_IF(opt->emission_name && strlen(opt->emission_name) >= sizeof((vxt__radiance *)0)->e_name, diag,
                 VXT_ERR_INVALID_ARG, "emission_name: %zu bytes, expected at most %zu",
                 strlen(opt->emission_name), sizeof((vxt__radiance *)0)->e_name - 1);
    VXT__FAIL_IF(opt->radiance_steps < 0 || opt->radiance_steps > VXT__RADI_MAXSTEPS, diag,
                 VXT_ERR_INVALID_ARG, "radiance_steps = %d: expected 0 (default %d) .. %d",
                 opt->radiance_steps, VXT__RADI_STEPS, VXT__RADI_MAXSTEPS);
    return VXT_OK;
}

vxt_result vxt__radiance_alloc(vxt_texture *t, const vxt_bake_options *opt, vxt_diag *diag) {
    vxt__radiance *R = vxt__radiance_new(t);
    VXT__FAIL_IF(!R, diag, VXT_ERR_NOMEM, "out of memory for radiance tables");
    if (opt->emission && vxt__radiance_new_emission(t, R) != VXT_OK) {
        vxt__radiance_free(R, t->ap);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for emission tables");
    }
    R->e_scale = opt->emission ? opt->emission_scale : 0;
    memcpy(R->e_color, opt->emission_color, sizeof R->e_color);
    if (opt->emission_name) memcpy(R->e_name, opt->emission_name, strlen(opt->emission_name) + 1);
    memcpy(R->color, opt->light_color, sizeof R->color);
    memcpy(R->albedo, opt->albedo, sizeof R->albedo);
    R->g = opt->phase_g;
    R->steps = (uint32_t)(opt->radiance_steps > 0 ? opt->radiance_steps : VXT__RADI_STEPS);
    /* a table budget E codes S within E / 8 as tau tables are (codec 5 in
     * tau); measured on the demo cloud at 16 cells, E = 0.02, 384^2: image
     * p99 |dL| 0.0037 in 979 KB (E / 4: 0.0045 in 901 KB); flat tables keep
     * 16-bit codes */
    R->levels = opt->max_error > 0 ? 0 : 65535;
    R->budget = opt->max_error > 0 ? opt->max_error / 8 : 0;
    R->e_budget = R->budget; /* in radiance units, as S's (a light of colour 1) */
    vxt__radiance_free(t->rad, t->ap);
    t->rad = R;
    return VXT_OK;
}
