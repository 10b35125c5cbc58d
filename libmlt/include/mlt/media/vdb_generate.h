#pragma once
/// Writing .vdb files: deterministic procedural fog volumes (the shipped assets in
/// vdb_assets/) and grids from a function (tests). No OpenVDB types; the
/// implementation is in libmlt/src/media/vdb_generate.cpp.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mlt/core/transform.h"

namespace mlt {

/// - Cloud: a noise-displaced sphere with a soft edge, world box [-1, 1]^3.
/// - Plume: a rising, widening, twisting column of smoke, world box [-0.5, 0.5] x
///   [0, 2] x [-0.5, 0.5].
/// - Smoke: a billowing smoke column (rising, widening, leaning, turbulent puffs),
///   world box [-0.6, 0.6] x [0, 1.8] x [-0.6, 0.6].
/// - Box: density 1 in every voxel of the cube [-0.5, 0.5]^3.
/// - Slab: density growing linearly with y from 0 (y = -0.5) to 1 (y = 0.5) in the
///   cube [-0.5, 0.5]^3.
enum class ProceduralVolume { Cloud, Plume, Smoke, Box, Slab };

/// Writes a FloatGrid "density" (class fog volume, values in [0, 1], background 0)
/// of kind `kind` with `resolution` voxels along the longest side of its world box
/// (voxel size = side / resolution), saved as half floats, atomically (a reader never
/// sees a half-written file). The same arguments always give the same values.
/// Throws std::invalid_argument for resolution outside [2, 1024]; InputError naming
/// `path` when it cannot be written. Thread-safe for distinct paths.
void WriteProceduralVolume(ProceduralVolume kind, int resolution,
                           const std::string& path);

/// Fractal value noise in [-1, 1] at the point p (octaves of lacunarity 2.03 and gain
/// 0.5, quintic interpolation of hashed lattice values): the noise of the procedural
/// volumes, for other generators (vdb_fire.h). The same arguments always give the
/// same value. Thread-safe.
double FractalNoise(const std::array<double, 3>& p, int octaves, uint32_t seed);

/// A tile of a VdbGridSpec: the node of tree level `level` (1: 8^3 voxels, 2: 128^3,
/// 3: 4096^3, a root tile) holding voxel `ijk`, set active to `value` (tree().addTile).
struct VdbTile {
    int level;
    std::array<int, 3> ijk;
    float value;
};

/// One grid for WriteVdbFromFunctions.
struct VdbGridSpec {
    std::string name;
    std::function<float(int i, int j, int k)> value;
    /// The values are signed distances in world units: only those within 3 voxels of
    /// zero are stored, the inside is flood-filled and the class is level set.
    bool asLevelSet = false;
    /// The grid's own index-to-world map and voxel counts, instead of those given to
    /// WriteVdbFromFunctions (grids of one file may differ in both).
    std::optional<Transform> indexToWorld = std::nullopt;
    std::optional<std::array<int, 3>> dims = std::nullopt;
    /// Written as a Vec3SGrid of (v, v, v) (for tests of the loaders' type checks).
    bool asVec3 = false;
    /// When set, the grid is a Vec3SGrid of these values (`value` and asVec3 unused).
    std::function<std::array<float, 3>(int i, int j, int k)> vec3Value = nullptr;
    /// Saved as half floats (setSaveFloatAsHalf), float and vec3 grids alike.
    bool half = false;
    /// The background (vec3 grids: (b, b, b) unless vec3Background is set); voxels
    /// whose value equals it are left out. Not for level sets.
    float background = 0;
    std::optional<std::array<float, 3>> vec3Background = std::nullopt;
    /// Active tiles added after the voxels (float grids: value; vec3: (v, v, v)).
    std::vector<VdbTile> tiles = {};
};

/// Writes one FloatGrid (or Vec3SGrid) per spec, each with voxels (i, j, k) in
/// [0, dims) set to value(i, j, k) (values equal to the background left out, so that
/// the tree stays sparse), then its tiles, saved in full float precision unless the
/// spec asks for half, with the affine index-to-world map `indexToWorld` (its last row
/// must be 0 0 0 1; std::invalid_argument otherwise). NaN and negative values are
/// written as they are (for tests of the loaders' checks). Throws InputError naming
/// `path` when it cannot be written. Thread-safe for distinct paths.
void WriteVdbFromFunctions(const std::string& path, const std::array<int, 3>& dims,
                           const Transform& indexToWorld,
                           const std::vector<VdbGridSpec>& grids);

/// WriteVdbFromFunctions with the single grid {gridName, value, asLevelSet}.
void WriteVdbFromFunction(const std::string& path, const std::string& gridName,
                          const std::array<int, 3>& dims, const Transform& indexToWorld,
                          const std::function<float(int i, int j, int k)>& value,
                          bool asLevelSet = false);

/// One active voxel for WriteVdbVoxels.
struct VdbVoxel {
    std::array<int, 3> ijk;
    float value;
};

/// Writes one FloatGrid `gridName` (fog volume, full float, identity transform) with
/// exactly `voxels` active over the background `background`, which may be NaN: for
/// tests of extreme extents and backgrounds. Throws InputError naming `path` when it
/// cannot be written.
void WriteVdbVoxels(const std::string& path, const std::string& gridName,
                    const std::vector<VdbVoxel>& voxels, float background = 0);

}  // namespace mlt
