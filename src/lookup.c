/* The query hot path: interpolated lookups and world-space traces.  Nothing
 * here allocates or writes to the texture. */
#include "internal.h"

#include <math.h>

/* Split a fractional sample coordinate into a base index, a step to the next
 * sample (0 on a one-sample axis) and a weight, clamping to the table. */
static inline void axis_weights(double f, uint32_t n, size_t *i0, size_t *step, float *w) {
    if (n < 2 || !(f > 0)) { /* also NaN */
        *i0 = 0;
        *step = n < 2 ? 0 : 1;
        *w = 0;
        return;
    }
    double top = (double)(n - 1);
    if (f >= top) {
        *i0 = n - 2;
        *step = 1;
        *w = 1;
        return;
    }
    size_t i = (size_t)f;
    *i0 = i;
    *step = 1;
    *w = (float)(f - (double)i);
}

/* Catmull-Rom taps along one direction axis: four clamped indices and weights
 * (they sum to 1 and reproduce the samples at integer coordinates). */
static inline void cubic_weights(double f, uint32_t n, size_t idx[4], float w[4]) {
    double top = (double)(n - 1);
    if (!(f > 0)) f = 0; /* also NaN */
    if (f > top) f = top;
    size_t i = (size_t)f;
    if (i > n - 2) i = n - 2;
    float x = (float)(f - (double)i), x2 = x * x, x3 = x2 * x;
    w[0] = 0.5f * (-x3 + 2 * x2 - x);
    w[1] = 0.5f * (3 * x3 - 5 * x2 + 2);
    w[2] = 0.5f * (-3 * x3 + 4 * x2 + x);
    w[3] = 0.5f * (x3 - x2);
    idx[0] = i > 0 ? i - 1 : 0;
    idx[1] = i;
    idx[2] = i + 1;
    idx[3] = i + 2 < n ? i + 2 : n - 1;
}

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

static inline float lookup_tab(const vxt_texture *t, const vxt__level *L, int face, double u, double v,
                               double fa, double fb) {
    if (t->interp == VXT_INTERP_CUBIC) return lookup_cubic(L, t->pos_bias, face, u, v, fa, fb);
    return lookup_frac(L, t->pos_bias, face, u, v, fa, fb);
}

/* The same for a texture still streaming or read lazily: each of the four
 * spatial samples is looked up through its chunk.  Returns 0 if a chunk is not
 * in (streaming) or could not be fetched (lazy). */
static int lookup_checked(const vxt_texture *t, int l, int face, double u, double v, double fa0, double fb0,
                          float *out) {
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
    if (t->lazy) vxt__lazy_lock(t);
    for (int i = 0; i < 4 && ok; i++) {
        const float *p;
        if (t->lazy) {
            p = vxt__lazy_cell(t, l, face, sj[i], sk[i]);
            if (!p) {
                ok = 0;
                break;
            }
        } else {
            if (!atomic_load_explicit(&t->ready[vxt__chunk_of(t, l, face, sj[i], sk[i])],
                                      memory_order_acquire)) {
                ok = 0;
                break;
            }
            p = L->tab[face] + ((size_t)sk[i] * J + sj[i]) * L->na * L->nb;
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
    if (t->lazy) vxt__lazy_unlock(t);
    *out = cubic && sum < 0 ? 0 : sum;
    return ok;
}

static int checked_mode(const vxt_texture *t) {
    return vxt__incomplete(t);
}

/* tau at fractional level `lambda` (>= 0), from the finest level at or above it
 * whose samples are in.  Two levels are blended in transmittance, which is what
 * the prefilter averages.  *used gets the level that answered, or -1. */
static double answer(const vxt_texture *t, int face, double u, double v, double fa0, double fb0,
                     double lambda, double *used, unsigned *flags) {
    int top = t->level_count - 1;
    if (!(lambda > 0)) lambda = 0;
    if (lambda > top) lambda = top;
    int l0 = (int)lambda;
    double frac = lambda - l0;
    int checked = checked_mode(t);
    float v0 = 0, v1 = 0;
    int l = l0;
    if (!checked) {
        v0 = lookup_tab(t, &t->lv[l], face, u, v, fa0 * t->lv[l].dir_scale, fb0 * t->lv[l].dir_scale);
    } else {
        while (l <= top && !lookup_checked(t, l, face, u, v, fa0, fb0, &v0))
            l++;
        if (l > top) {
            *used = -1;
            *flags |= VXT_HIT_NODATA;
            return t->lazy ? NAN : 0;
        }
        if (l > l0) {
            *flags |= VXT_HIT_COARSER;
            frac = 0;
        }
    }
    *used = l;
    if (frac > 0 && l + 1 <= top) {
        int have = 1;
        if (!checked)
            v1 = lookup_tab(t, &t->lv[l + 1], face, u, v, fa0 * t->lv[l + 1].dir_scale,
                            fb0 * t->lv[l + 1].dir_scale);
        else
            have = lookup_checked(t, l + 1, face, u, v, fa0, fb0, &v1);
        if (have) {
            double T = (1 - frac) * exp(-(double)v0) + frac * exp(-(double)v1);
            *used = l + frac;
            return T > 0 ? -log(T) : (double)(v0 < v1 ? v0 : v1);
        }
    }
    return v0;
}

static float lookup_coords(const vxt_texture *t, int face, double u, double v, double fa, double fb) {
    if (!checked_mode(t)) return lookup_tab(t, &t->lv[0], face, u, v, fa, fb);
    double used;
    unsigned flags = 0;
    return (float)answer(t, face, u, v, fa, fb, 0, &used, &flags);
}

static int entry_at(const vxt_texture *t, const double p[3], const double dn[3], const double o[3],
                    const double d[3], int *face, double *uo, double *vo, double loc[3]);

float vxt_lookup_dir(const vxt_texture *t, int face, double u, double v, const double d[3]) {
    if (!t || face < 0 || face >= VXT_FACES) return NAN;
    double fa, fb;
    if (t->lines_once) { /* the line may be stored where it leaves */
        const vxt_face_info *F = &t->faces[face];
        double p[3], w[3], l = 0;
        for (int i = 0; i < 3; i++) {
            p[i] = F->origin[i] + u * F->S[i] + v * F->Up[i];
            w[i] = d[0] * F->S[i] + d[1] * F->Up[i] + (d[2] > 0 ? d[2] : 0) * F->N[i];
            l += w[i] * w[i];
        }
        l = sqrt(l);
        if (l > 0 && isfinite(l)) {
            for (int i = 0; i < 3; i++)
                w[i] /= l;
            if (vxt__line_reversed(t, w)) {
                p[face / 2] = F->origin[face / 2];
                double te = vxt__exit_distance(t->lo, t->hi, p, w), q[3], rn[3], loc[3];
                for (int i = 0; i < 3; i++) {
                    q[i] = p[i] + te * w[i];
                    rn[i] = -w[i];
                }
                int tf;
                double tu, tv;
                entry_at(t, q, rn, q, rn, &tf, &tu, &tv, loc);
                vxt_param_from_dir(t->param, t->lv[0].na, loc, &fa, &fb);
                return lookup_coords(t, tf, tu, tv, fa, fb);
            }
        }
    }
    vxt_param_from_dir(t->param, t->lv[0].na, d, &fa, &fb);
    return lookup_coords(t, face, u, v, fa, fb);
}

float vxt_lookup(const vxt_texture *t, int face, double u, double v, double alpha, double beta) {
    if (!t || face < 0 || face >= VXT_FACES) return NAN;
    double fa, fb;
    if (t->param == VXT_PARAM_PAPER && !t->lines_once) { /* the table's own coordinates: no trig */
        double s = (double)(t->lv[0].na - 1) / 3.14159265358979323846;
        fa = (alpha + 1.57079632679489661923) * s;
        fb = (beta + 1.57079632679489661923) * s;
        return lookup_coords(t, face, u, v, fa, fb);
    }
    /* the paper's angles as a direction: on a 3-sample paper grid alpha sits at
     * alpha / 90deg + 1, so that map does the trigonometry */
    double d[3];
    vxt_param_to_dir(VXT_PARAM_PAPER, 3, alpha / 1.57079632679489661923 + 1,
                     beta / 1.57079632679489661923 + 1, d);
    return vxt_lookup_dir(t, face, u, v, d);
}

static void xform_point(const double m[12], const double p[3], double o[3]) {
    for (int r = 0; r < 3; r++)
        o[r] = m[r * 4] * p[0] + m[r * 4 + 1] * p[1] + m[r * 4 + 2] * p[2] + m[r * 4 + 3];
}
static void xform_dir(const double m[12], const double p[3], double o[3]) {
    for (int r = 0; r < 3; r++)
        o[r] = m[r * 4] * p[0] + m[r * 4 + 1] * p[1] + m[r * 4 + 2] * p[2];
}

/* Face and face coordinates where unit direction dn enters the box at surface
 * point p: of the faces p lies on, the one the ray meets least obliquely (on
 * an edge the other face is nearly tangent).  Returns how many faces hold p. */
static int entry_at(const vxt_texture *t, const double p[3], const double dn[3], const double o[3],
                    const double d[3], int *face, double *uo, double *vo, double loc[3]) {
    int best = -1, on = 0;
    double best_cos = -1;
    for (int f = 0; f < VXT_FACES; f++) {
        int a = f / 2;
        double plane = (f & 1) ? t->hi[a] : t->lo[a];
        double tol = 1e-9 * (t->hi[a] - t->lo[a]);
        if (fabs(p[a] - plane) > tol) continue;
        double c = (f & 1) ? -dn[a] : dn[a];
        if (c <= 0) continue;
        on++;
        if (c > best_cos) {
            best_cos = c;
            best = f;
        }
    }
    if (best < 0) { /* rounding put the entry point off every face: take the slab axis */
        double bt = -INFINITY;
        for (int a = 0; a < 3; a++) {
            if (d[a] == 0) continue;
            double ta = ((d[a] > 0 ? t->lo[a] : t->hi[a]) - o[a]) / d[a];
            if (ta > bt) {
                bt = ta;
                best = 2 * a + (d[a] < 0);
            }
        }
        if (best < 0) best = 0;
    }
    const vxt_face_info *F = &t->faces[best];
    const double *Ti = F->Tinv;
    double u = Ti[0] * p[0] + Ti[1] * p[1] + Ti[2] * p[2] + Ti[3];
    double v = Ti[4] * p[0] + Ti[5] * p[1] + Ti[6] * p[2] + Ti[7];
    xform_dir(Ti, dn, loc);
    *uo = u < 0 ? 0 : u > F->extent[0] ? F->extent[0] : u;
    *vo = v < 0 ? 0 : v > F->extent[1] ? F->extent[1] : v;
    *face = best;
    return on;
}

/* The table coordinates of object-space line o + s d leaving the box at
 * s = t1: where it enters (already in e), or where its reverse enters when the
 * file stores that line at the other end. */
static void table_coords(const vxt_texture *t, const double o[3], const double d[3], const double dn[3],
                         double t1, vxt__entry *e) {
    if (!vxt__line_reversed(t, dn)) {
        e->tface = e->face;
        e->tu = e->u;
        e->tv = e->v;
        vxt_param_from_dir(t->param, t->lv[0].na, e->loc, &e->tfa, &e->tfb);
        return;
    }
    double q[3], rd[3], rn[3], loc[3];
    for (int i = 0; i < 3; i++) {
        q[i] = o[i] + t1 * d[i];
        rd[i] = -d[i];
        rn[i] = -dn[i];
    }
    entry_at(t, q, rn, q, rd, &e->tface, &e->tu, &e->tv, loc);
    vxt_param_from_dir(t->param, t->lv[0].na, loc, &e->tfa, &e->tfb);
}

int vxt__ray_entry(const vxt_texture *t, const double origin[3], const double dir[3], vxt__entry *e) {
    double o[3], d[3];
    if (t->has_transform) {
        xform_point(t->w2o, origin, o);
        xform_dir(t->w2o, dir, d);
    } else {
        memcpy(o, origin, sizeof o);
        memcpy(d, dir, sizeof d);
    }
    double t0, t1;
    double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(dl > 0) || !isfinite(dl) || !vxt__clip_box(t->lo, t->hi, o, d, &t0, &t1) || !(t1 > t0) || !(t1 > 0))
        return 0;
    double p[3] = {o[0] + t0 * d[0], o[1] + t0 * d[1], o[2] + t0 * d[2]};
    double dn[3] = {d[0] / dl, d[1] / dl, d[2] / dl};
    e->faces_on = entry_at(t, p, dn, o, d, &e->face, &e->u, &e->v, e->loc);
    e->t0 = t0;
    e->t1 = t1;
    table_coords(t, o, d, dn, t1, e);
    return 1;
}

int vxt__lookup_taps(const vxt_texture *t, int face, double u, double v, double fa, double fb,
                     vxt__tap taps[64]) {
    const vxt__level *L = &t->lv[0];
    uint32_t J = L->grid[face][0], K = L->grid[face][1];
    size_t j0, js, k0, ks;
    float wu, wv;
    axis_weights(u * L->pos_scale[face][0] + t->pos_bias, J, &j0, &js, &wu);
    axis_weights(v * L->pos_scale[face][1] + t->pos_bias, K, &k0, &ks, &wv);
    size_t ia[4], ib[4];
    float wa[4], wb[4];
    int nd;
    if (t->interp == VXT_INTERP_CUBIC) {
        cubic_weights(fa, L->na, ia, wa);
        cubic_weights(fb, L->nb, ib, wb);
        nd = 4;
    } else {
        size_t a0, as, b0, bs;
        float x, y;
        axis_weights(fa, L->na, &a0, &as, &x);
        axis_weights(fb, L->nb, &b0, &bs, &y);
        ia[0] = a0, ia[1] = a0 + as, wa[0] = 1 - x, wa[1] = x;
        ib[0] = b0, ib[1] = b0 + bs, wb[0] = 1 - y, wb[1] = y;
        nd = 2;
    }
    uint32_t sj[4] = {(uint32_t)j0, (uint32_t)(j0 + js), (uint32_t)j0, (uint32_t)(j0 + js)};
    uint32_t sk[4] = {(uint32_t)k0, (uint32_t)k0, (uint32_t)(k0 + ks), (uint32_t)(k0 + ks)};
    float wc[4] = {(1 - wu) * (1 - wv), wu * (1 - wv), (1 - wu) * wv, wu * wv};
    int n = 0;
    for (int c = 0; c < 4; c++)
        for (int y = 0; y < nd; y++)
            for (int x = 0; x < nd; x++) {
                taps[n].j = sj[c];
                taps[n].k = sk[c];
                taps[n].a = (uint32_t)ia[x];
                taps[n].b = (uint32_t)ib[y];
                taps[n].w = wc[c] * wb[y] * wa[x];
                n++;
            }
    return n;
}

/* What level a trace asks for: a fixed one, or a ray cone's footprint. */
typedef struct level_req {
    double level;         /* used when width and spread are both 0 */
    double width, spread; /* the cone, world units */
} level_req;

/* The level that resolves a cone of object-space width w_obj at the entry
 * point of face `face`, met at incidence cosine `cosi`: the coarsest level
 * whose prefilter support (two of its sample steps, 2^(l+1) level-0 steps)
 * still fits in the footprint, spatially (the cone's width stretched by the
 * incidence, at most 4x) and in direction (the cone's angle against level 0's
 * direction step) -- the coarser of the two. */
static double footprint_level(const vxt_texture *t, int face, double w_obj, double spread, double cosi) {
    const vxt__level *L = &t->lv[0];
    double ps0 = L->pos_scale[face][0], ps1 = L->pos_scale[face][1];
    double density = ps0 > 0 && ps1 > 0 ? sqrt(ps0 * ps1) : (ps0 > ps1 ? ps0 : ps1);
    double wf = w_obj / (cosi > 0.25 ? cosi : 0.25);
    double ls = wf * density > 0 ? log2(wf * density) - 1 : 0;
    /* hemi-oct steps are about 1 / (n-1) rad near the normal and pi / (n-1) at
     * the horizon: 1.5 / (n - 1) is the middle */
    double step = 1.5 / (double)(L->na > 1 ? L->na - 1 : 1);
    double ld = spread > 0 ? log2(spread / step) - 1 : 0;
    double l = ls > ld ? ls : ld;
    return l > 0 ? l : 0;
}

/* The trace without the extras only a vxt_hit needs (angles, exp). */
static double trace_core(const vxt_texture *t, const double origin[3], const double dir[3], vxt_hit *hit,
                         const level_req *req) {
    vxt_hit h;
    if (hit) {
        memset(&h, 0, sizeof h);
        h.face = -1;
        h.transmittance = 1;
    }
    vxt__entry e;
    if (!vxt__ray_entry(t, origin, dir, &e)) {
        if (hit) {
            h.flags = VXT_HIT_MISS;
            *hit = h;
        }
        return 0;
    }
    /* best, u, v: where the ray enters (reported, and what its footprint
     * meets); tface, tu, tv, fa, fb: the table that holds its line */
    int best = e.face, on = e.faces_on, tface = e.tface;
    double u = e.u, v = e.v, tu = e.tu, tv = e.tv, fa = e.tfa, fb = e.tfb, t0 = e.t0, t1 = e.t1;
    const double *loc = e.loc;
    double chord, used = 0;
    unsigned flags = 0;
    if (!req && !checked_mode(t)) {
        chord = lookup_tab(t, &t->lv[0], tface, tu, tv, fa, fb);
    } else {
        double lambda = 0;
        if (req && (req->width > 0 || req->spread > 0)) {
            double dist = (t0 > 0 ? t0 : 0) * sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
            double w = (req->width > 0 ? req->width : 0) + (req->spread > 0 ? req->spread : 0) * dist;
            lambda = footprint_level(t, best, w * t->w2o_scale, req->spread, loc[2]);
        } else if (req) {
            lambda = req->level;
        }
        chord = answer(t, tface, tu, tv, fa, fb, lambda, &used, &flags);
    }
    double tau = t0 < 0 ? chord * (t1 / (t1 - t0)) : chord; /* the share ahead of the origin */
    if (hit) {
        h.flags = (t0 < 0 ? VXT_HIT_INSIDE : 0u) | (on > 1 ? VXT_HIT_EDGE : 0u) | flags;
        h.level = used;
        h.t_in = t0 > 0 ? t0 : 0;
        h.t_out = t1;
        h.face = best;
        h.u = u;
        h.v = v;
        h.alpha = atan2(loc[0], loc[2] > 0 ? loc[2] : 0);
        h.beta = atan2(loc[1], loc[2] > 0 ? loc[2] : 0);
        h.tau_chord = chord;
        h.tau = tau;
        h.transmittance = exp(-tau);
        *hit = h;
    }
    return tau;
}

double vxt_trace(const vxt_texture *t, const double origin[3], const double dir[3], vxt_hit *hit) {
    return trace_core(t, origin, dir, hit, NULL);
}

double vxt_trace_footprint(const vxt_texture *t, const double origin[3], const double dir[3], double width,
                           double spread, vxt_hit *hit) {
    level_req q = {0, isfinite(width) ? width : 0, isfinite(spread) ? spread : 0};
    return trace_core(t, origin, dir, hit, &q);
}

double vxt_trace_level(const vxt_texture *t, const double origin[3], const double dir[3], double level,
                       vxt_hit *hit) {
    level_req q = {isfinite(level) ? level : 0, 0, 0};
    return trace_core(t, origin, dir, hit, &q);
}

void vxt_trace_batch(const vxt_texture *t, size_t n, const double *origins, const double *dirs, double *tau,
                     double *transmittance) {
    for (size_t i = 0; i < n; i++) {
        double v = trace_core(t, origins + 3 * i, dirs + 3 * i, NULL, NULL);
        tau[i] = v;
        if (transmittance) transmittance[i] = exp(-v);
    }
}
