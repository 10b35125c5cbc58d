// DescribeVdbFile: grid-by-grid summary of a .vdb file (OpenVDB stays in this folder).

#include "mlt/media/vdb_file.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Count.h>

#include "mlt/core/error.h"
#include "mlt/media/vdb_medium.h"
#include "vdb_check.h"
#include "vdb_io.h"

namespace mlt {
namespace {

/// The active value range of a scalar grid, if it is one and has active values.
template <typename GridT>
bool ScalarRange(const openvdb::GridBase& base, VdbGridInfo* info) {
    const auto* grid = dynamic_cast<const GridT*>(&base);
    if (!grid) return false;
    if (grid->tree().activeVoxelCount() > 0) {
        const auto mm = openvdb::tools::minMax(grid->tree());
        info->valueRange = std::array<double, 2>{double(mm.min()), double(mm.max())};
    }
    return true;
}

VdbGridInfo Describe(const openvdb::GridBase& grid) {
    VdbGridInfo info;
    info.name = grid.getName();
    info.gridClass = vdb::ClassOf(grid);
    info.valueType = grid.valueType();
    const openvdb::Vec3d vs = grid.voxelSize();
    info.voxelSize = Vec3(float(vs[0]), float(vs[1]), float(vs[2]));
    info.activeVoxelCount = grid.activeVoxelCount();
    info.affine = grid.transform().isLinear();
    const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
    for (int a = 0; a < 3; ++a) {
        info.indexMin[a] = box.min()[a];
        info.indexMax[a] = box.max()[a];
    }
    if (info.activeVoxelCount > 0) {
        for (int i = 0; i < 8; ++i) {
            const openvdb::Vec3d c((i & 1) ? box.max()[0] : box.min()[0],
                                   (i & 2) ? box.max()[1] : box.min()[1],
                                   (i & 4) ? box.max()[2] : box.min()[2]);
            const openvdb::Vec3d w = grid.indexToWorld(c);
            info.worldBounds.Expand(Vec3(float(w[0]), float(w[1]), float(w[2])));
        }
    }
    if (!ScalarRange<openvdb::FloatGrid>(grid, &info))
        ScalarRange<openvdb::DoubleGrid>(grid, &info);
    return info;
}

}  // namespace

std::string ToString(VdbGridClass c) {
    switch (c) {
        case VdbGridClass::FogVolume:
            return "fog volume";
        case VdbGridClass::LevelSet:
            return "level set";
        default:
            return "unknown";
    }
}

std::vector<VdbGridInfo> DescribeVdbFile(const std::string& path) {
    std::vector<VdbGridInfo> infos;
    try {
        vdb::CheckedFile file(path, /*needGrids=*/true);
        for (const openvdb::GridBase::Ptr& grid : file.ReadAllGrids())
            infos.push_back(Describe(*grid));
        // The roles as VdbMedium::Load finds them by name: density, then temperature,
        // flame and color, each among the grids not taken yet, and velocity among the
        // vec3 grids.
        std::vector<std::string> names, vec3, taken;
        for (const VdbGridInfo& info : infos) {
            names.push_back(info.name);
            if (info.valueType.rfind("vec3", 0) == 0) vec3.push_back(info.name);
        }
        for (VdbRole role : {VdbRole::Density, VdbRole::Temperature, VdbRole::Flame,
                             VdbRole::Color, VdbRole::Velocity}) {
            const std::vector<std::string>& among =
                role == VdbRole::Velocity ? vec3 : names;
            const int i = FindVdbRoleGrid(among, role, taken);
            if (i < 0) continue;
            taken.push_back(among[size_t(i)]);
            for (VdbGridInfo& info : infos)
                if (info.name == among[size_t(i)] && info.role.empty()) {
                    info.role = ToString(role);
                    break;
                }
        }
    } catch (...) {
        vdb::RethrowAsInputError(path);
    }
    return infos;
}

}  // namespace mlt
