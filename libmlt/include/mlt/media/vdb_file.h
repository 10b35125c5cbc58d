#pragma once
/// What a .vdb file holds: one description per grid (for mlt-vdbinfo and tests).
/// No OpenVDB types; the implementation is in libmlt/src/media/vdb_file.cpp.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mlt/core/aabb.h"
#include "mlt/core/vec.h"

namespace mlt {

enum class VdbGridClass { FogVolume, LevelSet, Unknown };

/// "fog volume", "level set" or "unknown".
std::string ToString(VdbGridClass c);

struct VdbGridInfo {
    std::string name;
    VdbGridClass gridClass = VdbGridClass::Unknown;
    std::string valueType;  ///< OpenVDB's name: "float", "double", "vec3s", ...
    Vec3 voxelSize;         ///< world length of a voxel's edge along each index axis
    uint64_t activeVoxelCount = 0;  ///< active voxels, tiles counted by their voxels
    /// Index-space bounding box of the active values (inclusive voxel coordinates);
    /// meaningless when activeVoxelCount is 0.
    std::array<int, 3> indexMin{}, indexMax{};
    /// World box of the index box's eight corners (voxel centres) under the grid's
    /// own transform (no scene transform).
    AABB worldBounds;
    /// Smallest and largest active value; only for scalar (float, double) grids with
    /// active values.
    std::optional<std::array<double, 2>> valueRange;
    bool affine = true;  ///< false for a frustum transform
    /// The role a vdb medium that names no grid gives it by its name (VdbRoleNames):
    /// "density", "temperature", "flame", "color", "velocity" (vec3 grids only; read
    /// as metadata and not used), or "" for none.
    std::string role;
};

/// Reads every grid of `path` (trees included: counts and ranges need them), each
/// checked before OpenVDB reads it. Throws InputError(path, "", ...) when the file is
/// missing, not a regular file, not a readable VDB file, damaged ("damaged: ..."),
/// holds no grid ("the file has no grids") or a grid whose data the check does not
/// know (points, strings, trees other than 5-4-3 of float, double, int32, int64,
/// vec3i, vec3s, vec3d, bool or mask values: "grid 'p' has type ..."). Thread-safe.
std::vector<VdbGridInfo> DescribeVdbFile(const std::string& path);

}  // namespace mlt
