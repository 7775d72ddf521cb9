/* Box geometry: the six face frames, box clipping and affine inverses. */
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

int vxt__clip_box(const double lo[3], const double hi[3], const double o[3], const double d[3], double *t0,
                  double *t1) {
    double a = -INFINITY, b = INFINITY;
    for (int i = 0; i < 3; i++) {
        if (d[i] == 0) {
            if (o[i] < lo[i] || o[i] > hi[i]) return 0;
            continue;
        }
        double inv = 1.0 / d[i];
        double ta = (lo[i] - o[i]) * inv, tb = (hi[i] - o[i]) * inv;
        if (ta > tb) {
            double s = ta;
            ta = tb;
            tb = s;
        }
        if (ta > a) a = ta;
        if (tb < b) b = tb;
    }
    if (!(a <= b)) return 0;
    *t0 = a;
    *t1 = b;
    return 1;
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
