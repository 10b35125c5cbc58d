#pragma once
/// A scene made for one .vdb file with no scene file (mlt-render --look): the camera
/// framed on the grids at a three-quarter view, a sun and a sky, a grey ground under
/// the grids, and a density scale chosen from the grid's values. The scene is JSON
/// text in the format of docs/scene-format.md, so that it is parsed like a user's scene
/// and can be written out, edited and rendered again. No third-party types.
///
/// The rules (also in README.md, "A .vdb without a scene"):
/// - roles: as a vdb medium finds them by name (VdbRoleNames); the density is the
///   float grid named for it, else the first float fog volume, else the first float
///   level set (with level_set_to_fog); else InputError. The scene names each grid.
/// - density_scale = kLookOpticalDepth / (v * L * f^(1/3)): the optical depth along a
///   line through the volume is kLookOpticalDepth when it crosses, at the grid's mean
///   active value v, the length that the active voxels fill of a line of length L
///   (the mean of the density grid's three world extents), taken as L f^(1/3) for
///   active voxels filling a fraction f of the grid's box (a blob of that volume). A
///   level set's fog is 1 inside and fills its box: v = f = 1.
/// - camera: pinhole, vertical field of view 35 degrees, looking at the centre of the
///   grids' box from the direction (0.62, 0.34, 1) (a three-quarter view from above),
///   as close as keeps every corner of the box within 92% of the view.
/// - temperature and flame grids: the medium finds them by name; their glow is
///   scaled so that an optically thin line across the hottest part of the grid shows
///   about kLookGlow (kelvin = value, or 1000 * value when the largest value is
///   below 300: thousands of kelvin), and the sun and sky are dimmed to kLookFireDim.

#include <string>
#include <vector>

#include "mlt/media/vdb_file.h"
#include "mlt/media/vdb_stats.h"

namespace mlt {

/// Optical depth across the volume at its mean active value.
constexpr double kLookOpticalDepth = 3;
/// Radiance (luminance) of an emission line across the hottest part of a fire.
constexpr double kLookGlow = 3;
/// The fraction of the sun and sky left when the file holds a fire.
constexpr double kLookFireDim = 0.1;

struct LookOptions {
    int width = 480, height = 320;
    /// Seconds; 0 = no limit (the user's --spp or --time-limit bound the render).
    double timeLimit = 30;
};

/// The grids a look scene uses, and their statistics.
struct LookGrids {
    VdbGridInfo density;
    VdbValueStats densityStats;  ///< unused for a level set
    std::vector<std::pair<VdbGridInfo, VdbValueStats>> temperature, flame;  ///< 0 or 1
    /// (role, grid name) of temperature or flame grids that the medium would find by
    /// name but cannot read (not float): switched off in the scene.
    std::vector<std::pair<std::string, std::string>> skipped;
};

struct LookScene {
    std::string json;     ///< the scene (pretty-printed JSON, absolute .vdb path)
    std::string summary;  ///< one line: the grids, scales, camera and lights chosen
    /// Things to say once on stderr (e.g. a level set rendered as fog).
    std::vector<std::string> notes;
};

/// The look scene of `grids` of the file at `vdbPath` (made absolute in the scene).
/// Pure: reads nothing.
LookScene MakeLookScene(const std::string& vdbPath, const LookGrids& grids,
                        const LookOptions& options);

/// The grids of `vdbPath` that a look scene uses (DescribeVdbFile, then
/// ReadVdbValueStats of each). Throws InputError(vdbPath, "", ...) when the file
/// cannot be read or holds no float grid with a positive value.
LookGrids ReadLookGrids(const std::string& vdbPath);

}  // namespace mlt
