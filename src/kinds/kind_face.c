/* The per-face table kinds (hemi-oct and the paper's angles): for every
 * spatial sample of a face, a table over the directions entering there.
 * Positions are bilinear; directions bilinear or Catmull-Rom. */
#include "face_weights.h"
#include "kind.h"
#include "prefilter.h"

#include <math.h>

static inline float dir_cubic(const float *cell, uint32_t na, const size_t ia[4], const size_t ib[4],
                              const float wa[4], const float wb[4]) {
    float sum = 0;
    for (int y = 0; y < 4; y++) {
        const float *row = cell + ib[y] * na;
        sum += wb[y] * (wa[0] * row[ia[0]] + wa[1] * row[ia[1]] + wa[2] * row[ia[2]] + wa[3] * row[ia[3]]);
    }
    return sum;
}

/* Bilinear over positions, Catmull-Rom over directions (64 samples); the cubic
 * can overshoot below zero near a sharp edge, so the result is clamped. */
static float lookup_cubic(const vxt__level *L, double pos_bias, int face, double u, double v, double fa,
                          double fb) {
    uint32_t J = L->grid[face][0], K = L->grid[face][1];
    double fu = u * L->pos_scale[face][0] + pos_bias, fv = v * L->pos_scale[face][1] + pos_bias;
    size_t j0, js, k0, ks, ia[4], ib[4];
    float wu, wv, wa[4], wb[4];
    axis_weights(fu, J, &j0, &js, &wu);
    axis_weights(fv, K, &k0, &ks, &wv);
    cubic_weights(fa, L->na, ia, wa);
    cubic_weights(fb, L->nb, ib, wb);
    size_t cell_stride = (size_t)L->na * L->nb, row_stride = (size_t)J * cell_stride;
    const float *base = L->tab[face] + k0 * row_stride + j0 * cell_stride;
    const float *c[4] = {base, base + js * cell_stride, base + ks * row_stride,
                         base + ks * row_stride + js * cell_stride};
    float wc[4] = {(1 - wu) * (1 - wv), wu * (1 - wv), (1 - wu) * wv, wu * wv};
    float sum = 0;
    for (int i = 0; i < 4; i++)
        sum += wc[i] * dir_cubic(c[i], L->na, ia, ib, wa, wb);
    return sum > 0 ? sum : 0;
}

/* Start fetching the rows a level-0 lookup at e reads: four spatial samples,
 * four direction rows each (two bilinear), four samples a row. */
static void prefetch(const vxt_texture *t, vxt__entry *e) {
    const vxt__level *L = &t->lv[0];
    int face = e->f;
    uint32_t J = L->grid[face][0], K = L->grid[face][1];
    size_t j0, js, k0, ks, ia[4], ib[4];
    float wu, wv, wa[4], wb[4];
    axis_weights(e->x[0] * L->pos_scale[face][0] + t->pos_bias, J, &j0, &js, &wu);
    axis_weights(e->x[1] * L->pos_scale[face][1] + t->pos_bias, K, &k0, &ks, &wv);
    cubic_weights(e->x[2], L->na, ia, wa);
    cubic_weights(e->x[3], L->nb, ib, wb);
    size_t cell_stride = (size_t)L->na * L->nb, row_stride = (size_t)J * cell_stride;
    const float *base = L->tab[face] + k0 * row_stride + j0 * cell_stride;
    const float *c[4] = {base, base + js * cell_stride, base + ks * row_stride,
                         base + ks * row_stride + js * cell_stride};
    for (int i = 0; i < 4; i++)
        for (int y = 0; y < 4; y++) {
            __builtin_prefetch(c[i] + ib[y] * L->na + ia[0]);
            __builtin_prefetch(c[i] + ib[y] * L->na + ia[3]);
        }
}

/* The blend of one level's 16 samples around (u, v, fa, fb), fa and fb in that
 * level's own direction units.  The complete-texture hot path. */
static float lookup_frac(const vxt__level *L, double pos_bias, int face, double u, double v, double fa,
                         double fb) {
    uint32_t J = L->grid[face][0], K = L->grid[face][1];
    double fu = u * L->pos_scale[face][0] + pos_bias, fv = v * L->pos_scale[face][1] + pos_bias;
    size_t j0, js, k0, ks, a0, as, b0, bs;
    float wu, wv, wa, wb;
    axis_weights(fu, J, &j0, &js, &wu);
    axis_weights(fv, K, &k0, &ks, &wv);
    axis_weights(fa, L->na, &a0, &as, &wa);
    axis_weights(fb, L->nb, &b0, &bs, &wb);
    size_t cell_stride = (size_t)L->na * L->nb;
    size_t row_stride = (size_t)J * cell_stride;
    const float *base = L->tab[face] + k0 * row_stride + j0 * cell_stride + b0 * L->na + a0;
    const float *c[4] = {base, base + js * cell_stride, base + ks * row_stride,
                         base + ks * row_stride + js * cell_stride};
    float wc[4] = {(1 - wu) * (1 - wv), wu * (1 - wv), (1 - wu) * wv, wu * wv};
    size_t bo = bs * L->na;
    float sum = 0;
    for (int i = 0; i < 4; i++) {
        const float *p = c[i];
        float lo = p[0] + wa * (p[as] - p[0]);
        float hi = p[bo] + wa * (p[bo + as] - p[bo]);
        sum += wc[i] * (lo + wb * (hi - lo));
    }
    return sum;
}

/* Level 0's direction coordinates to level l's: dir_scale is exactly 1 at level 0. */
static float lookup_tab(const vxt_texture *t, int l, const vxt__entry *e) {
    const vxt__level *L = &t->lv[l];
    double fa = e->x[2] * L->dir_scale, fb = e->x[3] * L->dir_scale;
    if (t->interp == VXT_INTERP_CUBIC) return lookup_cubic(L, t->pos_bias, e->f, e->x[0], e->x[1], fa, fb);
    return lookup_frac(L, t->pos_bias, e->f, e->x[0], e->x[1], fa, fb);
}

/* The same through the cell accessor, for a texture still streaming or read
 * lazily.  Returns 0 if a chunk is not in (streaming) or could not be fetched
 * (lazy). */
static int lookup_checked(const vxt_texture *t, int l, const vxt__entry *e, float *out) {
    int face = e->f;
    double u = e->x[0], v = e->x[1], fa0 = e->x[2], fb0 = e->x[3];
    const vxt__level *L = &t->lv[l];
    uint32_t J = L->grid[face][0], K = L->grid[face][1];
    double fu = u * L->pos_scale[face][0] + t->pos_bias, fv = v * L->pos_scale[face][1] + t->pos_bias;
    size_t j0, js, k0, ks, a0, as, b0, bs;
    float wu, wv, wa, wb;
    axis_weights(fu, J, &j0, &js, &wu);
    axis_weights(fv, K, &k0, &ks, &wv);
    axis_weights(fa0 * L->dir_scale, L->na, &a0, &as, &wa);
    axis_weights(fb0 * L->dir_scale, L->nb, &b0, &bs, &wb);
    int cubic = t->interp == VXT_INTERP_CUBIC;
    size_t ia[4] = {0, 0, 0, 0}, ib[4] = {0, 0, 0, 0};
    float ca[4] = {0, 0, 0, 0}, cb[4] = {0, 0, 0, 0};
    if (cubic) {
        cubic_weights(fa0 * L->dir_scale, L->na, ia, ca);
        cubic_weights(fb0 * L->dir_scale, L->nb, ib, cb);
    }
    uint32_t sj[4] = {(uint32_t)j0, (uint32_t)(j0 + js), (uint32_t)j0, (uint32_t)(j0 + js)};
    uint32_t sk[4] = {(uint32_t)k0, (uint32_t)k0, (uint32_t)(k0 + ks), (uint32_t)(k0 + ks)};
    float wc[4] = {(1 - wu) * (1 - wv), wu * (1 - wv), (1 - wu) * wv, wu * wv};
    size_t off = b0 * L->na + a0, bo = bs * L->na;
    float sum = 0;
    int ok = 1;
    vxt__cells_lock(t);
    for (int i = 0; i < 4 && ok; i++) {
        const float *p = vxt__cell(t, l, face, sj[i], sk[i]);
        if (!p) {
            ok = 0;
            break;
        }
        if (cubic) {
            sum += wc[i] * dir_cubic(p, L->na, ia, ib, ca, cb);
            continue;
        }
        p += off;
        float lo = p[0] + wa * (p[as] - p[0]);
        float hi = p[bo] + wa * (p[bo + as] - p[bo]);
        sum += wc[i] * (lo + wb * (hi - lo));
    }
    vxt__cells_unlock(t);
    *out = cubic && sum < 0 ? 0 : sum;
    return ok;
}

/* The table coordinates of object-space line o + s d leaving the box at
 * s = t1: where it enters (already in e), or where its reverse enters when the
 * file stores that line at the other end. */
/* The cosine at which o + s d (unit dn) leaves the box at s = t1: of the faces
 * the exit point lies on, the least oblique, as vxt__entry_at picks for the
 * reversed ray (a cheap test before the oblique-exit rule needs the exit end). */
static double exit_cosine(const vxt_texture *t, const double q[3], const double dn[3]) {
    double best = -1; /* -1: rounding put q on no face (vxt__entry_at then takes the slab) */
    for (int a = 0; a < 3; a++) {
        double plane = dn[a] > 0 ? t->hi[a] : t->lo[a], c = fabs(dn[a]);
        if (dn[a] != 0 && fabs(q[a] - plane) <= 1e-9 * (t->hi[a] - t->lo[a]) && c > best) best = c;
    }
    return best;
}

/* The table coordinates of object-space line o + s d leaving the box at
 * s = t1: where it enters (already in e), or where its reverse enters when the
 * file stores that line at the other end, or when it leaves within
 * VXT__OBLIQUE_EXIT of its exit face's plane, more obliquely than it entered
 * (there its direction is far from the table's tangent border, where the
 * direction step spans the most of a long chord's far end). */
static void table_coords(const vxt_texture *t, const double o[3], const double d[3], const double dn[3],
                         double t0, double t1, vxt__entry *e) {
    (void)t0;
    e->g = -1;
    double q[3], rd[3], rn[3], loc[3];
    for (int i = 0; i < 3; i++)
        q[i] = o[i] + t1 * d[i];
    int reversed = vxt__line_reversed(t, dn);
    if (!reversed && t->oblique_exits) {
        double c = exit_cosine(t, q, dn);
        if (c < 0) { /* the slab fallback's face decides, as the rule reads it */
            int f;
            double u, v;
            for (int i = 0; i < 3; i++)
                rd[i] = -d[i], rn[i] = -dn[i];
            vxt__entry_at(t, q, rn, q, rd, &f, &u, &v, loc);
            c = loc[2];
        }
        reversed = c < VXT__OBLIQUE_EXIT && c < e->loc[2];
    }
    if (!reversed) {
        e->f = e->face;
        e->x[0] = e->u;
        e->x[1] = e->v;
        vxt_param_from_dir(t->param, t->lv[0].na, e->loc, &e->x[2], &e->x[3]);
        return;
    }
    for (int i = 0; i < 3; i++) {
        rd[i] = -d[i];
        rn[i] = -dn[i];
    }
    vxt__entry_hint(t, e->exit_face, q, rn, q, rd, &e->f, &e->x[0], &e->x[1], loc);
    vxt_param_from_dir(t->param, t->lv[0].na, loc, &e->x[2], &e->x[3]);
}

static void layout_level(vxt_texture *t, int l) {
    vxt__level *L = &t->lv[l];
    for (int f = 0; f < VXT_FACES; f++) {
        L->per_cell[f] = (size_t)L->na * L->nb;
        L->runs[f].count = 1;
        L->runs[f].b[0].off = 0;
        L->runs[f].b[0].w = L->na;
        L->runs[f].b[0].h = L->nb;
    }
}

/* hemi-oct steps are about 1 / (n-1) rad near the normal and pi / (n-1) at
 * the horizon: 1.5 / (n - 1) is the middle */
static double dir_step(const vxt_texture *t) {
    return 1.5 / (double)(t->lv[0].na > 1 ? t->lv[0].na - 1 : 1);
}

/* Four tent passes over a, b, j, k (format-spec 4.3). */
static vxt_result build_level(vxt_texture *t, int l, vxt_diag *diag) {
    const vxt__level *P = &t->lv[l - 1];
    vxt__level *L = &t->lv[l];
    int centres = t->layout == VXT_LAYOUT_CENTRES;
    vxt_result r = VXT_OK;
    for (int f = 0; f < VXT_FACES && r == VXT_OK; f++) {
        uint32_t J = P->grid[f][0], K = P->grid[f][1], Jc = L->grid[f][0], Kc = L->grid[f][1];
        vxt__axis_filter fa, fb, fj, fk;
        memset(&fa, 0, sizeof fa);
        fb = fj = fk = fa;
        size_t n1 = (size_t)K * J * P->nb * L->na, n2 = (size_t)K * J * L->nb * L->na,
               n3 = (size_t)K * Jc * L->nb * L->na;
        float *t1 = vxt__malloc(t->ap, n1 * sizeof(float)), *t2 = vxt__malloc(t->ap, n2 * sizeof(float)),
              *t3 = vxt__malloc(t->ap, n3 * sizeof(float));
        if (!t1 || !t2 || !t3 || vxt__axis_filter_make(t->ap, P->na, L->na, 0, &fa) != VXT_OK ||
            vxt__axis_filter_make(t->ap, P->nb, L->nb, 0, &fb) != VXT_OK ||
            vxt__axis_filter_make(t->ap, J, Jc, centres, &fj) != VXT_OK ||
            vxt__axis_filter_make(t->ap, K, Kc, centres, &fk) != VXT_OK) {
            r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory building level %d", l);
        } else {
            size_t per_in = (size_t)L->nb * L->na;
            vxt__filter_pass(P->tab[f], t1, (size_t)K * J * P->nb, 1, &fa); /* a */
            vxt__filter_pass(t1, t2, (size_t)K * J, L->na, &fb);            /* b */
            vxt__filter_pass(t2, t3, K, per_in, &fj);                       /* j */
            vxt__filter_pass(t3, L->tab[f], 1, (size_t)Jc * per_in, &fk);   /* k */
            if (t->type == VXT_SAMPLE_F16) { /* keep in memory what a reader decodes */
                size_t n = vxt__level_face_values(L, f);
                for (size_t i = 0; i < n; i++)
                    L->tab[f][i] = vxt__f16_to_f32(vxt__f32_to_f16(L->tab[f][i]));
            }
        }
        vxt__free(t->ap, t1);
        vxt__free(t->ap, t2);
        vxt__free(t->ap, t3);
        vxt__axis_filter_free(t->ap, &fa);
        vxt__axis_filter_free(t->ap, &fb);
        vxt__axis_filter_free(t->ap, &fj);
        vxt__axis_filter_free(t->ap, &fk);
    }
    return r;
}

static int dir_entry(const vxt_texture *t, int face, double u, double v, const double d[3], vxt__entry *e) {
    double fa, fb;
    if (t->lines_once) { /* the line may be stored where it leaves */
        const vxt_face_info *F = &t->faces[face];
        double p[3], w[3];
        if (vxt__face_line(t, face, u, v, d, p, w) && vxt__line_reversed(t, w)) {
            p[face / 2] = F->origin[face / 2];
            double te = vxt__exit_distance(t->lo, t->hi, p, w), q[3], rn[3], loc[3];
            for (int i = 0; i < 3; i++) {
                q[i] = p[i] + te * w[i];
                rn[i] = -w[i];
            }
            int tf;
            double tu, tv;
            vxt__entry_at(t, q, rn, q, rn, &tf, &tu, &tv, loc);
            vxt_param_from_dir(t->param, t->lv[0].na, loc, &fa, &fb);
            vxt__face_entry(tf, tu, tv, fa, fb, e);
            return 1;
        }
    }
    vxt_param_from_dir(t->param, t->lv[0].na, d, &fa, &fb);
    vxt__face_entry(face, u, v, fa, fb, e);
    return 1;
}

const vxt__kind vxt__kind_face = {
    .name = "direction",
    .format_minor = 1,
    .oblique_exits = 1,
    .budget_codec = VXT__CODEC_QUADTREE,
    .layout_level = layout_level,
    .dir_entry = dir_entry,
    .coords = table_coords,
    .lookup = lookup_tab,
    .lookup_checked = lookup_checked,
    .prefetch = prefetch,
    .dir_step = dir_step,
    .bake_begin = vxt__face_bake_begin,
    .bake_cell = vxt__face_bake_cell,
    .bake_end = vxt__face_bake_end,
    .taps = vxt__face_taps,
    .tap_value = vxt__face_tap_value,
    .default_levels = vxt__face_default_levels,
    .default_tile = vxt__face_default_tile,
    .build_level = build_level,
    .rules = &vxt__face_rules,
};
