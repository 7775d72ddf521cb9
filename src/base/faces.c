/* Box geometry: the six face frames, box clipping, affine inverses, where a
 * texture's spatial samples sit and which face a ray enters. */
#include "internal.h"

#include <math.h>

static void cross(const double a[3], const double b[3], double o[3]) {
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

void vxt__face_frames(const double lo[3], const double hi[3], vxt_face_info faces[6]) {
    for (int f = 0; f < 6; f++) {
        vxt_face_info *F = &faces[f];
        int axis = f / 2, maxside = f & 1;
        /* Up: +y for the x and z faces, +z for the y faces (documented in the spec). */
        int up_axis = axis == 1 ? 2 : 1;
        memset(F->N, 0, sizeof F->N);
        memset(F->Up, 0, sizeof F->Up);
        F->N[axis] = maxside ? -1.0 : 1.0;
        F->Up[up_axis] = 1.0;
        cross(F->Up, F->N, F->S);
        for (int i = 0; i < 3; i++)
            F->S[i] += 0.0; /* -0 -> +0: files and printouts stay tidy */
        for (int i = 0; i < 3; i++) {
            if (i == axis)
                F->origin[i] = maxside ? hi[i] : lo[i];
            else if (F->S[i] != 0.0)
                F->origin[i] = F->S[i] > 0 ? lo[i] : hi[i];
            else
                F->origin[i] = lo[i]; /* the Up axis */
        }
        int s_axis = 3 - axis - up_axis;
        F->extent[0] = hi[s_axis] - lo[s_axis];
        F->extent[1] = hi[up_axis] - lo[up_axis];
        /* T: columns S, Up, N, origin.  Tinv: rows S, Up, N, -R^T origin. */
        for (int r = 0; r < 3; r++) {
            F->T[r * 4 + 0] = F->S[r];
            F->T[r * 4 + 1] = F->Up[r];
            F->T[r * 4 + 2] = F->N[r];
            F->T[r * 4 + 3] = F->origin[r];
        }
        const double *rows[3] = {F->S, F->Up, F->N};
        for (int r = 0; r < 3; r++) {
            double dot = 0;
            for (int c = 0; c < 3; c++) {
                F->Tinv[r * 4 + c] = rows[r][c];
                dot += rows[r][c] * F->origin[c];
            }
            F->Tinv[r * 4 + 3] = -dot;
        }
    }
}

double vxt__exit_distance(const double lo[3], const double hi[3], const double p[3], const double d[3]) {
    double t = INFINITY;
    for (int a = 0; a < 3; a++) {
        if (d[a] > 0) {
            double ta = (hi[a] - p[a]) / d[a];
            if (ta < t) t = ta;
        } else if (d[a] < 0) {
            double ta = (lo[a] - p[a]) / d[a];
            if (ta < t) t = ta;
        }
    }
    if (!(t > 0)) t = 0; /* also catches NaN and a zero direction */
    return isinf(t) ? 0 : t;
}

int vxt__clip_box_axes(const double lo[3], const double hi[3], const double o[3], const double d[3],
                       double *t0, double *t1, int *in, int *out) {
    /* no data-dependent branches: which slab a random ray enters and leaves
     * by, and which way it runs along each axis, are coin tosses that cost a
     * mispredicted branch each (measured 15 % of a sorted batch) */
    double a = -INFINITY, b = INFINITY;
    int ia = -1, ib = -1;
    for (int i = 0; i < 3; i++) {
        if (d[i] == 0) {
            if (o[i] < lo[i] || o[i] > hi[i]) return 0;
            continue;
        }
        /* the slab's near side by d's sign: the same bits as the smaller of
         * the two, as lo < hi and the rounding keeps their order */
        double inv = 1.0 / d[i], tl = (lo[i] - o[i]) * inv, th = (hi[i] - o[i]) * inv;
        int neg = d[i] < 0;
        double near = neg ? th : tl, far = neg ? tl : th;
        int ga = near > a, gb = far < b;
        a = near > a ? near : a;
        b = far < b ? far : b;
        ia += (i - ia) & -ga;
        ib += (i - ib) & -gb;
    }
    if (!(a <= b)) return 0;
    *t0 = a;
    *t1 = b;
    *in = ia < 0 ? -1 : 2 * ia + (d[ia] < 0);
    *out = ib < 0 ? -1 : 2 * ib + (d[ib] > 0);
    return 1;
}

int vxt__clip_box(const double lo[3], const double hi[3], const double o[3], const double d[3], double *t0,
                  double *t1) {
    int in, out;
    return vxt__clip_box_axes(lo, hi, o, d, t0, t1, &in, &out);
}

int vxt__affine_invert(const double m[12], double out[12]) {
    double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], i = m[10];
    double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    double det = a * A + b * B + c * C;
    if (!isfinite(det) || fabs(det) < 1e-300) return 0;
    double r = 1.0 / det;
    double inv[9] = {A * r, -(b * i - c * h) * r, (b * f - c * e) * r,
                     B * r, (a * i - c * g) * r,  -(a * f - c * d) * r,
                     C * r, -(a * h - b * g) * r, (a * e - b * d) * r};
    for (int row = 0; row < 3; row++) {
        double t = 0;
        for (int k = 0; k < 3; k++) {
            out[row * 4 + k] = inv[row * 3 + k];
            t += inv[row * 3 + k] * m[k * 4 + 3];
        }
        out[row * 4 + 3] = -t;
    }
    for (int k = 0; k < 12; k++)
        if (!isfinite(out[k])) return 0;
    return 1;
}

/* ---- sample points and entry faces of a texture ---- */

void vxt_sample_position(const vxt_texture *t, int face, uint32_t j, uint32_t k, double uv[2]) {
    vxt_sample_position_at(t, 0, face, j, k, uv);
}

void vxt_sample_position_at(const vxt_texture *t, int level, int face, uint32_t j, uint32_t k, double uv[2]) {
    uint32_t idx[2] = {j, k};
    if (level < 0 || level >= t->level_count) level = 0;
    for (int e = 0; e < 2; e++) {
        double s = t->lv[level].pos_scale[face][e];
        uv[e] = s > 0 ? ((double)idx[e] - t->pos_bias) / s : 0.5 * t->faces[face].extent[e];
    }
}

/* On the face plane exactly, and border samples on the box edges exactly, so
 * no rounding drifts outside the box. */
void vxt__sample_point(const vxt_texture *t, int f, uint32_t j, uint32_t k, double p[3]) {
    const vxt_face_info *F = &t->faces[f];
    double uv[2];
    vxt_sample_position(t, f, j, k, uv);
    for (int i = 0; i < 3; i++)
        p[i] = F->origin[i] + uv[0] * F->S[i] + uv[1] * F->Up[i];
    p[f / 2] = F->origin[f / 2];
    for (int i = 0; i < 3; i++)
        p[i] = p[i] < t->lo[i] ? t->lo[i] : p[i] > t->hi[i] ? t->hi[i] : p[i];
}

/* On an edge the other face is nearly tangent: hence least oblique. */
int vxt__entry_at(const vxt_texture *t, const double p[3], const double dn[3], const double o[3],
                  const double d[3], int *face, double *uo, double *vo, double loc[3]) {
    /* selects, not branches: which face a random ray enters is a coin toss
     * the branch predictor would lose */
    int best = -1, on = 0;
    double best_cos = -1;
    for (int f = 0; f < VXT_FACES; f++) {
        int a = f / 2;
        double plane = (f & 1) ? t->hi[a] : t->lo[a];
        double tol = 1e-9 * (t->hi[a] - t->lo[a]);
        double c = (f & 1) ? -dn[a] : dn[a];
        int hit = (fabs(p[a] - plane) <= tol) & (c > 0);
        int take = hit & (c > best_cos);
        on += hit;
        best = take ? f : best;
        best_cos = take ? c : best_cos;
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
    vxt__face_coords(t, best, p, dn, uo, vo, loc);
    *face = best;
    return on;
}

int vxt__entry_search(const vxt_texture *t, const double p[3], const double dn[3], const double o[3],
                      const double d[3], int *face, double *uo, double *vo, double loc[3]) {
    if (loc) return vxt__entry_at(t, p, dn, o, d, face, uo, vo, loc);
    double scratch[3];
    return vxt__entry_at(t, p, dn, o, d, face, uo, vo, scratch);
}

int vxt__face_line(const vxt_texture *t, int face, double u, double v, const double d[3], double p[3],
                   double w[3]) {
    const vxt_face_info *F = &t->faces[face];
    double l = 0;
    for (int i = 0; i < 3; i++) {
        p[i] = F->origin[i] + u * F->S[i] + v * F->Up[i];
        w[i] = d[0] * F->S[i] + d[1] * F->Up[i] + (d[2] > 0 ? d[2] : 0) * F->N[i];
        l += w[i] * w[i];
    }
    l = sqrt(l);
    if (!(l > 0) || !isfinite(l)) return 0;
    for (int i = 0; i < 3; i++)
        w[i] /= l;
    return 1;
}
