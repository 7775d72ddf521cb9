/* Baking the light volume (format-spec 15): the transmittance from every
 * node to the box's exit toward the light, integrated as the tables are. */
#include "light.h"

#include "kind.h"

#include <math.h>

typedef struct light_ctx {
    const vxt_source *src;
    const double *lo, *hi, *dir;
} light_ctx;

/* Transmittance from node p to the box's exit toward the light, integrated
 * as the tables are (exactly where the source can). */
static double node_transmittance(const void *ctx, const double p[3], const uint32_t ix[3]) {
    const light_ctx *c = ctx;
    (void)ix;
    double t1 = vxt__exit_distance(c->lo, c->hi, p, c->dir);
    return t1 > 0 ? exp(-vxt_source_integrate(c->src, p, c->dir, 0, t1)) : 1;
}

vxt_result vxt__bake_light(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                           vxt_diag *diag) {
    uint32_t n[3];
    VXT__FAIL_IF(!vxt__grid3_dims(t->lo, t->hi, opt->light_cells, n), diag, VXT_ERR_INVALID_ARG,
                 "light_cells = %d: expected 1 .. %d", opt->light_cells, VXT__GRID_MAX_NODES - 1);
    const double *d = opt->light_dir;
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    VXT__FAIL_IF(!(len > 0) || !isfinite(len), diag, VXT_ERR_INVALID_ARG,
                 "light_dir = (%g, %g, %g): expected a finite direction, not zero", d[0], d[1], d[2]);
    vxt__light *L = vxt__light_new(n, t->lo, t->hi, t->ap);
    size_t count = (size_t)n[0] * n[1] * n[2];
    double *T = L ? vxt__malloc(t->ap, count * sizeof *T) : NULL;
    if (!T) {
        vxt__light_free(L, t->ap);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for a %u x %u x %u light volume", n[0], n[1],
                         n[2]);
    }
    for (int k = 0; k < 3; k++)
        L->dir[k] = d[k] / len;
    light_ctx ctx = {src, t->lo, t->hi, L->dir};
    vxt__grid3_fill(&L->g, t->hi, node_transmittance, &ctx, T, opt->threads);
    for (size_t i = 0; i < count; i++)
        L->code[i] = (uint16_t)lround(65535 * (T[i] > 0 ? (T[i] < 1 ? T[i] : 1) : 0)); /* NaN: 0 */
    vxt__free(t->ap, T);
    vxt__light_decode(L);
    vxt__light_free(t->light, t->ap);
    t->light = L;
    t->format_minor = vxt__format_minor(t);
    return VXT_OK;
}
