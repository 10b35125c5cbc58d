#pragma once
/// VdbMedium: a heterogeneous medium whose density is an OpenVDB FloatGrid, sampled
/// trilinearly in world space, with a grid of majorants for empty-space skipping.
/// OpenVDB itself stays in libmlt/src/media/vdb_*.cpp: no OpenVDB type appears here.
///
/// Spaces: *index* space is the grid's voxel lattice (voxel centres at integer
/// coordinates); *world* space is the scene's. worldFromIndex = sceneTransform *
/// (the grid's own index-to-world map), which must be affine.
///
/// Units: sigma_a = densityScale * density * sigmaAMul and sigma_s likewise, per world
/// unit; Le = emissionScale * emission * emissionColor, radiance per world unit length.

#include <memory>
#include <optional>
#include <string>

#include "mlt/core/aabb.h"
#include "mlt/core/spectrum.h"
#include "mlt/core/transform.h"
#include "mlt/media/medium.h"

namespace mlt {

/// What the scene says about a `vdb` medium, with paths already resolved.
struct VdbMediumParams {
    std::string file;              ///< path of the .vdb file
    std::string grid = "density";  ///< name of the density FloatGrid
    float densityScale = 1;
    /// Per-channel multipliers of the scaled density. The scene's `albedo` form is
    /// sigmaSMul = albedo, sigmaAMul = 1 - albedo (the caller converts).
    RGB sigmaAMul{0}, sigmaSMul{1};
    std::string emissionGrid;  ///< FloatGrid of emission in the same file; empty = none
    float emissionScale = 1;
    RGB emissionColor{1};
    Transform sceneTransform;         ///< world from the grid's own world space
    std::optional<AABB> clipBounds;   ///< world box; the medium is zero outside it
    bool levelSetToFog = false;       ///< convert a level set with sdfToFogVolume
    PhasePtr phase;                   ///< must not be null
    std::string sceneFile, jsonPath;  ///< for error messages: file and JSON path
};

/// An OpenVDB density grid as a Medium. Immutable after Load.
///
/// Thread-safety: every const method may be called from any number of threads at
/// once. At() keeps one unregistered OpenVDB ValueAccessor per thread and grid in a
/// small thread_local cache keyed by a per-instance id that is never reused, so a
/// medium destroyed while threads still run leaves no entry that could be matched.
///
/// Majorants: a dense array of macro cells of 8^3 voxels aligned to the VDB leaf nodes
/// (coarser, 16^3, 32^3..., only when a grid's bounding box would need more than 2^24
/// cells; never more, whatever the grid's extent), covering the support; a cell holds the
/// largest voxel value that trilinear interpolation can reach anywhere in the cell
/// dilated by one voxel. Memory: 4 bytes per cell (plus 1 with an emission grid), e.g. 26
/// KB for a 111 x 222 x 112 grid.
class VdbMedium : public Medium {
public:
    /// Reads and validates the grid(s) and builds the majorant grid.
    /// Throws InputError(params.sceneFile, params.jsonPath + "/<field>", ...) for a
    /// missing, unreadable or damaged file ("/file"); a missing, damaged (its data is
    /// checked before OpenVDB reads it), non-float, level-set, non-affine, empty grid,
    /// or one with NaN, infinite or negative values ("/grid", or "/emission_grid" for
    /// the emission grid). Thread-safe.
    static std::unique_ptr<VdbMedium> Load(const VdbMediumParams& params);
    ~VdbMedium() override;

    /// World box of the support: the index bounding box of the non-zero voxels dilated
    /// by one voxel, transformed to world, intersected with the clip bounds.
    AABB Bounds() const override;
    /// Trilinear (OpenVDB BoxSampler) coefficients at the world point `p`.
    MediumCoefficients At(const Vec3& p) const override;
    /// One span per run of non-empty macro cells along the ray (3D DDA in index space,
    /// Amanatides & Woo 1987); neighbouring cells with the same majorant are merged.
    /// Majorants are upper bounds of At(p).SigmaT().MaxComponent() in their span.
    void AppendSpans(const Ray& ray, float tMin, float tMax,
                     std::vector<MediumSpan>* spans) const override;
    const PhaseFunction& Phase() const override;
    /// World length of one voxel: cbrt |det| of the linear part of worldFromIndex.
    float VoxelSize() const override;
    bool IsHomogeneous() const override { return false; }
    bool Emits() const override;
    /// File, grid, voxel size, active voxels, value range.
    std::string ToString() const override;

    /// Edge of a macro cell in voxels (8 unless the grid is very large).
    int MacroCellVoxels() const;
    /// Number of macro cells (the majorant array's length).
    size_t MacroCellCount() const;

    struct Impl;

private:
    explicit VdbMedium(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace mlt
