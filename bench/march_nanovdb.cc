// The peer a user would pick (bench/march.h): the grid as a NanoVDB FloatGrid,
// marched as NanoVDB's own examples march a fog volume -- TreeMarcher's HDDA
// over the active leaves, a cached ReadAccessor and its trilinear sampler --
// on the dense march's step lattice, so both see the same discretization.
#include "march.h"

#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridBuilder.h>
#include <nanovdb/util/HDDA.h>
#include <nanovdb/util/Ray.h>
#include <nanovdb/util/SampleFromVoxels.h>

#include <cmath>

struct march_nano {
    nanovdb::GridHandle<nanovdb::HostBuffer> handle;
    const nanovdb::FloatGrid *grid;
    march_dense dom; // the domain and lattice rule only (no values)
};

extern "C" int march_nano_available(void) {
    return 1;
}

extern "C" march_nano *march_nano_create(const march_dense *g) {
    nanovdb::GridBuilder<float> builder(0.f, nanovdb::GridClass::FogVolume);
    const size_t sx = g->n[0], sxy = (size_t)g->n[0] * g->n[1];
    auto acc = builder.getAccessor();
    // Active where the trilinear field can be nonzero: a voxel and the seven
    // below it, so the leaves HDDA walks hold every sample that reads a value
    // (active at the values alone, a leaf's lower face loses up to 0.13 in T).
    for (uint32_t z = 0; z < g->n[2]; z++)
        for (uint32_t y = 0; y < g->n[1]; y++)
            for (uint32_t x = 0; x < g->n[0]; x++) {
                float v = g->v[x + y * sx + z * sxy];
                if (v == 0) continue;
                for (int c = 7; c >= 0; c--) {
                    int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
                    if ((dx && !x) || (dy && !y) || (dz && !z)) continue;
                    nanovdb::Coord ijk((int)x - dx, (int)y - dy, (int)z - dz);
                    float w = g->v[(x - dx) + (y - dy) * sx + (z - dz) * sxy];
                    acc.setValue(ijk, w);
                }
            }
    march_nano *m = new march_nano;
    m->handle = builder.getHandle<>(1.0, nanovdb::Vec3d(0), "density");
    m->grid = m->handle.grid<float>();
    m->dom = *g;
    m->dom.v = nullptr;
    m->dom.empty = nullptr;
    if (!m->grid) {
        delete m;
        return nullptr;
    }
    return m;
}

extern "C" void march_nano_free(march_nano *m) {
    delete m;
}

extern "C" size_t march_nano_bytes(const march_nano *m) {
    return m->handle.size();
}

extern "C" double march_nano_tau(const march_nano *m, const double o[3], const double d[3], double step) {
    double t0, h;
    long steps;
    const march_dense *g = &m->dom;
    if (!march_dense_lattice(g, o, d, step, &t0, &h, &steps)) return 0; /* the dense march's lattice */
    using RayT = nanovdb::Ray<float>;
    using Vec3T = nanovdb::Vec3<float>;
    // index space: voxel i at index i; the ray's time stays world distance
    Vec3T eye((float)((o[0] - g->org[0]) / g->sp[0]), (float)((o[1] - g->org[1]) / g->sp[1]),
              (float)((o[2] - g->org[2]) / g->sp[2]));
    Vec3T dir((float)(d[0] / g->sp[0]), (float)(d[1] / g->sp[1]), (float)(d[2] / g->sp[2]));
    RayT ray(eye, dir, (float)t0, (float)(t0 + h * (double)steps));
    auto acc = m->grid->getAccessor();
    auto sampler = nanovdb::createSampler<1, decltype(acc), true>(acc);
    nanovdb::TreeMarcher<nanovdb::NanoLeaf<float>, RayT, decltype(acc)> marcher(acc);
    if (!marcher.init(ray)) return 0;
    const nanovdb::NanoLeaf<float> *node = nullptr;
    float s0, s1, sum = 0;
    while (marcher.step(&node, s0, s1)) {
        // the lattice samples t0 + (i + 1/2) h inside [s0, s1)
        long i = (long)std::ceil((s0 - t0) / h - 0.5), end = (long)std::ceil((s1 - t0) / h - 0.5);
        if (i < 0) i = 0;
        if (end > steps) end = steps;
        for (; i < end; i++) {
            float t = (float)(t0 + ((double)i + 0.5) * h);
            sum += sampler(ray(t));
        }
    }
    return sum * h;
}
