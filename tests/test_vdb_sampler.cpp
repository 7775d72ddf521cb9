// libvxt's OpenVDB import against OpenVDB itself: grids written by OpenVDB's
// Python module (tests/vdb_grids.py: per-axis voxel sizes, a rotated transform,
// tiles, two grids stored as half) are loaded with vxt_volume_load_vdb, and the
// field must equal openvdb::tools::BoxSampler at random world points (including
// the border voxel where the sampler ramps to the background), and the exact
// line integrals a fine march of that sampler, to 1e-6 relative.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "vxt.h"

static int failures;
#define CHECK(c)                                                                                             \
    do {                                                                                                     \
        if (!(c)) {                                                                                          \
            std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #c);                       \
            failures++;                                                                                      \
        }                                                                                                    \
    } while (0)

static double uniform(uint64_t *s) {
    return vxt_random_uniform(s);
}

// world -> the volume's object space (the inverse of its rigid transform)
static void to_object(const double m[12], const openvdb::Vec3d &w, double p[3]) {
    double d[3] = {w[0] - m[3], w[1] - m[7], w[2] - m[11]};
    for (int a = 0; a < 3; a++) // orthonormal rotation: the inverse is the transpose
        p[a] = m[a] * d[0] + m[4 + a] * d[1] + m[8 + a] * d[2];
}

static void check_file(const std::string &dir, const char *file, const char *grid) {
    std::string path = dir + "/" + file;
    vxt_volume *v = nullptr;
    vxt_diag d;
    vxt_result r = vxt_volume_load_vdb(path.c_str(), grid, nullptr, &v, &d);
    if (r != VXT_OK) std::fprintf(stderr, "%s: %s\n", file, d.message);
    CHECK(r == VXT_OK);
    if (!v) return;
    openvdb::io::File f(path);
    f.open(false);
    openvdb::FloatGrid::Ptr g = openvdb::gridPtrCast<openvdb::FloatGrid>(f.readGrid(grid));
    f.close();
    const openvdb::math::Transform &xf = g->transform();
    openvdb::FloatGrid::ConstAccessor acc = g->getConstAccessor();
    double m[12];
    vxt_volume_transform(v, m);
    openvdb::CoordBBox bb = g->evalActiveVoxelBoundingBox();
    bb.expand(2); // beyond the ramp: both must be 0 there
    uint64_t rng = 9;
    double worst = 0, vmax = 0;
    for (int i = 0; i < 20000; i++) {
        openvdb::Vec3d ix;
        for (int a = 0; a < 3; a++)
            ix[a] = bb.min()[a] + uniform(&rng) * (bb.max()[a] - bb.min()[a]);
        openvdb::Vec3d w = xf.indexToWorld(ix);
        double want = openvdb::tools::BoxSampler::sample(acc, ix), p[3];
        to_object(m, w, p);
        double got = vxt_volume_density(v, p);
        worst = std::fmax(worst, std::fabs(got - want));
        vmax = std::fmax(vmax, std::fabs(want));
    }
    std::printf("%s '%s': field vs BoxSampler at 20000 points: worst |diff| %.3g (max %.3g)\n", file, grid,
                worst, vmax);
    CHECK(worst <= 1e-6 * vmax);
    // line integrals: vxt's exact integral against a midpoint march of BoxSampler
    double lo[3], hi[3];
    vxt_volume_bounds(v, lo, hi);
    double wrel = 0;
    for (int i = 0; i < 8; i++) {
        double o[3], dd[3];
        vxt_random_line(&rng, lo, hi, o, dd);
        double exact = vxt_volume_integrate(v, o, dd, 0, INFINITY);
        // the same line in world space: object -> world through the transform
        openvdb::Vec3d ow, dw;
        for (int r2 = 0; r2 < 3; r2++) {
            ow[r2] = m[4 * r2] * o[0] + m[4 * r2 + 1] * o[1] + m[4 * r2 + 2] * o[2] + m[4 * r2 + 3];
            dw[r2] = m[4 * r2] * dd[0] + m[4 * r2 + 1] * dd[1] + m[4 * r2 + 2] * dd[2];
        }
        double len = 4 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                   (hi[2] - lo[2]) * (hi[2] - lo[2])),
               sum = 0;
        const long steps = 400000;
        double h = len / steps;
        for (long k = 0; k < steps; k++) {
            openvdb::Vec3d pw = ow + dw * ((k + 0.5) * h);
            sum += openvdb::tools::BoxSampler::sample(acc, xf.worldToIndex(pw));
        }
        sum *= h;
        wrel = std::fmax(wrel, std::fabs(exact - sum) / (sum + 1e-3));
    }
    std::printf("%s '%s': exact integrals vs a BoxSampler march: worst relative %.3g\n", file, grid, wrel);
    CHECK(wrel <= 1e-6);
    vxt_source src;
    vxt_source_from_volume(v, &src);
    vxt_bake_options bo;
    vxt_bake_options_init(&bo);
    bo.cells = 4;
    vxt_texture *t = nullptr;
    CHECK(vxt_bake(&src, &bo, &t, nullptr) == VXT_OK);
    vxt_texture_free(t);
    vxt_volume_free(v);
}

int main(int argc, char **argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: test_vdb_sampler DIR PYTHON\n");
        return 2;
    }
    std::string dir = argv[1];
    std::string cmd = std::string(argv[2]) + " -c 'import pyopenvdb' 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) {
        std::printf("SKIP: %s has no pyopenvdb (Debian python3-openvdb)\n", argv[2]);
        return std::getenv("CI") ? 1 : 0; // CI installs it (scripts/deps.sh): missing there is a failure
    }
    cmd = std::string(argv[2]) + " " + VXT_SOURCE_DIR "/tests/vdb_grids.py " + dir;
    if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "vdb_grids.py failed\n");
        return 1;
    }
    openvdb::initialize();
    check_file(dir, "aniso.vdb", "density");
    check_file(dir, "rotated.vdb", "density");
    check_file(dir, "tiles.vdb", "density");
    check_file(dir, "two-half.vdb", "density");
    check_file(dir, "two-half.vdb", "temperature");
    // refusals name the grid and the reason
    vxt_volume *v = nullptr;
    vxt_diag d;
    CHECK(vxt_volume_load_vdb((dir + "/shear.vdb").c_str(), nullptr, nullptr, &v, &d) == VXT_ERR_UNSUPPORTED);
    CHECK(std::strstr(d.message, "orthogonal") != nullptr);
    CHECK(vxt_volume_load_vdb((dir + "/aniso.vdb").c_str(), "nope", nullptr, &v, &d) == VXT_ERR_CORRUPT);
    CHECK(std::strstr(d.message, "'density'") != nullptr);
    std::printf("refused: %s\n", d.message);
    if (failures) std::fprintf(stderr, "test_vdb_sampler: %d check(s) failed\n", failures);
    return failures ? 1 : 0;
}
