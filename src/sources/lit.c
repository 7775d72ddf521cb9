/* Single scattering of a directional light, exactly: the reference the
 * radiance tables (format-spec 16) are checked against. */
#include "internal.h"

#include <math.h>

void vxt_lighting_init_sized(vxt_lighting *l, size_t size) {
    vxt_lighting d;
    memset(&d, 0, sizeof d);
    for (int c = 0; c < 3; c++) {
        d.dir[c] = c == 2;
        d.color[c] = 1;
        d.albedo[c] = 1;
        d.emission_color[c] = 1;
    }
    d.emission_scale = 1;
    vxt__init_sized(l, size, &d, sizeof d);
}

double vxt_phase_hg(double g, double mu) {
    double den = 1 + g * g - 2 * g * mu;
    return (1 - g * g) / (den * sqrt(den));
}

/* Transmittance from p to the box's exit toward the light (unit l). */
static double shadow(const vxt_source *src, const double p[3], const double l[3]) {
    double t1 = vxt__exit_distance(src->box_min, src->box_max, p, l);
    return t1 > 0 ? exp(-vxt_source_integrate(src, p, l, 0, t1)) : 1;
}

double vxt_source_lit(const vxt_source *src, const vxt_lighting *in, const double o[3], const double d[3],
                      double t0, double t1, int steps, double rgb[3]) {
    rgb[0] = rgb[1] = rgb[2] = 0;
    vxt_lighting copy, *lt = &copy; /* the caller's struct up to its struct_size, defaults after */
    vxt_lighting_init(&copy);
    if (!in || !vxt__get_sized(&copy, in, sizeof copy, sizeof copy)) return 0;
    double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double ll = sqrt(lt->dir[0] * lt->dir[0] + lt->dir[1] * lt->dir[1] + lt->dir[2] * lt->dir[2]);
    if (!(dl > 0) || !(ll > 0) || !isfinite(dl) || !isfinite(ll)) return 0;
    double dn[3] = {d[0] / dl, d[1] / dl, d[2] / dl},
           l[3] = {lt->dir[0] / ll, lt->dir[1] / ll, lt->dir[2] / ll};
    double a, b;
    if (!vxt__clip_box(src->box_min, src->box_max, o, dn, &a, &b)) return 0;
    double s0 = fmax(a, t0 * dl), s1 = fmin(b, t1 * dl);
    if (!(s1 > s0)) return 0;
    int n = steps > 0 ? steps : 512;
    double h = (s1 - s0) / n, tau = 0, sum = 0, emitted = 0;
    for (int k = 0; k < n; k++) {
        double sa = s0 + k * h, sb = k + 1 == n ? s1 : sa + h, m = 0.5 * (sa + sb), p[3];
        double dt = vxt_source_integrate(src, o, dn, sa, sb);
        dt = dt > 0 ? dt : 0;
        for (int c = 0; c < 3; c++)
            p[c] = o[c] + m * dn[c];
        sum += shadow(src, p, l) * exp(-tau) * -expm1(-dt); /* exact for a constant density in the step */
        if (lt->emission) { /* what the step puts out, dimmed by its own tau as for a constant density */
            double e = vxt_source_integrate(lt->emission, o, dn, sa, sb) * lt->emission_scale;
            emitted += (e > 0 ? e : 0) * exp(-tau) * (dt > 1e-9 ? -expm1(-dt) / dt : 1 - 0.5 * dt);
        }
        tau += dt;
    }
    /* the light travels along -l, the scattered light along -dn toward o */
    double ph = vxt_phase_hg(lt->phase_g, l[0] * dn[0] + l[1] * dn[1] + l[2] * dn[2]);
    for (int c = 0; c < 3; c++)
        rgb[c] = lt->color[c] * lt->albedo[c] * ph * sum + lt->emission_color[c] * emitted;
    return tau;
}
