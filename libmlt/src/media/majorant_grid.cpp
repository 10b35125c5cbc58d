// MajorantGrid: macro cells of voxel maxima and their DDA.

#include "majorant_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "optical_depth.h"

namespace mlt {
namespace {

/// In 64 bits: voxel coordinates reach the ends of int, and the sums below overflow it.
int64_t FloorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
int64_t CeilDiv(int64_t a, int64_t b) { return -FloorDiv(-a, b); }

/// Appends [t0, t1] with `majorant`, merging it into the previous span (appended by
/// the same march, from index `first` on) when they touch and share the majorant.
void PushSpan(std::vector<MediumSpan>* spans, size_t first, float t0, float t1,
              float majorant) {
    if (!(t1 > t0)) return;
    if (spans->size() > first && spans->back().t1 == t0 &&
        spans->back().majorant == majorant) {
        spans->back().t1 = t1;
        return;
    }
    spans->push_back({t0, t1, majorant, false});
}

}  // namespace

MajorantGrid::MajorantGrid(const IndexBox& support, size_t maxCells) {
    maxCells = std::min(std::max<size_t>(maxCells, 1), size_t(1) << 24);
    while (true) {
        const int64_t s = int64_t(1) << shift_;
        for (int a = 0; a < 3; ++a) {
            lo_[a] = int(CeilDiv(int64_t(support.lo[a]) - s - 1, s));
            dims_[a] = int(FloorDiv(int64_t(support.hi[a]) + 1, s) - lo_[a] + 1);
        }
        if (CellCount() <= maxCells || shift_ >= 30) break;
        ++shift_;
    }
    maxDensity_.assign(CellCount(), 0.0f);
}

void MajorantGrid::Splat(const IndexBox& voxels, float v) {
    const int64_t s = int64_t(1) << shift_;
    int c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
        c0[a] =
            int(std::max<int64_t>(CeilDiv(int64_t(voxels.lo[a]) - s - 1, s) - lo_[a], 0));
        c1[a] = int(std::min<int64_t>(FloorDiv(int64_t(voxels.hi[a]) + 1, s) - lo_[a],
                                      dims_[a] - 1));
    }
    for (int z = c0[2]; z <= c1[2]; ++z)
        for (int y = c0[1]; y <= c1[1]; ++y)
            for (int x = c0[0]; x <= c1[0]; ++x) {
                const size_t i = Index(x, y, z);
                maxDensity_[i] = std::max(maxDensity_[i], v);
            }
}

void MajorantGrid::March(const double o[3], const double d[3], double t0, double t1,
                         float scale, std::vector<MediumSpan>* spans) const {
    // The lattice of macro cells in index space (optical_depth.h's DDA); [t0, t1] lies
    // in the grid's support, so a start cell outside the grid is rounding: clamped in.
    // The walk ends when it leaves the grid.
    const size_t first = spans->size();
    bool start = true;
    optical::ForEachLatticeCell(
        o, d, t0, t1, CellVoxels(), [&](double a, double b, const long long* cell) {
            long long c[3] = {cell[0] - lo_[0], cell[1] - lo_[1], cell[2] - lo_[2]};
            if (start) {
                for (int k = 0; k < 3; ++k)
                    c[k] = std::clamp<long long>(c[k], 0, dims_[k] - 1);
                start = false;
            } else if (uint64_t(c[0]) >= uint64_t(dims_[0]) ||
                       uint64_t(c[1]) >= uint64_t(dims_[1]) ||
                       uint64_t(c[2]) >= uint64_t(dims_[2])) {
                return false;
            }
            const size_t i = Index(int(c[0]), int(c[1]), int(c[2]));
            if (maxDensity_[i] != 0)
                PushSpan(spans, first, float(a), float(b), maxDensity_[i] * scale);
            return true;
        });
}

}  // namespace mlt
