/* Procedural clouds (Ebert style): fBm of gradient noise shaped by an
 * ellipsoidal falloff.  rho = density * max(0, e + 0.8 fbm(q) - 0.2), with
 * q = (p - c) / r the point in the ellipsoid's unit frame, e = 1 - |q|^2 and
 * fbm = sum over octaves k of 2^-k noise(2^(k+1) q).  Every density sample
 * costs `octaves` noise evaluations: the case where a precomputed table pays.
 *
 * No closed form exists, so the line integral is computed with 4-point
 * Gauss-Legendre panels an eighth of the finest octave's wavelength long over
 * the chord of the ellipsoid; it agrees with a 2e5-panel Simpson rule to
 * 5e-5 relative (tested: the max(0, .) kinks limit both), which makes it the
 * reference for baking and benchmarks. */
#include "noise.h"

#include <math.h>

void vxt__noise_init(vxt__noise_cloud *n, const double c[3], const double r[3], double density, int octaves,
                     uint64_t seed) {
    memcpy(n->c, c, sizeof n->c);
    memcpy(n->r, r, sizeof n->r);
    n->density = density;
    n->octaves = octaves;
    for (int i = 0; i < 256; i++)
        n->perm[i] = (uint8_t)i;
    uint64_t z = seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
    for (int i = 255; i > 0; i--) { /* Fisher-Yates */
        uint64_t x = vxt__splitmix64(&z);
        int j = (int)(x % (uint64_t)(i + 1));
        uint8_t t = n->perm[i];
        n->perm[i] = n->perm[j];
        n->perm[j] = t;
    }
    for (int i = 0; i < 256; i++)
        n->perm[256 + i] = n->perm[i];
}

static double fade(double t) {
    return t * t * t * (t * (t * 6 - 15) + 10);
}

static double grad(int h, double x, double y, double z) {
    h &= 15; /* the 12 cube-edge directions of improved Perlin noise */
    double u = h < 8 ? x : y, v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

static double noise3(const uint8_t *p, double x, double y, double z) {
    double fx = floor(x), fy = floor(y), fz = floor(z);
    int X = (int)fx & 255, Y = (int)fy & 255, Z = (int)fz & 255;
    x -= fx, y -= fy, z -= fz;
    double u = fade(x), v = fade(y), w = fade(z);
    int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z, B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
#define L(t, a, b) ((a) + (t) * ((b) - (a)))
    return L(w,
             L(v, L(u, grad(p[AA], x, y, z), grad(p[BA], x - 1, y, z)),
               L(u, grad(p[AB], x, y - 1, z), grad(p[BB], x - 1, y - 1, z))),
             L(v, L(u, grad(p[AA + 1], x, y, z - 1), grad(p[BA + 1], x - 1, y, z - 1)),
               L(u, grad(p[AB + 1], x, y - 1, z - 1), grad(p[BB + 1], x - 1, y - 1, z - 1))));
#undef L
}

double vxt__noise_density(const vxt__noise_cloud *n, const double p[3]) {
    double q[3], e = 1;
    for (int i = 0; i < 3; i++) {
        q[i] = (p[i] - n->c[i]) / n->r[i];
        e -= q[i] * q[i];
    }
    if (e <= 0) return 0;
    double f = 0, amp = 1, freq = 2;
    for (int k = 0; k < n->octaves; k++, amp *= 0.5, freq *= 2)
        f += amp * noise3(n->perm, q[0] * freq + 17.3 * k, q[1] * freq + 5.1 * k, q[2] * freq + 31.7 * k);
    double v = e + 0.8 * f - 0.2;
    return v > 0 ? n->density * v : 0;
}

double vxt__noise_integrate(const vxt__noise_cloud *n, const double o[3], const double d[3], double t0,
                            double t1) {
    /* the chord of the ellipsoid: |(o + t d - c) / r|^2 = 1 */
    double a = 0, b = 0, c = -1;
    for (int i = 0; i < 3; i++) {
        double oi = (o[i] - n->c[i]) / n->r[i], di = d[i] / n->r[i];
        a += di * di;
        b += 2 * oi * di;
        c += oi * oi;
    }
    double disc = b * b - 4 * a * c;
    if (!(a > 0) || !(disc > 0)) return 0;
    double s = sqrt(disc), ta = (-b - s) / (2 * a), tb = (-b + s) / (2 * a);
    if (ta > t0) t0 = ta;
    if (tb < t1) t1 = tb;
    if (!(t1 > t0)) return 0;
    /* panels an eighth of the finest octave's wavelength at the smallest
     * radius; but the noise is a function of q = (p - c) / r, whose chord is at
     * most the unit ball's diameter, so 16 * 2^octaves panels resolve any line
     * in q: at most twice that, which only long thin items reach (along their
     * long axis the rmin rule over-resolves them by rmax / rmin; a fuzzed scene
     * of such items took seconds a line) */
    double rmin = fmin(n->r[0], fmin(n->r[1], n->r[2]));
    double step = rmin / ldexp(1.0, n->octaves) / 8;
    /* counted in double and capped before the conversion: a chord of 1e43 (a
     * fuzzed radius) is no long */
    double want = ceil((t1 - t0) / step);
    long cap = 32L << n->octaves, panels = want < (double)cap ? (long)want : cap;
    if (!(want >= 1)) panels = 1; /* also NaN */
    static const double x[4] = {-0.86113631159405257522, -0.33998104358485626480, 0.33998104358485626480,
                                0.86113631159405257522};
    static const double w[4] = {0.34785484513745385737, 0.65214515486254614263, 0.65214515486254614263,
                                0.34785484513745385737};
    double h = (t1 - t0) / (double)panels, sum = 0;
    for (long i = 0; i < panels; i++) {
        double mid = t0 + (i + 0.5) * h;
        for (int k = 0; k < 4; k++) {
            double t = mid + 0.5 * h * x[k], p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
            sum += w[k] * vxt__noise_density(n, p);
        }
    }
    return sum * 0.5 * h;
}
