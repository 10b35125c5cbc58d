#pragma once
/// Summary statistics of one scalar grid's active values (for choosing a density
/// scale, e.g. mlt-render --look). No OpenVDB types; the implementation is in
/// libmlt/src/media/vdb_stats.cpp.

#include <cstdint>
#include <string>

namespace mlt {

/// The active values of one float or double grid, each active tile weighted by the
/// voxels it covers.
struct VdbValueStats {
    uint64_t count = 0;  ///< active voxels
    double mean = 0;     ///< mean active value
    double min = 0, max = 0;
    /// The 95th percentile of the active values, from a 4096-bin histogram over [min,
    /// max] (exact to (max - min) / 4096).
    double p95 = 0;
};

/// Reads grid `gridName` of `path` (checked as every .vdb read is, vdb_io.h) and
/// summarises its active values. Throws InputError(path, "", ...) when the file cannot
/// be read, has no grid of that name, or the grid is not a float or double grid.
/// Thread-safe.
VdbValueStats ReadVdbValueStats(const std::string& path, const std::string& gridName);

}  // namespace mlt
