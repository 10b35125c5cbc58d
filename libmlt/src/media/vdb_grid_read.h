#pragma once
/// Internal to libmlt/src/media: reading the grids of a vdb medium's roles as
/// InputErrors at the JSON field that names each (VdbMedium::Load), and the colour
/// grid's own checks.

#include <openvdb/openvdb.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "mlt/core/error.h"
#include "vdb_io.h"

namespace mlt::vdb {

/// Where errors about one grid go: the scene file and the JSON field.
struct ErrorSite {
    std::string file, field;
    [[noreturn]] void Fail(const std::string& message) const {
        throw InputError(file, field, message);
    }
};

inline std::string Quoted(const std::string& s) { return "'" + s + "'"; }

/// The file of `path`, open. Throws InputError at `site`.
std::unique_ptr<CheckedFile> OpenVdbFile(const std::string& path, const ErrorSite& site);

/// Reads grid `name` of any type (checked first, vdb_io.h) and refuses a frustum
/// transform. `what` names it in messages ("grid 'x' of 'f.vdb'"). Throws InputError.
openvdb::GridBase::Ptr ReadAffineGrid(CheckedFile& file, const std::string& name,
                                      const std::string& what, const ErrorSite& site);

/// A colour grid after its values were clamped to [0, 1] per channel.
struct ColorGrid {
    openvdb::Vec3SGrid::Ptr grid;
    /// Voxels (a tile counts its voxels) with a channel outside [0, 1], and whether the
    /// background had one; their extreme channels.
    uint64_t clampedVoxels = 0;
    bool clampedBackground = false;
    float lowest = std::numeric_limits<float>::infinity();
    float highest = -std::numeric_limits<float>::infinity();
};

/// Reads the colour grid `name`: a Vec3SGrid (float or half) of finite values, each
/// channel clamped to [0, 1] (the background too). Throws InputError for another value
/// type, a frustum transform, or NaN or infinite values or background.
ColorGrid ReadColorGrid(CheckedFile& file, const std::string& name,
                        const ErrorSite& site);

/// "colour grid 'Cd' has 12 voxel values outside [0, 1] (from -0.5 to 1.7), clamped"
/// ("... has its background outside ...", "... 12 voxel values and its background
/// ..."), or "" when nothing was clamped.
std::string ClampNote(const ColorGrid& c, const std::string& name);

}  // namespace mlt::vdb
