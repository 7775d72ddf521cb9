/* Value maps of the coded tables.  The scaled map v(tau) is the integral of
 * g(s) = max over k in [lo, hi] of k exp(-k s), the steepest any exp(-k tau)
 * falls at s: then |exp(-k a) - exp(-k b)| <= |v(a) - v(b)| for every k in the
 * span, so a quantum of 2E in v bounds all of them by E.  g is hi exp(-hi s)
 * below 1/hi, 1/(e s) between, lo exp(-lo s) above 1/lo; v rises to
 * 1 + ln(hi/lo)/e.  Against opacity (the span [1, 1]) it spends steps where
 * tau is small (thicker renderings) and keeps them where T is small (thinner
 * ones): a cloud thinned four times at render time is still right. */
#include "valuemap.h"

#include <math.h>

#define LO    (1.0 / VXT__SCALE_SPAN)
#define HI    VXT__SCALE_SPAN
#define INV_E 0.36787944117144233

/* v at the ends of the middle segment: tau = 1/HI and tau = 1/LO */
static double v_mid_start(void) {
    return 1 - INV_E;
}
static double v_mid_end(void) {
    return 1 - INV_E + INV_E * log(HI / LO);
}

static double scaled_code(double tau) {
    if (tau <= 1 / HI) return -expm1(-HI * tau);
    if (tau <= 1 / LO) return v_mid_start() + INV_E * log(HI * tau);
    return v_mid_end() + INV_E - exp(-LO * tau);
}

/* The floor q/4 on the last segment's exp(-LO tau) is codec 3's floor on T:
 * any floor up to q/2 keeps the bound, and a finite tau keeps cubic lookups
 * from ringing. */
static double scaled_tau(double v, double q) {
    if (v <= v_mid_start()) return -log1p(-v) / HI;
    if (v <= v_mid_end()) return exp((v - v_mid_start()) / INV_E) / HI;
    double rest = v_mid_end() + INV_E - v;
    return -log(rest > q / 4 ? rest : q / 4) / LO;
}

double vxt__vmap_code(vxt_error_metric m, double tau) {
    if (m == VXT_ERROR_TAU) return tau;
    if (m == VXT_ERROR_SCALES) return scaled_code(tau);
    return -expm1(-tau);
}

double vxt__vmap_tau(vxt_error_metric m, double v, double q) {
    if (m == VXT_ERROR_TAU) return v;
    if (m == VXT_ERROR_SCALES) return scaled_tau(v, q);
    double T = 1 - v;
    return -log(T > q / 4 ? T : q / 4);
}

/* |exp(-k a) - exp(-k b)| is unimodal in k (its log is concave), largest at
 * k = ln(b/a)/(b - a): clamp that to the span. */
static double scaled_error(double a, double b) {
    if (a > b) {
        double t = a;
        a = b;
        b = t;
    }
    if (!(b > a)) return 0;
    double k = a > 0 ? log(b / a) / (b - a) : HI;
    k = k < LO ? LO : k > HI ? HI : k;
    return exp(-k * a) - exp(-k * b);
}

double vxt__metric_error(vxt_error_metric m, double a, double b) {
    if (m == VXT_ERROR_TAU) return fabs(a - b);
    if (m == VXT_ERROR_SCALES) return scaled_error(a, b);
    return fabs(exp(-a) - exp(-b));
}
