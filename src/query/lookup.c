/* The query hot path: interpolated lookups and world-space traces (batches:
 * batch.c).  Nothing here allocates or writes to the texture. */
#include "kind.h"
#include "light.h"
#include "radiance.h"
#include "sketch.h"
#include "store.h"

#include <math.h>

/* tau at fractional level `lambda` (>= 0), from the finest level at or above it
 * whose samples are in.  Two levels are blended in transmittance, which is what
 * the prefilter averages.  *used gets the level that answered, or -1. */
static double answer(const vxt_texture *t, const vxt__entry *e, double lambda, double *used,
                     unsigned *flags) {
    const vxt__kind *K = vxt__kind_of(t);
    int top = t->level_count - 1;
    if (!(lambda > 0)) lambda = 0;
    if (lambda > top) lambda = top;
    int l0 = (int)lambda;
    double frac = lambda - l0;
    int checked = vxt__incomplete(t);
    float v0 = 0, v1 = 0;
    int l = l0;
    if (!checked) {
        v0 = K->lookup(t, l, e);
    } else {
        while (l <= top && !K->lookup_checked(t, l, e, &v0))
            l++;
        if (l > top) {
            *used = -1;
            *flags |= VXT_HIT_NODATA;
            return vxt__lazy_of(t) ? NAN : 0;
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
            v1 = K->lookup(t, l + 1, e);
        else
            have = K->lookup_checked(t, l + 1, e, &v1);
        if (have) {
            double T = (1 - frac) * exp(-(double)v0) + frac * exp(-(double)v1);
            *used = l + frac;
            return T > 0 ? -log(T) : (double)(v0 < v1 ? v0 : v1);
        }
    }
    return v0;
}

/* Level 0 at table coordinates e (any kind, any storage). */
static float answer0(const vxt_texture *t, const vxt__entry *e) {
    if (!vxt__incomplete(t)) return vxt__kind_of(t)->lookup(t, 0, e);
    double used;
    unsigned flags = 0;
    return (float)answer(t, e, 0, &used, &flags);
}

static float lookup_coords(const vxt_texture *t, int face, double u, double v, double fa, double fb) {
    vxt__entry e;
    vxt__face_entry(face, u, v, fa, fb, &e);
    return answer0(t, &e);
}

float vxt_lookup_dir(const vxt_texture *t, int face, double u, double v, const double d[3]) {
    if (!t || face < 0 || face >= VXT_FACES) return NAN;
    vxt__entry e;
    if (!vxt__kind_of(t)->dir_entry(t, face, u, v, d, &e)) return NAN;
    return answer0(t, &e);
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

/* A world ray in object space. */
static void to_object(const vxt_texture *t, const double origin[3], const double dir[3], double o[3],
                      double d[3]) {
    if (t->has_transform) {
        xform_point(t->w2o, origin, o);
        xform_dir(t->w2o, dir, d);
    } else {
        memcpy(o, origin, 3 * sizeof *o);
        memcpy(d, dir, 3 * sizeof *d);
    }
}

int vxt__light_shadow(const vxt_texture *t, const double origin[3], const double dir[3], double seg_end,
                      double *tau) {
    const vxt__light *L = t->light;
    double o[3], d[3];
    to_object(t, origin, dir, o, d);
    double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(dl > 0) ||
        !((d[0] * L->dir[0] + d[1] * L->dir[1] + d[2] * L->dir[2]) / dl >= 1 - VXT__LIGHT_PARALLEL))
        return 0;
    for (int k = 0; k < 3; k++) /* strictly inside: on a face the whole chord is the tables' */
        if (!(o[k] > t->lo[k] && o[k] < t->hi[k])) return 0;
    double dn[3] = {d[0] / dl, d[1] / dl, d[2] / dl};
    if (seg_end < INFINITY && vxt__exit_distance(t->lo, t->hi, o, dn) > seg_end * dl) return 0;
    *tau = vxt__light_tau(L, o);
    return 1;
}

void vxt__object_dir(const vxt_texture *t, const double dir[3], double dn[3]) {
    double d[3];
    if (t->has_transform)
        xform_dir(t->w2o, dir, d);
    else
        memcpy(d, dir, sizeof d);
    double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; k++)
        dn[k] = d[k] / dl;
}

int vxt__ray_entry(const vxt_texture *t, const double origin[3], const double dir[3], vxt__entry *e) {
    double o[3], d[3];
    to_object(t, origin, dir, o, d);
    double t0, t1;
    int in;
    double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    /* a ray that is not finite misses: a NaN origin would otherwise clip as if
     * on the box (comparisons with NaN are false) and answer some line's tau */
    if (!(dl > 0) || !isfinite(dl) || !isfinite(o[0] + o[1] + o[2]) ||
        !vxt__clip_box_axes(t->lo, t->hi, o, d, &t0, &t1, &in, &e->exit_face) || !(t1 > t0) || !(t1 > 0))
        return 0;
    double p[3] = {o[0] + t0 * d[0], o[1] + t0 * d[1], o[2] + t0 * d[2]};
    double dn[3] = {d[0] / dl, d[1] / dl, d[2] / dl};
    e->faces_on = vxt__entry_hint(t, in, p, dn, o, d, &e->face, &e->u, &e->v, e->loc);
    memcpy(e->dn, dn, sizeof dn);
    memcpy(e->p0, p, sizeof p);
    e->len = (t1 - t0) * dl;
    e->t0 = t0;
    e->t1 = t1;
    e->have_axes = 0;
    vxt__kind_of(t)->coords(t, o, d, dn, t0, t1, e);
    return 1;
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
    double step = vxt__kind_of(t)->dir_step(t);
    double ld = spread > 0 && step > 0 ? log2(spread / step) - 1 : 0;
    double l = ls > ld ? ls : ld;
    return l > 0 ? l : 0;
}

double vxt__chord_part(const vxt_texture *t, const vxt__entry *e, double chord, double fa, double fb,
                       unsigned *flags) {
    if (fa <= 0 && fb >= 1) return chord;
    const vxt__kind *K = vxt__kind_of(t);
    float p;
    if (K->partial && K->partial(t, e, chord, fa, fb, &p)) {
        *flags |= VXT_HIT_PROFILE;
        return p;
    }
    if (t->sketch) {
        *flags |= VXT_HIT_SKETCH;
        return chord * vxt__sketch_share(t->sketch, e->p0, e->dn, e->len, fa, fb);
    }
    *flags |= VXT_HIT_ESTIMATE;
    return chord * (fb - fa);
}

void vxt__chord_span(const vxt__entry *e, double seg_end, double *fa, double *fb) {
    double t0 = e->t0, t1 = e->t1;
    if (t0 >= 0 && t1 <= seg_end && t1 - t0 < INFINITY) { /* the whole chord: what the divisions give */
        *fa = 0;
        *fb = 1;
        return;
    }
    double s0 = t0 > 0 ? t0 : 0, s1 = t1 < seg_end ? t1 : seg_end;
    *fa = (s0 - t0) / (t1 - t0);
    *fb = (s1 - t0) / (t1 - t0);
}

/* The level a request asks for at e: fixed, or the footprint of its cone
 * where the ray enters and, for line tables, where it leaves (wider there). */
static double requested_level(const vxt_texture *t, const vxt__entry *e, const double dir[3],
                              const level_req *req) {
    if (!(req->width > 0 || req->spread > 0)) return req->level;
    double t0 = e->t0 > 0 ? e->t0 : 0, dlen = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    double spread = req->spread > 0 ? req->spread : 0;
    double w = (req->width > 0 ? req->width : 0) + spread * (t0 * dlen);
    double lambda = footprint_level(t, e->face, w * t->w2o_scale, req->spread, e->loc[2]);
    if (e->g >= 0) {
        int exit = e->face == e->f ? e->g : e->f;
        const double *N = t->faces[exit].N;
        double w1 = w + spread * (e->t1 - t0) * dlen;
        double l1 = footprint_level(t, exit, w1 * t->w2o_scale, 0,
                                    fabs(e->dn[0] * N[0] + e->dn[1] * N[1] + e->dn[2] * N[2]));
        if (l1 > lambda) lambda = l1;
    }
    return lambda;
}

/* The light scattered toward the origin of a ray that crosses the whole
 * chord from outside (radiance.h): the radiance tables' S toward the end it
 * enters by, times colour, albedo and the phase of its own direction (the
 * light travels along -l, the scattered light along -dn).  S is blended apart
 * from tau, so it is held to the bound every stored line keeps, S <= 1 - T
 * of the chord (the light's transmittance is at most 1). */
void vxt__chord_radiance(const vxt_texture *t, const vxt__entry *e, double chord, const float *pre,
                         double rgb[3]) {
    const vxt__radiance *R = t->rad;
    const double *l = t->light->dir, *dn = e->dn;
    double S = pre ? pre[0] : vxt__kind_of(t)->radiance(t, e, e->face == e->f), cap = -expm1(-chord);
    S = S < cap ? S : cap;
    double ph = vxt_phase_hg(R->g, l[0] * dn[0] + l[1] * dn[1] + l[2] * dn[2]);
    /* the emission's light needs no light or phase: added as blended (>= 0) */
    double X = pre ? pre[1] : R->e[0][0] ? vxt__kind_of(t)->emission(t, e, e->face == e->f) : 0;
    for (int c = 0; c < 3; c++)
        rgb[c] = R->color[c] * R->albedo[c] * ph * S + R->e_color[c] * X;
}

static void put_hit(vxt_hit *hit, const vxt_hit *h) {
    vxt__put_sized(hit, h, sizeof *h, VXT__SIZE_1_0(vxt_hit, radiance));
}

/* Where a ray enters, as reported in its hit (a footprint's lookup may move
 * the entry the tables are read at), and the part of its chord it covers. */
typedef struct ray_at {
    int best, on; /* the entry face, how many faces the entry point is on */
    double u, v, t0, t1, fa, fb, seg_end;
    const double *loc;
} ray_at;

/* The chord's tau: resident complete tables at level 0 (a lit hit's radiance
 * toward the origin in the same pass, *rad, *have_rad set), else the level
 * asked through the accessor. */
static double chord_tau(const vxt_texture *t, vxt__entry *e, const double dir[3], int lit_hit,
                        const level_req *req, double *used, unsigned *flags, float *rad, int *have_rad) {
    const vxt__kind *K = vxt__kind_of(t);
    if (req || vxt__incomplete(t))
        return answer(t, e, req ? requested_level(t, e, dir, req) : 0, used, flags);
    if (lit_hit && K->prefetch_lit) { /* the radiance tables read with the chord's weights */
        K->prefetch_lit(t, e);
        *have_rad = 1;
        return K->lookup_lit(t, e, e->face == e->f, rad);
    }
    return K->lookup(t, 0, e);
}

static void fill_hit(const vxt_texture *t, const vxt__entry *e, const ray_at *at, double chord, double tau,
                     double used, unsigned flags, const float *rad, vxt_hit *h) {
    h->flags = (at->t0 < 0 ? VXT_HIT_INSIDE : 0u) | (at->on > 1 ? VXT_HIT_EDGE : 0u) | flags;
    h->level = used;
    h->t_in = at->t0 > 0 ? at->t0 : 0;
    h->t_out = at->t1 < at->seg_end ? at->t1 : at->seg_end;
    h->face = at->best;
    h->u = at->u;
    h->v = at->v;
    h->alpha = atan2(at->loc[0], at->loc[2] > 0 ? at->loc[2] : 0);
    h->beta = atan2(at->loc[1], at->loc[2] > 0 ? at->loc[2] : 0);
    h->tau_chord = chord;
    h->tau = tau;
    h->transmittance = exp(-tau);
    if (t->rad && at->t0 >= 0 && at->fa <= 0 && at->fb >= 1 && !(flags & VXT_HIT_NODATA)) {
        vxt__chord_radiance(t, e, chord, rad, h->radiance);
        h->flags |= VXT_HIT_RADIANCE;
    }
}

/* The trace without the extras only a vxt_hit needs (angles, exp).  The ray
 * runs from s = 0 to s = seg_end along dir (INFINITY: a ray; 1: a segment). */
static double trace_core(const vxt_texture *t, const double origin[3], const double dir[3], double seg_end,
                         vxt_hit *hit, const level_req *req) {
    double lt;
    /* a shadow ray answered before any table geometry: the chord only fills in a hit */
    if (t->light && !hit && vxt__light_shadow(t, origin, dir, seg_end, &lt)) return lt;
    vxt_hit h; /* filled only for a caller that asked (hit != NULL) */
    if (hit) {
        memset(&h, 0, sizeof h);
        h.face = -1;
        h.transmittance = 1;
    }
    vxt__entry e;
    if (!vxt__ray_entry(t, origin, dir, &e) || !(e.t0 < seg_end)) {
        if (hit) {
            h.flags = VXT_HIT_MISS;
            put_hit(hit, &h);
        }
        return 0;
    }
    /* where the ray enters (reported, and what its footprint meets); e.f, e.x:
     * the table that holds its line */
    ray_at at = {e.face, e.faces_on, e.u, e.v, e.t0, e.t1, 0, 0, seg_end, e.loc};
    vxt__chord_span(&e, seg_end, &at.fa, &at.fb);
    double used = 0, lit = 0;
    unsigned flags = 0;
    float rad[2] = {0, 0}; /* a lit hit's radiance and emission, when the chord's lookup gave them */
    int have_rad = 0;
    if (t->light && vxt__light_shadow(t, origin, dir, seg_end, &lit)) flags |= VXT_HIT_LIGHT;
    /* the profiles' loads overlap the chord's instead of following them */
    if ((at.fa > 0 || at.fb < 1) && vxt__kind_of(t)->prefetch_partial)
        vxt__kind_of(t)->prefetch_partial(t, &e);
    double chord = chord_tau(t, &e, dir, hit && t->rad, req, &used, &flags, rad, &have_rad);
    double tau = flags & VXT_HIT_LIGHT ? lit : vxt__chord_part(t, &e, chord, at.fa, at.fb, &flags);
    if (hit) {
        fill_hit(t, &e, &at, chord, tau, used, flags, have_rad ? rad : NULL, &h);
        put_hit(hit, &h);
    }
    return tau;
}

double vxt_trace(const vxt_texture *t, const double origin[3], const double dir[3], vxt_hit *hit) {
    return trace_core(t, origin, dir, INFINITY, hit, NULL);
}

double vxt_trace_footprint(const vxt_texture *t, const double origin[3], const double dir[3], double width,
                           double spread, vxt_hit *hit) {
    level_req q = {0, isfinite(width) ? width : 0, isfinite(spread) ? spread : 0};
    return trace_core(t, origin, dir, INFINITY, hit, &q);
}

double vxt_trace_level(const vxt_texture *t, const double origin[3], const double dir[3], double level,
                       vxt_hit *hit) {
    level_req q = {isfinite(level) ? level : 0, 0, 0};
    return trace_core(t, origin, dir, INFINITY, hit, &q);
}

/* The segment as a ray from a along b - a, up to s = 1. */
double vxt_trace_segment(const vxt_texture *t, const double a[3], const double b[3], vxt_hit *hit) {
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    return trace_core(t, a, d, 1, hit, NULL);
}
