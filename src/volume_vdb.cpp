// OpenVDB import (optional: built when libopenvdb-dev is found).  A float grid
// is densified over its active voxels' bounding box; voxel centres follow the
// grid's transform, so the volume keeps its world placement.
#include <openvdb/openvdb.h>

#include <cstdio>
#include <exception>
#include <vector>

extern "C" {
#include "internal.h"
}

extern "C" int vxt_have_openvdb(void) {
    return 1;
}

extern "C" vxt_result vxt_volume_load_vdb(const char *path, const char *grid_name,
                                          const vxt_volume_options *opt, vxt_volume **out, vxt_diag *diag) {
    if (out) *out = NULL;
    if (!path || !out) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "path or out is NULL");
    try {
        openvdb::initialize(); // registers the grid types; idempotent
        openvdb::io::File file(path);
        file.open(false); // no delayed loading: the file is read once, here
        openvdb::GridBase::Ptr base;
        if (grid_name && *grid_name) {
            if (!file.hasGrid(grid_name)) {
                file.close();
                return vxt__fail(diag, VXT_ERR_CORRUPT, "%s: no grid named '%s'", path, grid_name);
            }
            base = file.readGrid(grid_name);
        } else {
            openvdb::GridPtrVecPtr grids = file.getGrids();
            for (auto &g : *grids)
                if (g->isType<openvdb::FloatGrid>()) {
                    base = g;
                    break;
                }
            if (!base) {
                file.close();
                return vxt__fail(diag, VXT_ERR_UNSUPPORTED, "%s: no float grid in the file", path);
            }
        }
        file.close();
        openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
        if (!grid)
            return vxt__fail(diag, VXT_ERR_UNSUPPORTED, "%s: grid '%s' is not a float grid", path,
                             base->getName().c_str());
        const openvdb::math::Transform &xf = grid->transform();
        if (!xf.isLinear() || !xf.hasUniformScale())
            return vxt__fail(diag, VXT_ERR_UNSUPPORTED,
                             "%s: only grids with a uniform-scale linear transform", path);
        openvdb::CoordBBox bb = grid->evalActiveVoxelBoundingBox();
        if (bb.empty())
            return vxt__fail(diag, VXT_ERR_CORRUPT, "%s: grid '%s' has no active voxels", path,
                             base->getName().c_str());
        openvdb::Coord dim = bb.dim();
        uint32_t dims[3] = {(uint32_t)dim.x(), (uint32_t)dim.y(), (uint32_t)dim.z()};
        uint64_t n = (uint64_t)dims[0] * dims[1] * dims[2];
        uint64_t cap = opt && opt->struct_size >= sizeof(size_t) + sizeof(double) * 2 ? opt->max_voxels : 0;
        if (cap == 0) cap = (uint64_t)1 << 30;
        if (n > cap)
            return vxt__fail(diag, VXT_ERR_LIMIT, "%s: %u x %u x %u voxels exceeds max_voxels %llu", path,
                             dims[0], dims[1], dims[2], (unsigned long long)cap);
        std::vector<float> dense((size_t)n);
        openvdb::FloatGrid::ConstAccessor acc = grid->getConstAccessor();
        size_t i = 0;
        for (int z = bb.min().z(); z <= bb.max().z(); z++)
            for (int y = bb.min().y(); y <= bb.max().y(); y++)
                for (int x = bb.min().x(); x <= bb.max().x(); x++)
                    dense[i++] = acc.getValue(openvdb::Coord(x, y, z));
        openvdb::Vec3d org = xf.indexToWorld(bb.min());
        double vs = xf.voxelSize()[0];
        double spacing[3] = {vs, vs, vs}, origin[3] = {org.x(), org.y(), org.z()};
        return vxt_volume_create(dims, VXT_VOXEL_F32, 0, dense.data(), dense.size() * sizeof(float), spacing,
                                 origin, opt, out, diag);
    } catch (const std::exception &e) {
        return vxt__fail(diag, VXT_ERR_IO, "%s: OpenVDB: %s", path, e.what());
    } catch (...) {
        return vxt__fail(diag, VXT_ERR_IO, "%s: OpenVDB: unknown error", path);
    }
}
