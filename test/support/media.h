#pragma once
/// Media for tests: homogeneous sets and small VDB grids written on the fly.

#include <functional>
#include <string>

#include "mlt/core/error.h"
#include "mlt/media/media.h"
#include "mlt/media/media_set.h"
#include "mlt/media/vdb_medium.h"

namespace mlt::test {

MarchSettings March(MarchMethod method, float stepVoxels = 0.5f);

/// One homogeneous medium (isotropic), unbounded or in `box`.
MediaSet HomogeneousSet(const RGB& sigma_a, const RGB& sigma_s,
                        const MarchSettings& march,
                        std::optional<AABB> box = std::nullopt);

/// An N^3 VDB grid over the world cube [0, 1]^3 (voxel size 1/N, voxel centres at
/// (i + 0.5) / N), density value(i, j, k), loaded as a VdbMedium with albedo `albedo`.
MediumPtr VdbCube(int n, const std::function<float(int, int, int)>& value,
                  float densityScale, float albedo = 1.0f);

MediaSet SetOf(MediumPtr medium, const MarchSettings& march);

/// Loading parameters for `file` (grid "density", isotropic phase), reported as
/// scene.json, /media/0.
VdbMediumParams VdbParams(const std::string& file);

/// The InputError that VdbMedium::Load(p) throws (a test failure if none).
InputError VdbLoadError(const VdbMediumParams& p);

/// That VdbMedium::Load(p) fails for scene.json at `field` with a one-line message
/// holding `text`.
void ExpectVdbLoadError(const VdbMediumParams& p, const std::string& field,
                        const std::string& text);

}  // namespace mlt::test
