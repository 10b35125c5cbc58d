#pragma once
/// VdbMedium: a heterogeneous medium whose density is an OpenVDB FloatGrid, sampled
/// trilinearly in world space, with a grid of majorants for empty-space skipping, and
/// optional emission from a flame grid and a temperature grid (blackbody). Each grid
/// has its own voxel size and transform and is sampled through its own map.
/// OpenVDB itself stays in libmlt/src/media/vdb_*.cpp: no OpenVDB type appears here.
///
/// Spaces: *index* space is a grid's voxel lattice (voxel centres at integer
/// coordinates); *world* space is the scene's. A grid's worldFromIndex = sceneTransform
/// * (the grid's own index-to-world map), which must be affine.
///
/// Units: sigma_t = densityScale * density * (sigmaAMul + sigmaSMul), per world unit;
/// without a colour grid sigma_a = densityScale * density * sigmaAMul and sigma_s
/// likewise. A colour grid (RGB in [0, 1]) tints the albedo and keeps sigma_t:
/// sigma_s = densityScale * density * sigmaSMul * color, sigma_a = sigma_t - sigma_s.
/// Le = emissionScale * flame * emissionColor + blackbodyIntensity * Blackbody(kelvin),
/// radiance per world unit length (counted only where sigma_t > 0).

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mlt/core/aabb.h"
#include "mlt/core/spectrum.h"
#include "mlt/core/transform.h"
#include "mlt/media/medium.h"

namespace mlt {

/// The roles of a vdb medium's grids, and the names that find a grid for a role when
/// the scene names none (compared case-insensitively, in this order of preference):
/// density: density, density_grid; temperature: temperature, temp; flame: flame, heat,
/// fuel; color: cd, color, colour; velocity: vel, velocity, v (a vec3 grid, reported
/// and not used: motion blur is not implemented).
enum class VdbRole { Density, Temperature, Flame, Color, Velocity };
const char* ToString(VdbRole role);
const std::vector<std::string>& VdbRoleNames(VdbRole role);
/// Index in `names` of the grid that takes `role` by its common names, skipping the
/// names in `taken` (grids named for other roles); -1 when none does.
int FindVdbRoleGrid(const std::vector<std::string>& names, VdbRole role,
                    const std::vector<std::string>& taken);

/// One role's grid: its name in the file and the JSON key that names it (errors about
/// the grid are reported there).
struct VdbGridRef {
    /// nullopt: found by its role's common names (VdbRoleNames), case-insensitively,
    /// among the grids not named for another role; "": none (not for the density).
    std::optional<std::string> name;
    std::string key;  ///< e.g. "/grid", "/grids/temperature", "/emission_grid"
};

/// What the scene says about a `vdb` medium, with paths already resolved.
struct VdbMediumParams {
    std::string file;  ///< path of the .vdb file
    /// The density FloatGrid (role "density"; by name: density, density_grid).
    VdbGridRef density{std::nullopt, "/grid"};
    float densityScale = 1;
    /// Per-channel multipliers of the scaled density. The scene's `albedo` form is
    /// sigmaSMul = albedo, sigmaAMul = 1 - albedo (the caller converts).
    RGB sigmaAMul{0}, sigmaSMul{1};
    /// The flame FloatGrid (role "flame"; by name: flame, heat, fuel): emission
    /// Le = emissionScale * value * emissionColor.
    VdbGridRef flame{std::nullopt, "/grids/flame"};
    float emissionScale = 1;
    RGB emissionColor{1};
    /// The temperature FloatGrid (role "temperature"; by name: temperature, temp):
    /// kelvin = temperatureScale * value + temperatureOffset, emission
    /// Le = blackbodyIntensity * Blackbody(kelvin) (core/blackbody.h).
    VdbGridRef temperature{std::nullopt, "/grids/temperature"};
    float temperatureScale = 1, temperatureOffset = 0, blackbodyIntensity = 1;
    /// The colour Vec3SGrid (role "color"; by name: Cd, color, colour): multiplies the
    /// albedo per channel, its values clamped to [0, 1]; its background is the colour
    /// where it has no voxels.
    VdbGridRef color{std::nullopt, "/grids/color"};
    /// Receives each load note (a clamped colour grid, an unused velocity grid) as one
    /// line "<sceneFile>: <field>: <text>"; when empty, the line goes to stderr.
    std::function<void(const std::string&)> note;
    Transform sceneTransform;         ///< world from the grids' own world space
    std::optional<AABB> clipBounds;   ///< world box; the medium is zero outside it
    bool levelSetToFog = false;       ///< convert a level-set density with sdfToFogVolume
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
/// (coarser, 16^3, 32^3..., only when a grid's bounding box would need more cells than
/// the budget: 2^24, or max(2^18, 512 per leaf node) when less, so that a density made
/// of big tiles stays small; never more, whatever the grid's extent), covering the
/// support; a cell holds the largest voxel value that trilinear interpolation can reach
/// anywhere in the cell dilated by one voxel. Memory: 4 bytes per cell, e.g. 26 KB for
/// a 111 x 222 x 112 grid. Neither emission nor colour changes sigma_t (emission is
/// counted only where sigma_t > 0; colour moves part of sigma_t from sigma_s to
/// sigma_a), so the majorants and the bounds follow the density alone.
class VdbMedium : public Medium {
public:
    /// Reads and validates the grids of the roles (and no other grid of the file) and
    /// builds the majorant grid over the density.
    /// Throws InputError(params.sceneFile, params.jsonPath + "/<field>", ...) for a
    /// missing, unreadable or damaged file ("/file"); a missing, damaged (its data is
    /// checked before OpenVDB reads it), non-float, level-set, non-affine or empty
    /// density or flame grid, or one with NaN, infinite or negative values or a
    /// non-zero background; a temperature grid with NaN or infinite values or one
    /// giving negative kelvin; a colour grid that is not a Vec3SGrid or has NaN or
    /// infinite values (at the role's VdbGridRef::key). Each load note (clamped colour
    /// values, an unused velocity grid) goes once to params.note, or stderr. Thread-safe
    /// (params.note is called from the loading thread).
    static std::unique_ptr<VdbMedium> Load(const VdbMediumParams& params);
    ~VdbMedium() override;

    /// World box of the support: the index bounding box of the density's non-zero
    /// voxels dilated by one voxel, transformed to world, intersected with the clip
    /// bounds.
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
    /// File, grids, voxel size, active voxels, value range.
    std::string ToString() const override;

    /// Edge of a macro cell in voxels (8 unless the grid is very large).
    int MacroCellVoxels() const;
    /// Number of macro cells (the majorant array's length).
    size_t MacroCellCount() const;

    /// Names of the grids that took the roles ("" for none).
    const std::string& DensityGrid() const;
    const std::string& FlameGrid() const;
    const std::string& TemperatureGrid() const;
    const std::string& ColorGrid() const;
    /// The velocity grid found by name (read as metadata only, not used), or "".
    const std::string& VelocityGrid() const;
    /// The notes of the load, as given to VdbMediumParams::note.
    const std::vector<std::string>& Notes() const;

    struct Impl;

private:
    explicit VdbMedium(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace mlt
