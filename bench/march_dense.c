/* The dense tight march (bench/march.h): the loop a renderer writes over a
 * float grid, the bar a table lookup has to clear. */
#include "march.h"

#include <math.h>
#include <stdlib.h>

#define BRICK 8

int march_dense_init(march_dense *g, const uint32_t n[3], const double org[3], const double sp[3], float *v) {
    size_t nbt = 1;
    for (int a = 0; a < 3; a++) {
        if (n[a] < 2) return 0;
        g->n[a] = n[a];
        g->org[a] = org[a];
        g->sp[a] = sp[a];
        g->nb[a] = (n[a] - 1 + BRICK - 1) / BRICK; /* bricks of cells */
        nbt *= g->nb[a];
    }
    g->v = v;
    g->empty = malloc(nbt);
    if (!g->empty) return 0;
    size_t sx = n[0], sxy = (size_t)n[0] * n[1];
    for (uint32_t bz = 0; bz < g->nb[2]; bz++)
        for (uint32_t by = 0; by < g->nb[1]; by++)
            for (uint32_t bx = 0; bx < g->nb[0]; bx++) {
                int empty = 1;
                for (uint32_t z = bz * BRICK; z <= bz * BRICK + BRICK && z < n[2] && empty; z++)
                    for (uint32_t y = by * BRICK; y <= by * BRICK + BRICK && y < n[1] && empty; y++)
                        for (uint32_t x = bx * BRICK; x <= bx * BRICK + BRICK && x < n[0]; x++)
                            if (v[x + y * sx + z * sxy] != 0) {
                                empty = 0;
                                break;
                            }
                g->empty[bx + g->nb[0] * (by + (size_t)g->nb[1] * bz)] = (uint8_t)empty;
            }
    return 1;
}

void march_dense_free(march_dense *g) {
    free(g->v);
    free(g->empty);
}

size_t march_dense_bytes(const march_dense *g) {
    return (size_t)g->n[0] * g->n[1] * g->n[2] * sizeof(float);
}

/* The chord of o + t d inside the voxel-centre box [0, n-1] (index space). */
static int clip(const march_dense *g, const double o[3], const double d[3], double *t0, double *t1) {
    double a = -INFINITY, b = INFINITY;
    for (int k = 0; k < 3; k++) {
        double lo = g->org[k], hi = g->org[k] + (g->n[k] - 1) * g->sp[k];
        if (d[k] == 0) {
            if (o[k] < lo || o[k] > hi) return 0;
            continue;
        }
        double ta = (lo - o[k]) / d[k], tb = (hi - o[k]) / d[k];
        if (ta > tb) {
            double s = ta;
            ta = tb;
            tb = s;
        }
        a = ta > a ? ta : a;
        b = tb < b ? tb : b;
    }
    *t0 = a > 0 ? a : 0;
    *t1 = b;
    return *t1 > *t0;
}

long march_dense_brick_exit(float x, float y, float z, float dx, float dy, float dz) {
    const float p[3] = {x, y, z}, dp[3] = {dx, dy, dz};
    float m = INFINITY;
    for (int a = 0; a < 3; a++) {
        float c = floorf(p[a] / BRICK) * BRICK, s;
        if (dp[a] > 0)
            s = (c + BRICK - p[a]) / dp[a];
        else if (dp[a] < 0)
            s = (p[a] - c) / -dp[a];
        else
            continue;
        m = s < m ? s : m;
    }
    return m < 1e9f ? (long)m + 1 : 1000000000L;
}

int march_dense_lattice(const march_dense *g, const double o[3], const double d[3], double step, double *t0,
                        double *h, long *steps) {
    double t1;
    if (!clip(g, o, d, t0, &t1)) return 0;
    double spm = fmin(g->sp[0], fmin(g->sp[1], g->sp[2])), len = t1 - *t0;
    double ns = ceil(len / (step * spm));
    *steps = ns < 1 ? 1 : (long)ns;
    *h = len / (double)*steps;
    return 1;
}

double march_dense_tau(const march_dense *g, const double o[3], const double d[3], double step, int skip) {
    double t0, h;
    long steps;
    if (!march_dense_lattice(g, o, d, step, &t0, &h, &steps)) return 0;
    float x0 = (float)((o[0] + (t0 + 0.5 * h) * d[0] - g->org[0]) / g->sp[0]);
    float y0 = (float)((o[1] + (t0 + 0.5 * h) * d[1] - g->org[1]) / g->sp[1]);
    float z0 = (float)((o[2] + (t0 + 0.5 * h) * d[2] - g->org[2]) / g->sp[2]);
    float dx = (float)(h * d[0] / g->sp[0]), dy = (float)(h * d[1] / g->sp[1]),
          dz = (float)(h * d[2] / g->sp[2]);
    const size_t sx = g->n[0], sxy = (size_t)g->n[0] * g->n[1], bsy = g->nb[0],
                 bsz = (size_t)g->nb[0] * g->nb[1];
    const int cx = (int)g->n[0] - 2, cy = (int)g->n[1] - 2, cz = (int)g->n[2] - 2;
    const float *val = g->v;
    float x = x0, y = y0, z = z0, sum = 0;
    for (long i = 0; i < steps;) {
        int ix = (int)x, iy = (int)y, iz = (int)z;
        ix = ix > cx ? cx : ix < 0 ? 0 : ix;
        iy = iy > cy ? cy : iy < 0 ? 0 : iy;
        iz = iz > cz ? cz : iz < 0 ? 0 : iz;
        if (skip && g->empty[(ix >> 3) + (iy >> 3) * bsy + (iz >> 3) * bsz]) {
            i += march_dense_brick_exit(x, y, z, dx, dy, dz);
            x = x0 + (float)i * dx;
            y = y0 + (float)i * dy;
            z = z0 + (float)i * dz;
            continue;
        }
        float fx = x - (float)ix, fy = y - (float)iy, fz = z - (float)iz;
        const float *q = val + ix + iy * sx + iz * sxy;
        float c00 = q[0] + fx * (q[1] - q[0]), c10 = q[sx] + fx * (q[sx + 1] - q[sx]);
        float c01 = q[sxy] + fx * (q[sxy + 1] - q[sxy]),
              c11 = q[sxy + sx] + fx * (q[sxy + sx + 1] - q[sxy + sx]);
        float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
        sum += c0 + fz * (c1 - c0);
        x += dx;
        y += dy;
        z += dz;
        i++;
    }
    return sum * h;
}
