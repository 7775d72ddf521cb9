/* Direction parameterizations of the inward hemisphere of a face.
 *
 * Face-local direction d = (d.S, d.Up, d.N) with d.N >= 0.  A table has n
 * samples per axis at integer coordinates 0 .. n-1; both maps put samples on
 * the boundary (the tangent directions), so nothing is extrapolated. */
#include "internal.h"

#include <math.h>

static const double HALF_PI = 1.57079632679489661923;

static void normalize(double d[3]) {
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (l > 0) {
        d[0] /= l;
        d[1] /= l;
        d[2] /= l;
    } else {
        d[0] = d[1] = 0;
        d[2] = 1;
    }
}

void vxt_param_from_dir(vxt_param p, uint32_t n, const double din[3], double *fa, double *fb) {
    double d[3] = {din[0], din[1], din[2] > 0 ? din[2] : 0};
    double scale = n > 1 ? (double)(n - 1) : 0;
    if (p == VXT_PARAM_PAPER) {
        /* alpha = atan(d.S / d.N), beta = atan(d.Up / d.N), each in [-90, 90] deg. */
        double a = atan2(d[0], d[2]), b = atan2(d[1], d[2]);
        *fa = (a + HALF_PI) / (2 * HALF_PI) * scale;
        *fb = (b + HALF_PI) / (2 * HALF_PI) * scale;
        return;
    }
    double l1 = fabs(d[0]) + fabs(d[1]) + d[2];
    if (!(l1 > 0)) {
        *fa = *fb = 0.5 * scale;
        return;
    }
    double px = d[0] / l1, py = d[1] / l1;
    double s = px + py, t = px - py; /* in [-1, 1]^2 */
    *fa = (s + 1) * 0.5 * scale;
    *fb = (t + 1) * 0.5 * scale;
}

void vxt_param_to_dir(vxt_param p, uint32_t n, double fa, double fb, double d[3]) {
    double inv = n > 1 ? 1.0 / (double)(n - 1) : 0;
    double x = n > 1 ? fa * inv : 0.5, y = n > 1 ? fb * inv : 0.5; /* in [0, 1] */
    if (p == VXT_PARAM_PAPER) {
        double a = (2 * x - 1) * HALF_PI, b = (2 * y - 1) * HALF_PI;
        /* (tan a, tan b, 1) scaled by cos a cos b stays finite at the tangents. */
        d[0] = sin(a) * cos(b);
        d[1] = cos(a) * sin(b);
        d[2] = cos(a) * cos(b);
        if (fabs(a) >= HALF_PI * (1 - 1e-15) && fabs(b) >= HALF_PI * (1 - 1e-15)) {
            /* The corner: every horizon direction of the quadrant maps here; take
             * the diagonal (the limit along a = b). */
            d[0] = a > 0 ? 1 : -1;
            d[1] = b > 0 ? 1 : -1;
            d[2] = 0;
        } else if (fabs(a) >= HALF_PI * (1 - 1e-15)) {
            d[0] = a > 0 ? 1 : -1;
            d[1] = 0;
            d[2] = 0;
        } else if (fabs(b) >= HALF_PI * (1 - 1e-15)) {
            d[0] = 0;
            d[1] = b > 0 ? 1 : -1;
            d[2] = 0;
        }
        normalize(d);
        return;
    }
    double s = 2 * x - 1, t = 2 * y - 1;
    double cx = 0.5 * (s + t), cy = 0.5 * (s - t);
    d[0] = cx;
    d[1] = cy;
    d[2] = 1 - fabs(cx) - fabs(cy);
    if (d[2] < 0) d[2] = 0;
    normalize(d);
}

static const char *const PARAM_NAMES[] = {"hemioct", "paper", "pairs"};
static const char *const INTERP_NAMES[] = {"bilinear", "cubic"};
static const char *const METRIC_NAMES[] = {"transmittance", "tau", "scales"};

/* index of name in names[0 .. n-1], or -1 */
static int name_index(const char *name, const char *const *names, int n) {
    for (int i = 0; name && i < n; i++)
        if (!strcmp(name, names[i])) return i;
    return -1;
}

const char *vxt_param_name(vxt_param p) {
    return (unsigned)p < 3 ? PARAM_NAMES[p] : "?";
}

const char *vxt_interp_name(vxt_interp i) {
    return (unsigned)i < 2 ? INTERP_NAMES[i] : "?";
}

const char *vxt_error_metric_name(vxt_error_metric m) {
    return (unsigned)m < 3 ? METRIC_NAMES[m] : "?";
}

int vxt_param_from_name(const char *name, vxt_param *out) {
    int i = name_index(name, PARAM_NAMES, 3);
    if (i >= 0) *out = (vxt_param)i;
    return i >= 0 ? 0 : -1;
}

int vxt_interp_from_name(const char *name, vxt_interp *out) {
    int i = name_index(name, INTERP_NAMES, 2);
    if (i >= 0) *out = (vxt_interp)i;
    return i >= 0 ? 0 : -1;
}

int vxt_error_metric_from_name(const char *name, vxt_error_metric *out) {
    int i = name_index(name, METRIC_NAMES, 3);
    if (i >= 0) *out = (vxt_error_metric)i;
    return i >= 0 ? 0 : -1;
}

const char *vxt_resident_name(vxt_resident form) {
    return form == VXT_RESIDENT_F32   ? "f32"
           : form == VXT_RESIDENT_F16 ? "f16"
           : form == VXT_RESIDENT_Q8  ? "q8"
                                      : "?";
}
