/* Density sources: the scene adapter and numeric integration of callbacks. */
#include "internal.h"

#include <math.h>

static double scene_density(void *u, const double p[3]) {
    return vxt_scene_density(u, p);
}
static double scene_integrate(void *u, const double o[3], const double d[3], double t0, double t1) {
    return vxt_scene_integrate(u, o, d, t0, t1);
}

void vxt_source_from_scene_sized(const vxt_scene *s, vxt_source *out, size_t size) {
    vxt_source d;
    memset(&d, 0, sizeof d);
    vxt_scene_box(s, d.box_min, d.box_max);
    d.density = scene_density;
    d.integrate = scene_integrate;
    d.user = (void *)s;
    vxt__init_sized(out, size, &d, sizeof d);
}

double vxt_source_integrate(const vxt_source *src, const double o[3], const double d[3], double t0,
                            double t1) {
    if (!(t1 > t0)) return 0;
    if (src->integrate) return src->integrate(src->user, o, d, t0, t1);
    /* 4-point Gauss-Legendre on equal panels no longer than `step`: exact for
     * cubics, so also for a trilinear field within one panel. */
    static const double x[4] = {-0.86113631159405257522, -0.33998104358485626480, 0.33998104358485626480,
                                0.86113631159405257522};
    static const double w[4] = {0.34785484513745385737, 0.65214515486254614263, 0.65214515486254614263,
                                0.34785484513745385737};
    double step = src->step;
    if (!(step > 0)) {
        double m = INFINITY;
        for (int i = 0; i < 3; i++) {
            double e = src->box_max[i] - src->box_min[i];
            if (e < m) m = e;
        }
        step = m / 256;
    }
    double c0, c1; /* the density is the box's: panels over the part inside it, as the march */
    if (!vxt__clip_box(src->box_min, src->box_max, o, d, &c0, &c1)) return 0;
    if (c0 > t0) t0 = c0;
    if (c1 < t1) t1 = c1;
    if (!(t1 > t0)) return 0;
    double len = t1 - t0;
    double panels = ceil(len / step);
    if (!(panels >= 1)) panels = 1; /* also NaN: (long)NaN is undefined */
    if (panels > 1e7) panels = 1e7;
    long n = (long)panels;
    double h = len / (double)n, sum = 0;
    for (long i = 0; i < n; i++) {
        double mid = t0 + (i + 0.5) * h;
        for (int k = 0; k < 4; k++) {
            double t = mid + 0.5 * h * x[k];
            double p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
            sum += w[k] * src->density(src->user, p);
        }
    }
    return sum * 0.5 * h;
}

double vxt_source_march(const vxt_source *src, const double o[3], const double d[3], double t0, double t1,
                        double step) {
    double c0, c1;
    if (!(step > 0) || !src->density || !vxt__clip_box(src->box_min, src->box_max, o, d, &c0, &c1)) return 0;
    if (c0 > t0) t0 = c0;
    if (c1 < t1) t1 = c1;
    if (!(t1 > t0)) return 0;
    double n = ceil((t1 - t0) / step);
    long steps = n < 1 ? 1 : n > 1e9 ? 1000000000L : (long)n;
    double h = (t1 - t0) / (double)steps, sum = 0;
    for (long i = 0; i < steps; i++) {
        double t = t0 + (i + 0.5) * h, p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
        sum += src->density(src->user, p);
    }
    return sum * h;
}
