/* Face-pair tables, the baking side (kind_pairs.c holds the kind and its
 * lookups): the node points of every face, tau and depth profiles of the
 * segments between them, exact taps for the resolution search, and the
 * coarse levels' tent prefilter over both node grids. */
#include "kind.h"
#include "pairs_axes.h"
#include "prefilter.h"
#include "profile.h"

#include <math.h>

/* Node points of every face, computed per box axis so that the nodes two
 * faces share on an edge are the same points bit for bit (the same lines,
 * whichever table holds them). */
typedef struct pairs_ctx {
    double *pts[VXT_FACES];
} pairs_ctx;

static double axis_node(const vxt_texture *t, int a, uint32_t i, uint32_t cells) {
    if (i == 0) return t->lo[a];
    if (i >= cells) return t->hi[a];
    return t->lo[a] + (t->hi[a] - t->lo[a]) * ((double)i / (double)cells);
}

void vxt__pairs_bake_end(const vxt_texture *t, void *ctx) {
    pairs_ctx *c = ctx;
    if (!c) return;
    for (int f = 0; f < VXT_FACES; f++)
        vxt__free(t->ap, c->pts[f]);
    vxt__free(t->ap, c);
}

vxt_result vxt__pairs_bake_begin(const vxt_texture *t, void **out) {
    uint32_t cells[3];
    pairs_ctx *c = vxt__calloc(t->ap, 1, sizeof *c);
    *out = c;
    if (!c) return VXT_ERR_NOMEM;
    if (!vxt__pairs_axis_counts(t, cells)) return VXT_ERR_INVALID_ARG;
    for (int f = 0; f < VXT_FACES; f++) {
        const vxt_face_info *F = &t->faces[f];
        uint32_t J = F->grid[0], K = F->grid[1];
        c->pts[f] = vxt__malloc(t->ap, (size_t)J * K * 3 * sizeof(double));
        if (!c->pts[f]) return VXT_ERR_NOMEM;
        int as, ss, au, su;
        vxt__pairs_face_axis(F, 0, &as, &ss);
        vxt__pairs_face_axis(F, 1, &au, &su);
        for (uint32_t k = 0; k < K; k++)
            for (uint32_t j = 0; j < J; j++) {
                double *p = c->pts[f] + 3 * ((size_t)k * J + j);
                p[f / 2] = (f & 1) ? t->hi[f / 2] : t->lo[f / 2];
                p[as] = axis_node(t, as, ss > 0 ? j : cells[as] - j, cells[as]);
                p[au] = axis_node(t, au, su > 0 ? k : cells[au] - k, cells[au]);
            }
    }
    return VXT_OK;
}

/* Coincident nodes (the same corner or edge node seen from two faces) are a
 * segment of length 0: tau 0. */
static float segment_tau(const vxt_source *src, const double pa[3], const double pb[3]) {
    double d[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(len > 0)) return 0;
    for (int q = 0; q < 3; q++)
        d[q] /= len;
    double tau = vxt_source_integrate(src, pa, d, 0, len);
    return (float)(tau >= 0 ? tau : 0); /* a user callback's NaN or rounding below zero */
}

void vxt__pairs_bake_cell(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                          uint32_t k, float *out) {
    const pairs_ctx *c = ctx;
    const double *pa = c->pts[f] + 3 * ((size_t)k * t->faces[f].grid[0] + j);
    for (int g = f + 1; g < VXT_FACES; g++) {
        size_t n = (size_t)t->faces[g].grid[0] * t->faces[g].grid[1];
        float *o = out + t->lv[0].exit_off[f][g];
        for (size_t i = 0; i < n; i++)
            o[i] = segment_tau(src, pa, c->pts[g] + 3 * i);
    }
}

/* Light a step's source puts out toward either end, before the steps
 * between dim it: the emission's integral over the step dimmed by the step's
 * own tau, (1 - e^-dt) / dt, as for a constant density (1 as dt -> 0). */
static double step_emission(const vxt__lit_in *in, const double pa[3], const double d[3], double s0,
                            double s1, double dt) {
    double e = vxt_source_integrate(in->emission, pa, d, s0, s1) * in->emission_scale;
    return (e > 0 ? e : 0) * (dt > 1e-9 ? -expm1(-dt) / dt : 1 - 0.5 * dt);
}

/* S toward each end of segment pa -> pb (radiance.h): in `steps` equal
 * steps, each step's tau integrated exactly (as the table's value is) and
 * the light's transmittance at its midpoint; exact for a density and a
 * light constant in each step.  With emission, what it puts out reaching
 * each end too (o[2], o[3]), exact for a density constant in each step. */
static void line_radiance(const vxt_source *src, const double pa[3], const double pb[3],
                          const vxt__lit_in *in, float *o[4]) {
    double d[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int q = 0; q < 4; q++)
        if (o[q]) *o[q] = 0;
    if (!(len > 0)) return;
    for (int q = 0; q < 3; q++)
        d[q] /= len;
    int steps = in->steps;
    double dt[VXT__RADI_STEPS_MAX], w[VXT__RADI_STEPS_MAX], we[VXT__RADI_STEPS_MAX], tau = 0, sn = 0, sf = 0,
                                                                                     en = 0, ef = 0;
    for (int i = 0; i < steps; i++) {
        double s0 = len * i / steps, s1 = len * (i + 1) / steps, m = 0.5 * (s0 + s1), p[3];
        double v = vxt_source_integrate(src, pa, d, s0, s1);
        dt[i] = v > 0 ? v : 0;
        for (int q = 0; q < 3; q++)
            p[q] = pa[q] + m * d[q];
        w[i] = in->light_T(in->light, p) * -expm1(-dt[i]);
        we[i] = in->emission ? step_emission(in, pa, d, s0, s1, dt[i]) : 0;
        sn += w[i] * exp(-tau); /* toward pa: the steps before it dim it */
        en += we[i] * exp(-tau);
        tau += dt[i];
    }
    double after = 0;
    for (int i = steps - 1; i >= 0; i--) { /* toward pb: the steps after it */
        sf += w[i] * exp(-after);
        ef += we[i] * exp(-after);
        after += dt[i];
    }
    *o[0] = (float)(sn < 1 ? sn : 1);
    *o[1] = (float)(sf < 1 ? sf : 1);
    if (o[2]) *o[2] = (float)(en < 1e30 ? en : 1e30); /* the emis block's bound (emission.c) */
    if (o[3]) *o[3] = (float)(ef < 1e30 ? ef : 1e30);
}

void vxt__pairs_bake_radiance(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                              uint32_t k, const vxt__lit_in *in, float *const out[4]) {
    const pairs_ctx *c = ctx;
    const double *pa = c->pts[f] + 3 * ((size_t)k * t->faces[f].grid[0] + j);
    for (int g = f + 1; g < VXT_FACES; g++) {
        size_t n = (size_t)t->faces[g].grid[0] * t->faces[g].grid[1], off = t->lv[0].exit_off[f][g];
        for (size_t i = 0; i < n; i++) {
            float *o[4];
            for (int q = 0; q < 4; q++)
                o[q] = out[q] ? out[q] + off + i : NULL;
            line_radiance(src, pa, c->pts[g] + 3 * i, in, o);
        }
    }
}

/* The cumulative tau at the profile grid's fractions of segment pa -> pb:
 * each step integrated exactly (as the table's value is), so F is monotone. */
static void bake_line_profile(const vxt_source *src, const double pa[3], const double pb[3], double eps,
                              const vxt__profile *near, vxt__profile *out) {
    double d[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double F[VXT__PROFILE_GRID + 1] = {0};
    if (len > 0) {
        for (int q = 0; q < 3; q++)
            d[q] /= len;
        for (int i = 1; i <= VXT__PROFILE_GRID; i++) {
            double s0 = len * (i - 1) / VXT__PROFILE_GRID, s1 = len * i / VXT__PROFILE_GRID;
            double v = vxt_source_integrate(src, pa, d, s0, s1);
            F[i] = F[i - 1] + (v > 0 ? v : 0);
        }
    }
    vxt__profile_fit(F, eps, near, out);
}

void vxt__pairs_bake_profiles(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                              uint32_t k, double eps, const vxt__profile *left, vxt__profile *out) {
    const pairs_ctx *c = ctx;
    const double *pa = c->pts[f] + 3 * ((size_t)k * t->faces[f].grid[0] + j);
    for (int g = f + 1; g < VXT_FACES; g++) {
        size_t n = (size_t)t->faces[g].grid[0] * t->faces[g].grid[1];
        vxt__profile *o = out + t->lv[0].exit_off[f][g];
        for (size_t i = 0; i < n; i++)
            bake_line_profile(src, pa, c->pts[g] + 3 * i, eps,
                              left ? left + t->lv[0].exit_off[f][g] + i : NULL, &o[i]);
    }
}

/* Halve the node grids down to 2 cells on the longest axis. */
int vxt__pairs_default_levels(const vxt_texture *t) {
    uint32_t cells = 0;
    for (int f = 0; f < VXT_FACES; f++)
        for (int e = 0; e < 2; e++)
            if (t->faces[f].grid[e] - 1 > cells) cells = t->faces[f].grid[e] - 1;
    int count = 1;
    while (count < VXT__MAX_LEVELS && cells > 2) {
        cells = (cells + 1) / 2;
        count++;
    }
    return count;
}

/* 16, except within a budget: codec 5's predictors 11-16 predict over the
 * whole tile, so larger tiles code smaller (the demo cloud at 21 cells within
 * 0.002: 631 954 bytes in tiles of 16, 576 623 in 32) -- 32 there while a
 * chunk's decoded values stay within 32 MiB, twice of which a lazy reader's
 * default cache holds. */
uint32_t vxt__pairs_default_tile(const vxt_texture *t) {
    if (!(t->max_error > 0)) return 16;
    uint64_t per = 0; /* face 0's run, the longest: the nodes of every other face */
    for (int g = 1; g < VXT_FACES; g++)
        per += (uint64_t)t->faces[g].grid[0] * t->faces[g].grid[1];
    return per * 32 * 32 * sizeof(float) <= ((uint64_t)32 << 20) ? 32 : 16;
}

/* The level-0 nodes a lookup at e blends, with their weights. */
int vxt__pairs_taps(const vxt_texture *t, const vxt__entry *e, vxt__tap *out) {
    const vxt__level *L = &t->lv[0];
    int n = 0;
    vxt__axis ax[4];
    vxt__pairs_axes(t, L, e, ax);
    for (int b = 0; b < ax[1].n; b++)
        for (int a = 0; a < ax[0].n; a++)
            for (int y = 0; y < ax[3].n; y++)
                for (int x = 0; x < ax[2].n; x++) {
                    float w = ax[0].w[a] * ax[1].w[b] * ax[2].w[x] * ax[3].w[y];
                    if (w == 0) continue;
                    out[n++] = (vxt__tap){(uint32_t)(ax[0].i0 + (size_t)a),
                                          (uint32_t)(ax[1].i0 + (size_t)b),
                                          (uint32_t)(ax[2].i0 + (size_t)x),
                                          (uint32_t)(ax[3].i0 + (size_t)y),
                                          w,
                                          e->g};
                }
    return n;
}

double vxt__pairs_tap_value(const vxt_texture *t, const void *ctx, const vxt_source *src, int f,
                            const vxt__tap *tp) {
    const pairs_ctx *c = ctx;
    const double *pa = c->pts[f] + 3 * ((size_t)tp->k * t->faces[f].grid[0] + tp->j);
    const double *pb = c->pts[tp->g] + 3 * ((size_t)tp->b * t->faces[tp->g].grid[0] + tp->a);
    return segment_tau(src, pa, pb);
}

/* One pair table (f, g) of level P as a dense [kf][jf][kg][jg] array, or the
 * reverse: scatter it into level L's runs. */
static void pair_gather(const vxt__level *P, int f, int g, float *dst) {
    uint32_t Jf = P->grid[f][0], Kf = P->grid[f][1];
    size_t n = (size_t)P->grid[g][0] * P->grid[g][1];
    for (size_t c = 0; c < (size_t)Jf * Kf; c++)
        memcpy(dst + c * n, P->tab[f] + c * P->per_cell[f] + P->exit_off[f][g], n * sizeof(float));
}
static void pair_scatter(vxt__level *L, int f, int g, const float *src) {
    uint32_t Jf = L->grid[f][0], Kf = L->grid[f][1];
    size_t n = (size_t)L->grid[g][0] * L->grid[g][1];
    for (size_t c = 0; c < (size_t)Jf * Kf; c++)
        memcpy(L->tab[f] + c * L->per_cell[f] + L->exit_off[f][g], src + c * n, n * sizeof(float));
}

/* Four tent passes over the exit node (j, k) and the entry node (j, k) of
 * every pair table: the same prefilter as the direction tables (format-spec
 * 4.3), with the exit grid in place of the directions, except that a node on a
 * box edge is not averaged across it.  A line from an edge node is held by the
 * tables of both faces that meet there; averaged over each face's own
 * neighbours they disagreed (tau up to 0.2 apart at level 1 of the demo cloud,
 * a seam wherever a ray's end crosses the edge). */
static vxt_result build_pair(vxt_texture *t, int l, int f, int g, float *a, float *b) {
    const vxt__level *P = &t->lv[l - 1];
    vxt__level *L = &t->lv[l];
    vxt__axis_filter fl[4];
    memset(fl, 0, sizeof fl);
    const uint32_t n_in[4] = {P->grid[g][0], P->grid[g][1], P->grid[f][0], P->grid[f][1]};
    const uint32_t n_out[4] = {L->grid[g][0], L->grid[g][1], L->grid[f][0], L->grid[f][1]};
    vxt_result r = VXT_OK;
    for (int i = 0; i < 4 && r == VXT_OK; i++) {
        r = vxt__axis_filter_make(t->ap, n_in[i], n_out[i], 0, &fl[i]);
        if (r == VXT_OK) vxt__axis_filter_keep_ends(&fl[i]); /* edge lines alike in every table */
    }
    if (r == VXT_OK) {
        pair_gather(P, f, g, a);
        size_t ef = (size_t)n_in[2] * n_in[3];           /* entry nodes of the fine level */
        vxt__filter_pass(a, b, ef * n_in[1], 1, &fl[0]); /* exit j */
        vxt__filter_pass(b, a, ef, n_out[0], &fl[1]);    /* exit k */
        vxt__filter_pass(a, b, n_in[3], (size_t)n_out[0] * n_out[1], &fl[2]);      /* entry j */
        vxt__filter_pass(b, a, 1, (size_t)n_out[2] * n_out[0] * n_out[1], &fl[3]); /* entry k */
        pair_scatter(L, f, g, a);
    }
    for (int i = 0; i < 4; i++)
        vxt__axis_filter_free(t->ap, &fl[i]);
    return r;
}

vxt_result vxt__pairs_build_level(vxt_texture *t, int l, vxt_diag *diag) {
    const vxt__level *P = &t->lv[l - 1];
    size_t most = 0;
    for (int f = 0; f < VXT_FACES; f++)
        for (int g = f + 1; g < VXT_FACES; g++) {
            size_t n = (size_t)P->grid[f][0] * P->grid[f][1] * P->grid[g][0] * P->grid[g][1];
            if (n > most) most = n;
        }
    float *a = vxt__malloc(t->ap, most * sizeof(float)), *b = vxt__malloc(t->ap, most * sizeof(float));
    vxt_result r = a && b ? VXT_OK : VXT_ERR_NOMEM;
    for (int f = 0; f < VXT_FACES && r == VXT_OK; f++)
        for (int g = f + 1; g < VXT_FACES && r == VXT_OK; g++)
            r = build_pair(t, l, f, g, a, b);
    vxt__free(t->ap, a);
    vxt__free(t->ap, b);
    VXT__FAIL_IF(r != VXT_OK, diag, r, "out of memory building level %d", l);
    if (t->type == VXT_SAMPLE_F16) /* keep in memory what a reader decodes */
        for (int f = 0; f < VXT_FACES; f++) {
            vxt__level *L = &t->lv[l];
            size_t n = vxt__level_face_values(L, f);
            for (size_t i = 0; i < n; i++)
                L->tab[f][i] = vxt__f16_to_f32(vxt__f32_to_f16(L->tab[f][i]));
        }
    return VXT_OK;
}
