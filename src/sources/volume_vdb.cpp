// OpenVDB import (optional: built when libopenvdb-dev is found).  A float (or
// double) grid is densified over its active voxels' bounding box grown by one
// voxel, so that the trilinear field ramps to the background across the border
// voxel exactly as OpenVDB's BoxSampler does (tiles included: they are active
// values).  Any linear transform with orthogonal axes is kept: per-axis voxel
// sizes become the spacings, and a rotation (with the translation) becomes the
// volume's object-to-world map; a sheared index space is refused.
#include <openvdb/openvdb.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

extern "C" {
#include "volume.h"
}

extern "C" int vxt_have_openvdb(void) {
    return 1;
}

namespace {

// The names of the scalar grids in a file, for messages.
std::string grid_names(openvdb::io::File &file) {
    std::string s;
    openvdb::GridPtrVecPtr grids = file.readAllGridMetadata();
    for (auto &g : *grids) {
        if (!s.empty()) s += ", ";
        s += "'" + g->getName() + "' (" + g->valueType() + ")";
    }
    return s.empty() ? "none" : s;
}

bool scalar(const openvdb::GridBase::Ptr &g) {
    return g->isType<openvdb::FloatGrid>() || g->isType<openvdb::DoubleGrid>();
}

// The grid `name`, or the file's first scalar grid.
vxt_result pick_grid(openvdb::io::File &file, const char *path, const char *name, openvdb::GridBase::Ptr &out,
                     vxt_diag *diag) {
    if (name && *name) {
        if (!file.hasGrid(name))
            return vxt__fail(diag, VXT_ERR_CORRUPT, "%s: no grid named '%s' (the file has %s)", path, name,
                             grid_names(file).c_str());
        out = file.readGrid(name);
        if (!scalar(out))
            return vxt__fail(diag, VXT_ERR_UNSUPPORTED, "%s: grid '%s' holds %s values, not float or double",
                             path, name, out->valueType().c_str());
        return VXT_OK;
    }
    openvdb::GridPtrVecPtr grids = file.getGrids();
    for (auto &g : *grids)
        if (scalar(g)) {
            out = g;
            return VXT_OK;
        }
    return vxt__fail(diag, VXT_ERR_UNSUPPORTED, "%s: no float or double grid in the file (it has %s)", path,
                     grid_names(file).c_str());
}

// The index-to-world map as spacings, a rotation and a translation; false if
// the index axes are not orthogonal in world space.
bool split_transform(const openvdb::math::Transform &xf, double spacing[3], double rot[9], double origin[3],
                     bool *rotated) {
    openvdb::Vec3d o = xf.indexToWorld(openvdb::Vec3d(0, 0, 0)), col[3];
    for (int a = 0; a < 3; a++) {
        openvdb::Vec3d e(0, 0, 0);
        e[a] = 1;
        col[a] = xf.indexToWorld(e) - o;
        spacing[a] = col[a].length();
        if (!(spacing[a] > 0) || !std::isfinite(spacing[a])) return false;
    }
    for (int a = 0; a < 3; a++)
        for (int b = a + 1; b < 3; b++)
            if (std::fabs(col[a].dot(col[b])) > 1e-9 * spacing[a] * spacing[b]) return false;
    *rotated = false;
    for (int a = 0; a < 3; a++) {
        origin[a] = o[a];
        for (int r = 0; r < 3; r++) {
            rot[3 * r + a] = col[a][r] / spacing[a]; // column a: index axis a's world direction
            if ((r == a && col[a][r] < 0) || (r != a && col[a][r] != 0)) *rotated = true;
        }
    }
    return true;
}

template <typename GridT>
vxt_result densify(const GridT &grid, const openvdb::CoordBBox &bb, std::vector<float> &dense) {
    typename GridT::ConstAccessor acc = grid.getConstAccessor();
    size_t i = 0;
    for (int z = bb.min().z(); z <= bb.max().z(); z++)
        for (int y = bb.min().y(); y <= bb.max().y(); y++)
            for (int x = bb.min().x(); x <= bb.max().x(); x++)
                dense[i++] = (float)acc.getValue(openvdb::Coord(x, y, z));
    return VXT_OK;
}

} // namespace

extern "C" vxt_result vxt_volume_load_vdb(const char *path, const char *grid_name,
                                          const vxt_volume_options *opt, vxt_volume **out, vxt_diag *diag) {
    if (out) *out = NULL;
    if (!path || !out) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "path or out is NULL");
    try {
        openvdb::initialize(); // registers the grid types; idempotent
        openvdb::io::File file(path);
        file.open(false); // no delayed loading: the file is read once, here
        openvdb::GridBase::Ptr base;
        vxt_result r = pick_grid(file, path, grid_name, base, diag);
        file.close();
        if (r != VXT_OK) return r;
        const std::string name = base->getName();
        const openvdb::math::Transform &xf = base->transform();
        double spacing[3], rot[9], origin[3];
        bool rotated = false;
        if (!xf.isLinear() || !split_transform(xf, spacing, rot, origin, &rotated))
            return vxt__fail(diag, VXT_ERR_UNSUPPORTED,
                             "%s: grid '%s': the index-to-world map is not linear with orthogonal axes (a "
                             "frustum or sheared transform)",
                             path, name.c_str());
        openvdb::CoordBBox bb = base->evalActiveVoxelBoundingBox();
        if (bb.empty())
            return vxt__fail(diag, VXT_ERR_CORRUPT, "%s: grid '%s' has no active voxels", path, name.c_str());
        bb.expand(1); // the border voxel the field ramps to the background across
        openvdb::Coord dim = bb.dim();
        uint32_t dims[3] = {(uint32_t)dim.x(), (uint32_t)dim.y(), (uint32_t)dim.z()};
        uint64_t n = (uint64_t)dims[0] * dims[1] * dims[2];
        uint64_t cap = opt && opt->struct_size >= sizeof(size_t) + sizeof(double) * 2 ? opt->max_voxels : 0;
        if (cap == 0) cap = (uint64_t)1 << 30;
        if (n > cap)
            return vxt__fail(diag, VXT_ERR_LIMIT, "%s: %u x %u x %u voxels exceeds max_voxels %llu", path,
                             dims[0], dims[1], dims[2], (unsigned long long)cap);
        std::vector<float> dense((size_t)n);
        double bg;
        if (base->isType<openvdb::FloatGrid>()) {
            const openvdb::FloatGrid &g = *openvdb::gridConstPtrCast<openvdb::FloatGrid>(base);
            densify(g, bb, dense);
            bg = g.background();
        } else {
            const openvdb::DoubleGrid &g = *openvdb::gridConstPtrCast<openvdb::DoubleGrid>(base);
            densify(g, bb, dense);
            bg = g.background();
        }
        if (bg != 0)
            return vxt__fail(diag, VXT_ERR_UNSUPPORTED,
                             "%s: grid '%s' has background %g: a medium is 0 outside its active voxels", path,
                             name.c_str(), bg);
        // object space: index * spacing; the grid's first voxel at the object
        // position of bb.min (world placement kept directly when not rotated)
        double org[3];
        for (int a = 0; a < 3; a++)
            org[a] = bb.min()[a] * spacing[a];
        if (!rotated) {
            openvdb::Vec3d w = xf.indexToWorld(bb.min());
            for (int a = 0; a < 3; a++)
                org[a] = w[a];
        }
        r = vxt_volume_create(dims, VXT_VOXEL_F32, 0, dense.data(), dense.size() * sizeof(float), spacing,
                              org, opt, out, diag);
        if (r == VXT_OK && rotated) {
            double m[12];
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++)
                    m[4 * i + j] = rot[3 * i + j];
                m[4 * i + 3] = origin[i];
            }
            vxt__volume_set_transform(*out, m);
        }
        return r;
    } catch (const std::exception &e) {
        return vxt__fail(diag, VXT_ERR_IO, "%s: OpenVDB: %s", path, e.what());
    } catch (...) {
        return vxt__fail(diag, VXT_ERR_IO, "%s: OpenVDB: unknown error", path);
    }
}
