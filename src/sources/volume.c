/* Voxel-grid sources: the grid, its trilinear (or nearest) field, and exact
 * line integrals through it.
 *
 * The integral walks bricks of BRICK^3 cells with a 3D DDA, skips bricks whose
 * voxels are all zero, and inside the others walks cells; along a ray inside
 * one trilinear cell the field is a cubic in t, so the 2-point Gauss-Legendre
 * rule on each cell segment is exact (to rounding). */
#include "volume.h"

#include <math.h>
#include <stdlib.h>

#define BRICK 8

void vxt_volume_options_init_sized(vxt_volume_options *o, size_t size) {
    vxt_volume_options d;
    memset(&d, 0, sizeof d);
    d.scale = 1;
    d.filter = VXT_FILTER_TRILINEAR;
    d.max_voxels = (uint64_t)1 << 30;
    vxt__init_sized(o, size, &d, sizeof d);
}

static double normalized(vxt_voxel_type ty, const uint8_t *p, int big) {
    uint8_t b[4];
    size_t w = ty == VXT_VOXEL_U8 ? 1 : ty == VXT_VOXEL_F32 ? 4 : 2;
    for (size_t i = 0; i < w; i++)
        b[i] = big ? p[w - 1 - i] : p[i];
    switch (ty) {
    case VXT_VOXEL_U8: return b[0] / 255.0;
    case VXT_VOXEL_U16: return vxt__rd16(b) / 65535.0;
    case VXT_VOXEL_I16: {
        int16_t v = (int16_t)vxt__rd16(b);
        return v > 0 ? v / 32767.0 : 0.0;
    }
    case VXT_VOXEL_F32: {
        uint32_t u = vxt__rd32(b);
        float f;
        memcpy(&f, &u, 4);
        return f;
    }
    }
    return 0;
}

size_t vxt__voxel_size(vxt_voxel_type ty) {
    return ty == VXT_VOXEL_U8                             ? 1
           : ty == VXT_VOXEL_F32                          ? 4
           : (ty == VXT_VOXEL_U16 || ty == VXT_VOXEL_I16) ? 2
                                                          : 0;
}

static double transfer(const vxt_volume_options *o, double x) {
    size_t n = o->transfer_count;
    const double *v = o->transfer_values, *e = o->transfer_extinction;
    if (n < 2) return x;
    if (x <= v[0]) return e[0];
    if (x >= v[n - 1]) return e[n - 1];
    size_t i = 1;
    while (v[i] < x)
        i++;
    double w = (x - v[i - 1]) / (v[i] - v[i - 1]);
    return e[i - 1] + w * (e[i] - e[i - 1]);
}

vxt_result vxt__volume_check_dims(const uint32_t dims[3], vxt_voxel_type type, const vxt_volume_options *o,
                                  uint64_t *bytes, vxt_diag *diag) {
    VXT__FAIL_IF(!vxt__voxel_size(type), diag, VXT_ERR_INVALID_ARG, "voxel type %d: unknown", (int)type);
    uint64_t n = 1;
    for (int a = 0; a < 3; a++) {
        uint32_t least = o->filter == VXT_FILTER_NEAREST ? 1 : 2;
        VXT__FAIL_IF(dims[a] < least, diag, VXT_ERR_INVALID_ARG, "dims[%d] = %u: expected at least %u", a,
                     dims[a], least);
        if (!vxt__mul_u64(n, dims[a], &n)) n = UINT64_MAX;
    }
    VXT__FAIL_IF(n > o->max_voxels, diag, VXT_ERR_LIMIT, "%u x %u x %u = %llu voxels exceeds max_voxels %llu",
                 dims[0], dims[1], dims[2], (unsigned long long)n, (unsigned long long)o->max_voxels);
    VXT__FAIL_IF(n > SIZE_MAX / sizeof(float), diag, VXT_ERR_NOMEM, "%llu voxels do not fit in memory",
                 (unsigned long long)n);
    *bytes = n * vxt__voxel_size(type);
    return VXT_OK;
}

vxt_result vxt__volume_options(const vxt_volume_options *in, vxt_volume_options *o, vxt_diag *diag) {
    vxt_volume_options_init(o);
    if (in) {
        VXT__FAIL_IF(in->struct_size < sizeof(size_t), diag, VXT_ERR_INVALID_ARG,
                     "volume options: struct_size not set");
        memcpy(o, in, in->struct_size < sizeof *o ? in->struct_size : sizeof *o);
    }
    VXT__FAIL_IF(!(o->scale >= 0) || !isfinite(o->scale), diag, VXT_ERR_INVALID_ARG,
                 "scale = %g: expected a finite value >= 0", o->scale);
    VXT__FAIL_IF(o->filter != VXT_FILTER_TRILINEAR && o->filter != VXT_FILTER_NEAREST, diag,
                 VXT_ERR_INVALID_ARG, "filter = %d: unknown", (int)o->filter);
    VXT__FAIL_IF(o->transfer_count == 1 ||
                     (o->transfer_count && (!o->transfer_values || !o->transfer_extinction)),
                 diag, VXT_ERR_INVALID_ARG, "transfer: needs at least 2 points");
    for (size_t i = 0; i < o->transfer_count; i++) {
        VXT__FAIL_IF(!isfinite(o->transfer_values[i]) || !(o->transfer_extinction[i] >= 0) ||
                         !isfinite(o->transfer_extinction[i]) ||
                         (i && !(o->transfer_values[i] > o->transfer_values[i - 1])),
                     diag, VXT_ERR_INVALID_ARG,
                     "transfer point %zu: values must increase and extinctions be finite and >= 0", i);
    }
    return VXT_OK;
}

vxt_result vxt_volume_create(const uint32_t dims[3], vxt_voxel_type type, int big_endian, const void *data,
                             size_t size, const double spacing[3], const double origin[3],
                             const vxt_volume_options *opt, vxt_volume **out, vxt_diag *diag) {
    VXT__FAIL_IF(!out, diag, VXT_ERR_INVALID_ARG, "out is NULL");
    *out = NULL;
    VXT__FAIL_IF(!dims || !data || !spacing, diag, VXT_ERR_INVALID_ARG, "dims, data or spacing is NULL");
    vxt_volume_options o;
    vxt_result r = vxt__volume_options(opt, &o, diag);
    uint64_t bytes = 0;
    if (r == VXT_OK) r = vxt__volume_check_dims(dims, type, &o, &bytes, diag);
    if (r != VXT_OK) return r;
    VXT__FAIL_IF(size != bytes, diag, VXT_ERR_INVALID_ARG,
                 "%u x %u x %u voxels of %zu bytes need %llu bytes, got %zu", dims[0], dims[1], dims[2],
                 vxt__voxel_size(type), (unsigned long long)bytes, size);
    for (int a = 0; a < 3; a++) {
        VXT__FAIL_IF(!(spacing[a] > 0) || !isfinite(spacing[a]), diag, VXT_ERR_INVALID_ARG,
                     "spacing[%d] = %g: expected > 0", a, spacing[a]);
        VXT__FAIL_IF(origin && !isfinite(origin[a]), diag, VXT_ERR_INVALID_ARG, "origin[%d]: not finite", a);
    }
    vxt_volume *v = vxt__calloc(o.alloc, 1, sizeof *v);
    VXT__FAIL_IF(!v, diag, VXT_ERR_NOMEM, "out of memory");
    if (o.alloc) {
        v->alloc = *o.alloc;
        v->ap = &v->alloc;
    }
    size_t n = (size_t)dims[0] * dims[1] * dims[2];
    v->filter = o.filter;
    for (int a = 0; a < 3; a++) {
        v->dims[a] = dims[a];
        v->sp[a] = spacing[a];
        v->org[a] = origin ? origin[a] : 0;
    }
    v->val = vxt__malloc(v->ap, n * sizeof(float));
    if (!v->val) {
        vxt_volume_free(v);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for %zu voxels", n);
    }
    size_t w = vxt__voxel_size(type);
    const uint8_t *p = data;
    for (size_t i = 0; i < n; i++) {
        double x = normalized(type, p + i * w, big_endian);
        if (!isfinite(x)) {
            vxt_volume_free(v);
            return vxt__fail(diag, VXT_ERR_CORRUPT, "voxel %zu (%zu, %zu, %zu): value is not finite", i,
                             i % dims[0], i / dims[0] % dims[1], i / ((size_t)dims[0] * dims[1]));
        }
        double dv = o.scale * transfer(&o, x);
        v->val[i] = dv > 0 ? (float)dv : 0.0f; /* negative extinction is not a medium */
    }
    r = vxt__volume_finish(v, diag);
    if (r != VXT_OK) {
        vxt_volume_free(v);
        return r;
    }
    *out = v;
    return VXT_OK;
}

void vxt_volume_free(vxt_volume *v) {
    if (!v) return;
    const vxt_allocator *a = v->ap;
    vxt_allocator copy;
    if (a) {
        copy = *a;
        a = &copy;
    }
    vxt__free(a, v->val);
    vxt__free(a, v->brick);
    vxt__free(a, v);
}

/* The cell grid the field is piecewise over: trilinear cells join voxel
 * centres; nearest cells surround them. */
static void cell_grid(const vxt_volume *v, uint32_t nc[3], double g0[3]) {
    for (int a = 0; a < 3; a++) {
        int nearest = v->filter == VXT_FILTER_NEAREST;
        nc[a] = nearest ? v->dims[a] : v->dims[a] - 1;
        g0[a] = nearest ? v->org[a] - 0.5 * v->sp[a] : v->org[a];
    }
}

vxt_result vxt__volume_finish(vxt_volume *v, vxt_diag *diag) {
    uint32_t nc[3];
    double g0[3];
    cell_grid(v, nc, g0);
    size_t nb = 1;
    for (int a = 0; a < 3; a++) {
        v->nb[a] = (nc[a] + BRICK - 1) / BRICK;
        nb *= v->nb[a];
    }
    v->brick = vxt__calloc(v->ap, nb, sizeof(float));
    VXT__FAIL_IF(!v->brick, diag, VXT_ERR_NOMEM, "out of memory for the brick grid");
    int lin = v->filter == VXT_FILTER_TRILINEAR;
    size_t sx = v->dims[0], sxy = (size_t)v->dims[0] * v->dims[1];
    v->vmax = 0;
    for (int a = 0; a < 3; a++) {
        v->nz_lo[a] = UINT32_MAX;
        v->nz_hi[a] = 0;
    }
    for (uint32_t k = 0; k < v->dims[2]; k++)
        for (uint32_t j = 0; j < v->dims[1]; j++)
            for (uint32_t i = 0; i < v->dims[0]; i++) {
                float x = v->val[i + j * sx + k * sxy];
                if (x <= 0) continue;
                uint32_t ijk[3] = {i, j, k};
                for (int a = 0; a < 3; a++) {
                    if (ijk[a] < v->nz_lo[a]) v->nz_lo[a] = ijk[a];
                    if (ijk[a] > v->nz_hi[a]) v->nz_hi[a] = ijk[a];
                }
                if (x > v->vmax) v->vmax = x;
                /* a voxel touches the cells on both sides of it (trilinear) */
                uint32_t b0[3], b1[3];
                for (int a = 0; a < 3; a++) {
                    uint32_t c0 = lin && ijk[a] > 0 ? ijk[a] - 1 : ijk[a];
                    uint32_t c1 = lin ? (ijk[a] < nc[a] ? ijk[a] : nc[a] - 1) : ijk[a];
                    b0[a] = c0 / BRICK;
                    b1[a] = c1 / BRICK;
                }
                for (uint32_t bz = b0[2]; bz <= b1[2]; bz++)
                    for (uint32_t by = b0[1]; by <= b1[1]; by++)
                        for (uint32_t bx = b0[0]; bx <= b1[0]; bx++) {
                            float *m = &v->brick[bx + v->nb[0] * (by + (size_t)v->nb[1] * bz)];
                            if (x > *m) *m = x;
                        }
            }
    return VXT_OK;
}

void vxt_volume_grid(const vxt_volume *v, uint32_t dims[3], double spacing[3], double origin[3]) {
    for (int a = 0; a < 3; a++) {
        if (!v) {
            if (dims) dims[a] = 0;
            if (spacing) spacing[a] = 0;
            if (origin) origin[a] = 0;
            continue;
        }
        if (dims) dims[a] = v->dims[a];
        if (spacing) spacing[a] = v->sp[a];
        if (origin) origin[a] = v->org[a];
    }
}

static void domain(const vxt_volume *v, double lo[3], double hi[3]) {
    uint32_t nc[3];
    double g0[3];
    cell_grid(v, nc, g0);
    for (int a = 0; a < 3; a++) {
        lo[a] = g0[a];
        hi[a] = g0[a] + nc[a] * v->sp[a];
    }
}

int vxt_volume_bounds(const vxt_volume *v, double lo[3], double hi[3]) {
    if (!v) {
        memset(lo, 0, 3 * sizeof *lo);
        memset(hi, 0, 3 * sizeof *hi);
        return 0;
    }
    if (v->vmax <= 0) {
        domain(v, lo, hi);
        return 0;
    }
    for (int a = 0; a < 3; a++) {
        /* one voxel of padding: the field reaches zero exactly there */
        double pad = v->filter == VXT_FILTER_NEAREST ? 0.5 : 1.0;
        lo[a] = v->org[a] + ((double)v->nz_lo[a] - pad) * v->sp[a];
        hi[a] = v->org[a] + ((double)v->nz_hi[a] + pad) * v->sp[a];
    }
    return 1;
}

void vxt__volume_set_transform(vxt_volume *v, const double m[12]) {
    memcpy(v->o2w, m, sizeof v->o2w);
    v->has_o2w = 1;
}

int vxt_volume_transform(const vxt_volume *v, double m[12]) {
    static const double id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    memcpy(m, v && v->has_o2w ? v->o2w : id, sizeof id);
    return v && v->has_o2w;
}

double vxt_volume_max_density(const vxt_volume *v) {
    return v ? v->vmax : 0;
}

double vxt_volume_density(const vxt_volume *v, const double p[3]) {
    size_t sx = v->dims[0], sxy = (size_t)v->dims[0] * v->dims[1];
    if (v->filter == VXT_FILTER_NEAREST) {
        size_t idx[3];
        for (int a = 0; a < 3; a++) {
            double x = (p[a] - v->org[a]) / v->sp[a] + 0.5;
            if (!(x >= 0) || x > v->dims[a]) return 0;
            size_t i = (size_t)x;
            idx[a] = i >= v->dims[a] ? v->dims[a] - 1 : i;
        }
        return v->val[idx[0] + idx[1] * sx + idx[2] * sxy];
    }
    size_t i[3];
    double f[3];
    for (int a = 0; a < 3; a++) {
        double x = (p[a] - v->org[a]) / v->sp[a];
        if (!(x >= 0) || x > v->dims[a] - 1) return 0;
        size_t c = (size_t)x;
        if (c > v->dims[a] - 2) c = v->dims[a] - 2;
        i[a] = c;
        f[a] = x - (double)c;
    }
    const float *q = v->val + i[0] + i[1] * sx + i[2] * sxy;
    double c00 = q[0] + f[0] * ((double)q[1] - q[0]), c10 = q[sx] + f[0] * ((double)q[sx + 1] - q[sx]);
    double c01 = q[sxy] + f[0] * ((double)q[sxy + 1] - q[sxy]),
           c11 = q[sxy + sx] + f[0] * ((double)q[sxy + sx + 1] - q[sxy + sx]);
    double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
    return c0 + f[2] * (c1 - c0);
}

/* Visit the cells of a uniform grid (nc cells of size h from g0) that the ray
 * crosses for t in [t0, t1], calling fn(ctx, cell, ta, tb). */
typedef void (*cell_fn)(void *ctx, const uint32_t c[3], double ta, double tb);

static void dda(const uint32_t nc[3], const double g0[3], const double h[3], const double o[3],
                const double d[3], double t0, double t1, cell_fn fn, void *ctx) {
    if (!(t1 > t0)) return;
    uint32_t c[3];
    int step[3];
    double tnext[3], tdelta[3];
    double tm = t0 + 1e-9 * (t1 - t0); /* a point just inside decides the first cell */
    for (int a = 0; a < 3; a++) {
        double x = (o[a] + tm * d[a] - g0[a]) / h[a];
        /* clamped before the conversion: a point rounding far outside (or NaN) is no long */
        c[a] = x >= 1 ? (x < (double)nc[a] ? (uint32_t)x : nc[a] - 1) : 0;
        if (d[a] > 0) {
            step[a] = 1;
            tnext[a] = (g0[a] + ((double)c[a] + 1) * h[a] - o[a]) / d[a];
            tdelta[a] = h[a] / d[a];
        } else if (d[a] < 0) {
            step[a] = -1;
            tnext[a] = (g0[a] + (double)c[a] * h[a] - o[a]) / d[a];
            tdelta[a] = -h[a] / d[a];
        } else {
            step[a] = 0;
            tnext[a] = INFINITY;
            tdelta[a] = INFINITY;
        }
    }
    double t = t0;
    for (;;) {
        int a = tnext[0] < tnext[1] ? (tnext[0] < tnext[2] ? 0 : 2) : (tnext[1] < tnext[2] ? 1 : 2);
        double tn = tnext[a] < t1 ? tnext[a] : t1;
        if (tn > t) fn(ctx, c, t, tn);
        if (tn >= t1) return;
        t = tn;
        long ni = (long)c[a] + step[a];
        if (ni < 0 || ni >= (long)nc[a]) return;
        c[a] = (uint32_t)ni;
        tnext[a] += tdelta[a];
    }
}

typedef struct walk {
    const vxt_volume *v;
    const double *o, *d;
    uint32_t nc[3];
    double g0[3], sum;
} walk;

static void cell_trilinear(void *ctx, const uint32_t c[3], double ta, double tb) {
    walk *w = ctx;
    const vxt_volume *v = w->v;
    size_t sx = v->dims[0], sxy = (size_t)v->dims[0] * v->dims[1];
    const float *q = v->val + c[0] + c[1] * sx + c[2] * sxy;
    double half = 0.5 * (tb - ta), mid = 0.5 * (ta + tb), s = 0;
    static const double g = 0.57735026918962576451; /* 1/sqrt(3) */
    for (int k = -1; k <= 1; k += 2) {
        double t = mid + k * g * half, f[3];
        for (int a = 0; a < 3; a++) {
            double x = (w->o[a] + t * w->d[a] - w->g0[a]) / v->sp[a] - c[a];
            f[a] = x < 0 ? 0 : x > 1 ? 1 : x;
        }
        double c00 = q[0] + f[0] * ((double)q[1] - q[0]), c10 = q[sx] + f[0] * ((double)q[sx + 1] - q[sx]);
        double c01 = q[sxy] + f[0] * ((double)q[sxy + 1] - q[sxy]),
               c11 = q[sxy + sx] + f[0] * ((double)q[sxy + sx + 1] - q[sxy + sx]);
        double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
        s += c0 + f[2] * (c1 - c0);
    }
    w->sum += s * half;
}

static void cell_nearest(void *ctx, const uint32_t c[3], double ta, double tb) {
    walk *w = ctx;
    const vxt_volume *v = w->v;
    w->sum += v->val[c[0] + c[1] * (size_t)v->dims[0] + c[2] * (size_t)v->dims[0] * v->dims[1]] * (tb - ta);
}

static void brick_visit(void *ctx, const uint32_t b[3], double ta, double tb) {
    walk *w = ctx;
    const vxt_volume *v = w->v;
    if (v->brick[b[0] + v->nb[0] * (b[1] + (size_t)v->nb[1] * b[2])] <= 0) return; /* empty: skip */
    /* [ta, tb] lies inside this brick, so a walk of the global cell grid over it
     * visits only this brick's cells */
    dda(w->nc, w->g0, v->sp, w->o, w->d, ta, tb,
        v->filter == VXT_FILTER_NEAREST ? cell_nearest : cell_trilinear, w);
}

double vxt_volume_integrate(const vxt_volume *v, const double o[3], const double d[3], double t0, double t1) {
    double lo[3], hi[3], c0, c1;
    domain(v, lo, hi);
    if (!vxt__clip_box(lo, hi, o, d, &c0, &c1)) return 0;
    if (c0 > t0) t0 = c0;
    if (c1 < t1) t1 = c1;
    if (!(t1 > t0)) return 0;
    walk w = {v, o, d, {0, 0, 0}, {0, 0, 0}, 0};
    cell_grid(v, w.nc, w.g0);
    double bh[3];
    for (int a = 0; a < 3; a++)
        bh[a] = BRICK * v->sp[a];
    dda(v->nb, w.g0, bh, o, d, t0, t1, brick_visit, &w);
    return w.sum;
}

/* Trilinear samples at h apart from voxel position p (voxel units), advanced
 * incrementally: the baseline's inner loop, as tight as a renderer's. */
static double march_trilinear(const vxt_volume *v, double p[3], const double dp[3], long steps) {
    const size_t sx = v->dims[0], sxy = (size_t)v->dims[0] * v->dims[1];
    const double mx = v->dims[0] - 1, my = v->dims[1] - 1, mz = v->dims[2] - 1;
    const int cx = (int)v->dims[0] - 2, cy = (int)v->dims[1] - 2, cz = (int)v->dims[2] - 2;
    const float *val = v->val;
    double sum = 0;
    for (long i = 0; i < steps; i++) {
        double x = p[0], y = p[1], z = p[2];
        p[0] += dp[0];
        p[1] += dp[1];
        p[2] += dp[2];
        if (!(x >= 0 && y >= 0 && z >= 0) || x > mx || y > my || z > mz) continue;
        int ix = (int)x, iy = (int)y, iz = (int)z;
        ix = ix > cx ? cx : ix;
        iy = iy > cy ? cy : iy;
        iz = iz > cz ? cz : iz;
        double fx = x - ix, fy = y - iy, fz = z - iz;
        const float *q = val + ix + iy * sx + iz * sxy;
        double c00 = q[0] + fx * ((double)q[1] - q[0]), c10 = q[sx] + fx * ((double)q[sx + 1] - q[sx]);
        double c01 = q[sxy] + fx * ((double)q[sxy + 1] - q[sxy]),
               c11 = q[sxy + sx] + fx * ((double)q[sxy + sx + 1] - q[sxy + sx]);
        double c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
        sum += c0 + fz * (c1 - c0);
    }
    return sum;
}

double vxt_volume_march(const vxt_volume *v, const double o[3], const double d[3], double t0, double t1,
                        double step) {
    double lo[3], hi[3], c0, c1;
    domain(v, lo, hi);
    if (!(step > 0) || !vxt__clip_box(lo, hi, o, d, &c0, &c1)) return 0;
    if (c0 > t0) t0 = c0;
    if (c1 < t1) t1 = c1;
    if (!(t1 > t0)) return 0;
    double len = t1 - t0, n = ceil(len / step);
    long steps = n < 1 ? 1 : n > 1e9 ? 1000000000L : (long)n;
    double h = len / (double)steps, sum = 0;
    if (v->filter == VXT_FILTER_NEAREST || v->dims[0] < 2 || v->dims[1] < 2 || v->dims[2] < 2) {
        for (long i = 0; i < steps; i++) {
            double t = t0 + (i + 0.5) * h, p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
            sum += vxt_volume_density(v, p);
        }
        return sum * h;
    }
    double p[3], dp[3];
    for (int a = 0; a < 3; a++) {
        p[a] = (o[a] + (t0 + 0.5 * h) * d[a] - v->org[a]) / v->sp[a];
        dp[a] = h * d[a] / v->sp[a];
    }
    return march_trilinear(v, p, dp, steps) * h;
}

static double vol_density(void *u, const double p[3]) {
    return vxt_volume_density(u, p);
}
static double vol_integrate(void *u, const double o[3], const double d[3], double t0, double t1) {
    return vxt_volume_integrate(u, o, d, t0, t1);
}

void vxt_source_from_volume_sized(const vxt_volume *v, vxt_source *out, size_t size) {
    vxt_source d;
    memset(&d, 0, sizeof d);
    vxt_volume_bounds(v, d.box_min, d.box_max);
    d.density = vol_density;
    d.integrate = vol_integrate;
    d.user = (void *)v;
    vxt__init_sized(out, size, &d, sizeof d);
}
