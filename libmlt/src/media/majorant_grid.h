#pragma once
/// Internal to libmlt/src/media: VdbMedium's grid of majorants and the 3D DDA that
/// turns it into the spans of a ray (Amanatides and Woo 1987). It works in the grid's
/// index space (voxel centres at integer coordinates) and knows nothing of OpenVDB.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mlt/media/medium.h"

namespace mlt {

/// An inclusive box of voxel coordinates.
struct IndexBox {
    std::array<int, 3> lo, hi;
};

/// Dense macro cells of S^3 voxels (S = 1 << shift), cell c covering the index-space
/// interval [c S, c S + S) along each axis. A cell holds the largest voxel value over
/// [c S - 1, c S + S + 1]: the trilinear support of the cell dilated by one voxel, so
/// that points rounded slightly outside their cell are still bounded.
class MajorantGrid {
public:
    MajorantGrid() = default;
    /// Cells covering `support`, all zero. At most `maxCells` (<= 2^24) cells, whatever
    /// the extent: cells grow until they fit (voxels 2^31 apart once asked for 8.6e9
    /// cells, and std::bad_alloc).
    explicit MajorantGrid(const IndexBox& support, size_t maxCells = size_t(1) << 24);

    size_t CellCount() const { return size_t(dims_[0]) * dims_[1] * dims_[2]; }
    int CellVoxels() const { return 1 << shift_; }

    /// Raises the cells influenced by the voxels `voxels` to `v`.
    void Splat(const IndexBox& voxels, float v);

    /// Spans of the index-space ray o + t d, t in [t0, t1] (inside the grid's support),
    /// with majorant = scale * cell value, appended to `spans`; neighbouring cells with
    /// the same majorant share one span.
    void March(const double o[3], const double d[3], double t0, double t1, float scale,
               std::vector<MediumSpan>* spans) const;

private:
    size_t Index(int x, int y, int z) const {
        return (size_t(z) * dims_[1] + y) * dims_[0] + x;
    }

    int shift_ = 3;
    int lo_[3] = {0, 0, 0};    ///< cell coordinates of cell (0, 0, 0)
    int dims_[3] = {0, 0, 0};  ///< cells along x, y, z
    std::vector<float> maxDensity_;
};

}  // namespace mlt
