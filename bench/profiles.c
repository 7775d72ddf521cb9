/* Depth profiles on face-pair lines, measured before they go into the format
 * (issue "Segments and rays from inside"): which representation of cumulative
 * optical depth along each stored line answers segments and rays from inside
 * within p99 |dT| <= 0.01, and at what count of values per line.
 *
 *   vxt_profiles N K S_CUBIC X_CUBIC [SCENE [EPS]]      (QUANT=1: quantized knots)
 *
 * N cells (face pairs, unit box); K fine samples per line; S_CUBIC: monotone
 * cubic between uniform knots (else linear); X_CUBIC: extrapolated Catmull-Rom
 * across lines (else quadrilinear); EPS > 0: Douglas-Peucker knots of the K
 * samples within EPS in tau (else the K + 1 uniform knots themselves).
 * Results: docs/benchmarks.md "Depth profiles".
 *
 * Depth profiles on face-pair lines.  For each
 * stored line (entry node -> exit node), F(s) = tau from the entry node to
 * fraction s of the segment, at K+1 uniform knots.  A segment a..b on the line
 * through them: the line's ends P, Q on the box, fractions sa, sb; F(s) =
 * sum_i w_i F_i(s) over the kernel's lines (quadrilinear or extrapolated
 * Catmull-Rom), F_i(s) interpolated between knots (linear or monotone cubic);
 * tau(a, b) = F(sb) - F(sa).  Error against the closed-form integral. */
#include "vxt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int n, K, cubic_s, cubic_x;
static double EPS;
static unsigned char *kcount;
static float *ks;
static size_t knots_total;
static vxt_info in;
static float *prof; /* [pair][ie][ix][K+1] */
static size_t pair_off[6][6];
static int nodes; /* n + 1 per axis, unit box */

static void node_point(int f, int j, int k, double p[3]) {
    const vxt_face_info *F = &in.faces[f];
    double u = (double)j / n * F->extent[0], v = (double)k / n * F->extent[1];
    for (int i = 0; i < 3; i++)
        p[i] = F->origin[i] + u * F->S[i] + v * F->Up[i];
    p[f / 2] = F->origin[f / 2];
}

static float *line_prof(int f, int j, int k, int g, int jj, int kk) {
    size_t e = (size_t)k * nodes + j, x = (size_t)kk * nodes + jj;
    return prof + (pair_off[f][g] + e * nodes * nodes + x) * (K + 1);
}

static size_t line_index(int f, int j, int k, int g, int jj, int kk) {
    size_t e = (size_t)k * nodes + j, x = (size_t)kk * nodes + jj;
    return pair_off[f][g] + e * nodes * nodes + x;
}
/* Douglas-Peucker on the K+1 fine samples: keep knots where F departs from the chord by > EPS */
static void dp(const float *P, int i0, int i1, unsigned char *keep) {
    double worst = 0;
    int wi = -1;
    for (int i = i0 + 1; i < i1; i++) {
        double lin = P[i0] + (P[i1] - P[i0]) * (double)(i - i0) / (i1 - i0), e = fabs(P[i] - lin);
        if (e > worst) worst = e, wi = i;
    }
    if (wi >= 0 && worst > EPS) {
        keep[wi] = 1;
        dp(P, i0, wi, keep);
        dp(P, wi, i1, keep);
    }
}
static void simplify(float *P, size_t li) {
    unsigned char keep[1024] = {0};
    keep[0] = keep[K] = 1;
    dp(P, 0, K, keep);
    int c = 0;
    float *S = ks + li * 2 * 64;
    double tau = P[K];
    for (int i = 0; i <= K; i++)
        if (keep[i]) {
            if (c < 64) {
                double sv = (double)i / K, fv = P[i];
                if (getenv("QUANT")) {
                    sv = floor(sv * 255 + 0.5) / 255;
                    fv = tau > 0 ? floor(fv / tau * 65535 + 0.5) / 65535 * tau : 0;
                }
                S[2 * c] = (float)sv;
                S[2 * c + 1] = (float)fv;
            }
            c++;
        }
    if (c > 64) c = 64;
    kcount[li] = (unsigned char)c;
    knots_total += c - 2; /* the two ends are free: 0 and tau */
}
static void build(const vxt_scene *s) {
    size_t per = (size_t)nodes * nodes * nodes * nodes, p = 0;
    for (int f = 0; f < 6; f++)
        for (int g = f + 1; g < 6; g++)
            pair_off[f][g] = p++ * per;
    prof = malloc(p * per * (K + 1) * sizeof *prof);
    if (EPS > 0) {
        kcount = calloc(p * per, 1);
        ks = malloc(p * per * 2 * 64 * sizeof *ks);
    }
    for (int f = 0; f < 6; f++)
        for (int g = f + 1; g < 6; g++)
            for (int k = 0; k < nodes; k++)
                for (int j = 0; j < nodes; j++) {
                    double a[3];
                    node_point(f, j, k, a);
                    for (int kk = 0; kk < nodes; kk++)
                        for (int jj = 0; jj < nodes; jj++) {
                            double b[3], d[3], L = 0;
                            node_point(g, jj, kk, b);
                            for (int i = 0; i < 3; i++) {
                                d[i] = b[i] - a[i];
                                L += d[i] * d[i];
                            }
                            L = sqrt(L);
                            float *P = line_prof(f, j, k, g, jj, kk);
                            if (L == 0) {
                                memset(P, 0, (K + 1) * sizeof *P);
                                continue;
                            }
                            for (int i = 0; i < 3; i++)
                                d[i] /= L;
                            P[0] = 0;
                            for (int q = 1; q <= K; q++)
                                P[q] = P[q - 1] +
                                       (float)vxt_scene_integrate(s, a, d, L * (q - 1) / K, L * q / K);
                            if (EPS > 0) simplify(P, line_index(f, j, k, g, jj, kk));
                        }
                }
}

/* F at fraction s from knots P[0..K] */
static double eval_adapt(size_t li, double s) {
    const float *S = ks + li * 2 * 64;
    int c = kcount[li];
    if (s <= 0) return 0;
    if (s >= 1) return S[2 * (c - 1) + 1];
    for (int i = 1; i < c; i++)
        if (s <= S[2 * i]) {
            double t = (s - S[2 * i - 2]) / (S[2 * i] - S[2 * i - 2]);
            return S[2 * i - 1] + t * (S[2 * i + 1] - S[2 * i - 1]);
        }
    return S[2 * (c - 1) + 1];
}
static double eval_prof(const float *P, double s) {
    double x = s * K;
    if (x <= 0) return 0;
    if (x >= K) return P[K];
    int i = (int)x;
    double t = x - i;
    if (!cubic_s) return P[i] + t * (P[i + 1] - P[i]);
    /* monotone cubic Hermite (Fritsch-Carlson) */
    double d0 = P[i + 1] - P[i];
    double m0 = i > 0 ? 0.5 * (P[i + 1] - P[i - 1]) : d0, m1 = i + 2 <= K ? 0.5 * (P[i + 2] - P[i]) : d0;
    if (d0 <= 0) return P[i];
    double a = m0 / d0, b = m1 / d0, h = a * a + b * b;
    if (h > 9) {
        double tt = 3 / sqrt(h);
        m0 = tt * a * d0;
        m1 = tt * b * d0;
    }
    double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * P[i] + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * P[i + 1] +
           (t3 - t2) * m1;
}

typedef struct axis {
    int i0, n;
    double w[4];
} axis;
static void ax_of(double f, axis *a) {
    int count = nodes;
    if (f < 0) f = 0;
    if (f > count - 1) f = count - 1;
    int i = (int)f;
    if (i > count - 2) i = count - 2;
    double x = f - i;
    if (!cubic_x) {
        a->i0 = i, a->n = 2, a->w[0] = 1 - x, a->w[1] = x;
        return;
    }
    double x2 = x * x, x3 = x2 * x, wm = 0.5 * (-x3 + 2 * x2 - x), w0 = 0.5 * (3 * x3 - 5 * x2 + 2),
           w1 = 0.5 * (-3 * x3 + 4 * x2 + x), w2 = 0.5 * (x3 - x2);
    a->n = 4;
    if (i == 0)
        a->i0 = 0, a->w[0] = w0 + 3 * wm, a->w[1] = w1 - 3 * wm, a->w[2] = w2 + wm, a->w[3] = 0;
    else if (i == count - 2)
        a->i0 = count - 4, a->w[0] = 0, a->w[1] = wm + w2, a->w[2] = w0 - 3 * w2, a->w[3] = w1 + 3 * w2;
    else
        a->i0 = i - 1, a->w[0] = wm, a->w[1] = w0, a->w[2] = w1, a->w[3] = w2;
}

/* which face a point on the surface belongs to (by the ray's direction), and its u, v */
static int face_of(const double p[3], const double d[3], int exit, double *u, double *v) {
    int best = -1;
    double bc = -1;
    for (int f = 0; f < 6; f++) {
        int a = f / 2;
        double plane = (f & 1) ? in.box_max[a] : in.box_min[a];
        if (fabs(p[a] - plane) > 1e-9) continue;
        double c = ((f & 1) ? -1 : 1) * d[a] * (exit ? -1 : 1);
        if (c > bc) bc = c, best = f;
    }
    const vxt_face_info *F = &in.faces[best];
    double r[3] = {p[0] - F->origin[0], p[1] - F->origin[1], p[2] - F->origin[2]};
    *u = r[0] * F->S[0] + r[1] * F->S[1] + r[2] * F->S[2];
    *v = r[0] * F->Up[0] + r[1] * F->Up[1] + r[2] * F->Up[2];
    return best;
}

/* F(s) interpolated over the kernel of the line P -> Q */
static double F_at(int f, double uf, double vf, int g, double ug, double vg, double s) {
    axis A[4];
    ax_of(uf * n, &A[0]), ax_of(vf * n, &A[1]), ax_of(ug * n, &A[2]), ax_of(vg * n, &A[3]);
    double sum = 0;
    for (int b = 0; b < A[1].n; b++)
        for (int a = 0; a < A[0].n; a++)
            for (int y = 0; y < A[3].n; y++)
                for (int x = 0; x < A[2].n; x++) {
                    double w = A[0].w[a] * A[1].w[b] * A[2].w[x] * A[3].w[y];
                    if (w == 0) continue;
                    sum +=
                        w *
                        (EPS > 0
                             ? eval_adapt(
                                   line_index(f, A[0].i0 + a, A[1].i0 + b, g, A[2].i0 + x, A[3].i0 + y), s)
                             : eval_prof(line_prof(f, A[0].i0 + a, A[1].i0 + b, g, A[2].i0 + x, A[3].i0 + y),
                                         s));
                }
    return sum;
}

static int cmpd(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* A random segment inside the box (kind 0) or from a point inside along a
 * random direction to the box's exit (kind 1). */
static void random_query(uint64_t *rng, int kind, double a[3], double b[3]) {
    for (int q = 0; q < 3; q++)
        a[q] = vxt_random_uniform(rng);
    if (kind == 0) {
        for (int q = 0; q < 3; q++)
            b[q] = vxt_random_uniform(rng);
        return;
    }
    double z = 2 * vxt_random_uniform(rng) - 1, ph = 6.283185307179586 * vxt_random_uniform(rng),
           r = sqrt(1 - z * z);
    double w[3] = {r * cos(ph), r * sin(ph), z}, t0, t1 = INFINITY;
    for (int q = 0; q < 3; q++) { /* exit distance */
        if (w[q] > 0)
            t0 = (1 - a[q]) / w[q];
        else if (w[q] < 0)
            t0 = -a[q] / w[q];
        else
            continue;
        if (t0 < t1) t1 = t0;
    }
    for (int q = 0; q < 3; q++)
        b[q] = a[q] + t1 * w[q];
}

/* |dT| of the profiles' answer for the segment a -> b (unit direction dd,
 * length L) against the exact integral. */
static double segment_error(const vxt_scene *s, const double a[3], const double dd[3], double L) {
    double exact = vxt_scene_integrate(s, a, dd, 0, L);
    double tin = -INFINITY, tout = INFINITY; /* the line's ends */
    for (int q = 0; q < 3; q++) {
        if (dd[q] == 0) continue;
        double ta = (0 - a[q]) / dd[q], tb = (1 - a[q]) / dd[q];
        if (ta > tb) {
            double x = ta;
            ta = tb;
            tb = x;
        }
        if (ta > tin) tin = ta;
        if (tb < tout) tout = tb;
    }
    double P[3], Q[3];
    for (int q = 0; q < 3; q++)
        P[q] = a[q] + tin * dd[q], Q[q] = a[q] + tout * dd[q];
    double uf, vf, ug, vg;
    int f = face_of(P, dd, 0, &uf, &vf), g = face_of(Q, dd, 1, &ug, &vg);
    double chord = tout - tin, sa = (0 - tin) / chord, sb = (L - tin) / chord;
    double got;
    if (f < g)
        got = F_at(f, uf, vf, g, ug, vg, sb) - F_at(f, uf, vf, g, ug, vg, sa);
    else /* stored from g's end: fractions reversed */
        got = F_at(g, ug, vg, f, uf, vf, 1 - sa) - F_at(g, ug, vg, f, uf, vf, 1 - sb);
    if (got < 0) got = 0;
    return fabs(exp(-got) - exp(-exact));
}

static double query_error(const vxt_scene *s, uint64_t *rng, int kind) {
    double a[3], b[3], dd[3], L = 0;
    random_query(rng, kind, a, b);
    for (int q = 0; q < 3; q++)
        dd[q] = b[q] - a[q], L += dd[q] * dd[q];
    L = sqrt(L);
    if (L < 1e-9) return 0;
    for (int q = 0; q < 3; q++)
        dd[q] /= L;
    return segment_error(s, a, dd, L);
}

int main(int argc, char **argv) {
    if (argc < 5) {
        fprintf(stderr, "usage: vxt_profiles N K S_CUBIC X_CUBIC [SCENE [EPS]]\n");
        return 2;
    }
    n = atoi(argv[1]);
    K = atoi(argv[2]);
    cubic_s = atoi(argv[3]);
    cubic_x = atoi(argv[4]);
    if (n < 3 || n > 40 || K < 1 || K > 1000) {
        fprintf(stderr, "vxt_profiles: N in 3..40, K in 1..1000\n");
        return 2;
    }
    nodes = n + 1;
    EPS = argc > 6 ? atof(argv[6]) : 0;
    vxt_scene *s = NULL;
    vxt_diag d;
    vxt_scene_create(NULL, &s);
    vxt_scene_load(s, argc > 5 ? argv[5] : "/work/main/examples/cloud.scene", &d);
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = n;
    vxt_texture *t;
    vxt_bake(&src, &o, &t, &d);
    vxt_texture_info(t, &in);
    build(s);
    int N = 20000;
    double *e1 = malloc(N * sizeof *e1), *e2 = malloc(N * sizeof *e2);
    uint64_t rng = 9;
    for (int i = 0; i < N; i++)
        for (int kind = 0; kind < 2; kind++)
            (kind ? e2 : e1)[i] = query_error(s, &rng, kind);
    qsort(e1, N, sizeof *e1, cmpd);
    qsort(e2, N, sizeof *e2, cmpd);
    if (EPS > 0)
        printf("adaptive eps %g: %.2f interior knots per line on average\n", EPS,
               (double)knots_total / (15.0 * nodes * nodes * nodes * nodes));
    printf(
        "n %d K %d s-%s x-%s: segments p99 %.4f max %.4f | from inside p99 %.4f max %.4f | knots/line %d\n",
        n, K, cubic_s ? "cubic" : "linear", cubic_x ? "cubic" : "linear", e1[(int)(0.99 * N)], e1[N - 1],
        e2[(int)(0.99 * N)], e2[N - 1], K - 1);
    return 0;
}
