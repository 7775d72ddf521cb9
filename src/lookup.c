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

static float lookup_frac(const vxt_texture *t, int face, double u, double v, double fa, double fb) {
    const vxt_face_info *F = &t->faces[face];
    uint32_t J = F->grid[0], K = F->grid[1];
    double fu = u * t->pos_scale[face][0] + t->pos_bias, fv = v * t->pos_scale[face][1] + t->pos_bias;
    size_t j0, js, k0, ks, a0, as, b0, bs;
    float wu, wv, wa, wb;
    axis_weights(fu, J, &j0, &js, &wu);
    axis_weights(fv, K, &k0, &ks, &wv);
    axis_weights(fa, t->na, &a0, &as, &wa);
    axis_weights(fb, t->nb, &b0, &bs, &wb);
    size_t cell_stride = (size_t)t->na * t->nb;
    size_t row_stride = (size_t)J * cell_stride;
    const float *base = t->tab[face] + k0 * row_stride + j0 * cell_stride + b0 * t->na + a0;
    const float *c[4] = {base, base + js * cell_stride, base + ks * row_stride,
                         base + ks * row_stride + js * cell_stride};
    float wc[4] = {(1 - wu) * (1 - wv), wu * (1 - wv), (1 - wu) * wv, wu * wv};
    size_t bo = bs * t->na;
    float sum = 0;
    for (int i = 0; i < 4; i++) {
        const float *p = c[i];
        float lo = p[0] + wa * (p[as] - p[0]);
        float hi = p[bo] + wa * (p[bo + as] - p[bo]);
        sum += wc[i] * (lo + wb * (hi - lo));
    }
    return sum;
}

float vxt_lookup_dir(const vxt_texture *t, int face, double u, double v, const double d[3]) {
    if (!t || face < 0 || face >= VXT_FACES) return NAN;
    double fa, fb;
    vxt_param_from_dir(t->param, t->na, d, &fa, &fb);
    return lookup_frac(t, face, u, v, fa, fb);
}

float vxt_lookup(const vxt_texture *t, int face, double u, double v, double alpha, double beta) {
    if (!t || face < 0 || face >= VXT_FACES) return NAN;
    double fa, fb;
    if (t->param == VXT_PARAM_PAPER) { /* the table's own coordinates: no trig */
        double s = (double)(t->na - 1) / 3.14159265358979323846;
        fa = (alpha + 1.57079632679489661923) * s;
        fb = (beta + 1.57079632679489661923) * s;
        return lookup_frac(t, face, u, v, fa, fb);
    }
    /* the paper's angles as a direction: on a 3-sample paper grid alpha sits at
     * alpha / 90deg + 1, so that map does the trigonometry */
    double d[3];
    vxt_param_to_dir(VXT_PARAM_PAPER, 3, alpha / 1.57079632679489661923 + 1,
                     beta / 1.57079632679489661923 + 1, d);
    vxt_param_from_dir(t->param, t->na, d, &fa, &fb);
    return lookup_frac(t, face, u, v, fa, fb);
}

static void xform_point(const double m[12], const double p[3], double o[3]) {
    for (int r = 0; r < 3; r++)
        o[r] = m[r * 4] * p[0] + m[r * 4 + 1] * p[1] + m[r * 4 + 2] * p[2] + m[r * 4 + 3];
}
static void xform_dir(const double m[12], const double p[3], double o[3]) {
    for (int r = 0; r < 3; r++)
        o[r] = m[r * 4] * p[0] + m[r * 4 + 1] * p[1] + m[r * 4 + 2] * p[2];
}

/* The trace without the extras only a vxt_hit needs (angles, exp). */
static double trace_core(const vxt_texture *t, const double origin[3], const double dir[3], vxt_hit *hit) {
    vxt_hit h;
    if (hit) {
        memset(&h, 0, sizeof h);
        h.face = -1;
        h.transmittance = 1;
    }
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
    if (!(dl > 0) || !isfinite(dl) || !vxt__clip_box(t->lo, t->hi, o, d, &t0, &t1) || !(t1 > t0) ||
        !(t1 > 0)) {
        if (hit) {
            h.flags = VXT_HIT_MISS;
            *hit = h;
        }
        return 0;
    }
    double p[3] = {o[0] + t0 * d[0], o[1] + t0 * d[1], o[2] + t0 * d[2]};
    double dn[3] = {d[0] / dl, d[1] / dl, d[2] / dl};
    /* The entry face: of the faces the entry point lies on, the one the ray
     * meets least obliquely (on an edge the other face is nearly tangent). */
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
    }
    const vxt_face_info *F = &t->faces[best];
    const double *Ti = F->Tinv;
    double u = Ti[0] * p[0] + Ti[1] * p[1] + Ti[2] * p[2] + Ti[3];
    double v = Ti[4] * p[0] + Ti[5] * p[1] + Ti[6] * p[2] + Ti[7];
    double loc[3];
    xform_dir(Ti, dn, loc);
    if (u < 0) u = 0;
    if (u > F->extent[0]) u = F->extent[0];
    if (v < 0) v = 0;
    if (v > F->extent[1]) v = F->extent[1];
    double fa, fb;
    vxt_param_from_dir(t->param, t->na, loc, &fa, &fb);
    double chord = lookup_frac(t, best, u, v, fa, fb);
    double tau = t0 < 0 ? chord * (t1 / (t1 - t0)) : chord; /* the share ahead of the origin */
    if (hit) {
        h.flags = (t0 < 0 ? VXT_HIT_INSIDE : 0u) | (on > 1 ? VXT_HIT_EDGE : 0u);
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
    return trace_core(t, origin, dir, hit);
}

void vxt_trace_batch(const vxt_texture *t, size_t n, const double *origins, const double *dirs, double *tau,
                     double *transmittance) {
    for (size_t i = 0; i < n; i++) {
        double v = trace_core(t, origins + 3 * i, dirs + 3 * i, NULL);
        tau[i] = v;
        if (transmittance) transmittance[i] = exp(-v);
    }
}
