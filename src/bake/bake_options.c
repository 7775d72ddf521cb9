/* The public bake entry: option defaults, their checks, and the choice
 * between a bake at a given resolution (bake.c) and one for an accuracy
 * (autores.c). */
#include "kind.h"
#include "radiance.h"

#include <math.h>

static void bake_defaults(vxt_bake_options *o) {
    memset(o, 0, sizeof *o);
    o->struct_size = sizeof *o;
    o->cells = 16;
    o->angles = 16;
    /* measured (bench/results/sizes.md): at equal bytes face pairs are 5-20x
     * more accurate than per-face direction tables on smooth scenes, 2x on the
     * Disney cloud */
    o->param = VXT_PARAM_PAIRS;
    o->layout = VXT_LAYOUT_NODES;
    o->type = VXT_SAMPLE_F32;
    o->threads = 0;
    o->tile_cells = 0;                  /* the baker chooses (bake.c) */
    o->error_metric = VXT_ERROR_SCALES; /* keeps tau where T is small (format-spec 6.6) */
    o->auto_rays = 3000;
    o->auto_check_rays = 30000;
    o->interp = VXT_INTERP_CUBIC; /* measured: same bytes, about 3x lower median error than bilinear */
    for (int c = 0; c < 3; c++)
        o->light_color[c] = o->albedo[c] = o->emission_color[c] = 1;
    o->emission_scale = 1;
}

void vxt_bake_options_init_sized(vxt_bake_options *o, size_t size) {
    vxt_bake_options d;
    bake_defaults(&d);
    vxt__init_sized(o, size, &d, sizeof d);
}

static vxt_result check_options(const vxt_source *src, const vxt_bake_options *opt, vxt_diag *diag) {
    for (int i = 0; i < 3; i++)
        VXT__FAIL_IF(!(src->box_min[i] < src->box_max[i]) || !isfinite(src->box_min[i]) ||
                         !isfinite(src->box_max[i]) || !isfinite(src->box_max[i] - src->box_min[i]),
                     diag, VXT_ERR_INVALID_ARG,
                     "source box: finite min < max, with a finite size, needed on axis %d", i);
    VXT__FAIL_IF(opt->cells < 1 || opt->cells > 65536, diag, VXT_ERR_INVALID_ARG,
                 "cells = %d: expected 1 .. 65536", opt->cells);
    VXT__FAIL_IF(!vxt__param_known((uint32_t)opt->param), diag, VXT_ERR_INVALID_ARG, "param = %d: unknown",
                 (int)opt->param);
    VXT__FORWARD(vxt__kind_for(opt->param)->rules->check_options(opt, diag));
    VXT__FAIL_IF(opt->layout != VXT_LAYOUT_NODES && opt->layout != VXT_LAYOUT_CENTRES, diag,
                 VXT_ERR_INVALID_ARG, "layout = %d: unknown", (int)opt->layout);
    VXT__FAIL_IF(opt->type != VXT_SAMPLE_F32 && opt->type != VXT_SAMPLE_F16, diag, VXT_ERR_INVALID_ARG,
                 "sample type = %d: unknown", (int)opt->type);
    VXT__FAIL_IF(opt->tile_cells < 0 || opt->tile_cells > 65536, diag, VXT_ERR_INVALID_ARG,
                 "tile_cells = %d: expected 1 .. 65536, or 0 for the default", opt->tile_cells);
    VXT__FAIL_IF(!(opt->max_error >= 0) || !isfinite(opt->max_error), diag, VXT_ERR_INVALID_ARG,
                 "max_error = %g: expected a finite value >= 0", opt->max_error);
    VXT__FAIL_IF(opt->max_error > 0 && !opt->auto_resolution &&
                     vxt__kind_for(opt->param)->budget_codec == VXT__CODEC_QUADTREE &&
                     ((opt->angles - 1) & (opt->angles - 2)),
                 diag, VXT_ERR_INVALID_ARG,
                 "angles = %d: quadtree tables (max_error > 0) need 2^L + 1 (9, 17, 33, 65, ...)",
                 opt->angles);
    VXT__FAIL_IF(opt->max_error > 0 && opt->type != VXT_SAMPLE_F32, diag, VXT_ERR_INVALID_ARG,
                 "max_error with float16 samples: quadtree tables store their own quantized values");
    VXT__FAIL_IF(opt->interp != VXT_INTERP_BILINEAR && opt->interp != VXT_INTERP_CUBIC, diag,
                 VXT_ERR_INVALID_ARG, "interp = %d: unknown", (int)opt->interp);
    VXT__FAIL_IF(opt->levels < 0 || opt->levels > VXT__MAX_LEVELS, diag, VXT_ERR_INVALID_ARG,
                 "levels = %d: expected 0 (default) .. %d", opt->levels, VXT__MAX_LEVELS);
    VXT__FAIL_IF((unsigned)opt->error_metric > VXT_ERROR_SCALES, diag, VXT_ERR_INVALID_ARG,
                 "error_metric = %d: unknown", (int)opt->error_metric);
    VXT__FAIL_IF(opt->auto_resolution && (opt->auto_rays < 100 || opt->auto_rays > 10000000), diag,
                 VXT_ERR_INVALID_ARG, "auto_rays = %d: expected 100 .. 10000000", opt->auto_rays);
    VXT__FAIL_IF(opt->auto_resolution && (opt->auto_check_rays < 100 || opt->auto_check_rays > 10000000),
                 diag, VXT_ERR_INVALID_ARG, "auto_check_rays = %d: expected 100 .. 10000000",
                 opt->auto_check_rays);
    VXT__FAIL_IF(opt->auto_resolution && !(opt->max_error > 0), diag, VXT_ERR_INVALID_ARG,
                 "auto_resolution needs max_error > 0 (the target)");
    VXT__FAIL_IF(opt->profiles && !vxt__kind_for(opt->param)->bake_profiles, diag, VXT_ERR_INVALID_ARG,
                 "profiles: only face-pair tables (param pairs) store depth profiles, not %s",
                 vxt_param_name(opt->param));
    VXT__FAIL_IF(opt->radiance && !vxt__kind_for(opt->param)->bake_radiance, diag, VXT_ERR_INVALID_ARG,
                 "radiance: only face-pair tables (param pairs) store radiance tables, not %s",
                 vxt_param_name(opt->param));
    VXT__FAIL_IF(opt->emission && !opt->radiance, diag, VXT_ERR_INVALID_ARG,
                 "emission: stored in the radiance tables, so it needs radiance (and a light)");
    if (opt->radiance) VXT__FORWARD(vxt__radiance_check(opt, diag));
    if (opt->light_cells > 0) { /* before any work: the light volume is baked after the tables */
        const double *d = opt->light_dir;
        double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        VXT__FAIL_IF(!(len > 0) || !isfinite(len), diag, VXT_ERR_INVALID_ARG,
                     "light_dir = (%g, %g, %g): expected a finite direction, not zero", d[0], d[1], d[2]);
    }
    VXT__FAIL_IF(!(opt->profile_error >= 0) || !isfinite(opt->profile_error), diag, VXT_ERR_INVALID_ARG,
                 "profile_error = %g: expected a finite tau >= 0 (0: the default)", opt->profile_error);
    return VXT_OK;
}

vxt_result vxt__bake_options_take(const vxt_source *src, const vxt_bake_options *opt_in,
                                  vxt_bake_options *opt, vxt_diag *diag) {
    VXT__FAIL_IF(!src || !src->density, diag, VXT_ERR_INVALID_ARG, "source has no density callback");
    vxt_bake_options_init(opt);
    if (opt_in) {
        size_t n = opt_in->struct_size < sizeof *opt ? opt_in->struct_size : sizeof *opt;
        VXT__FAIL_IF(n < sizeof(size_t), diag, VXT_ERR_INVALID_ARG, "bake options: struct_size not set");
        memcpy(opt, opt_in, n);
    }
    if (opt->radiance && opt->light_cells == 0) opt->light_cells = 64; /* the light it is lit by */
    return check_options(src, opt, diag);
}

vxt_result vxt_bake(const vxt_source *src, const vxt_bake_options *opt_in, vxt_texture **out,
                    vxt_diag *diag) {
    VXT__FAIL_IF(!out, diag, VXT_ERR_INVALID_ARG, "out is NULL");
    *out = NULL;
    vxt_bake_options opt;
    VXT__FORWARD(vxt__bake_options_take(src, opt_in, &opt, diag));
    if (opt.auto_resolution) return vxt__bake_auto(src, &opt, out, diag);
    return vxt__bake_fixed(src, &opt, out, diag);
}
