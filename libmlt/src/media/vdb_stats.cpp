// ReadVdbValueStats: the mean and a high percentile of a scalar grid's active values.
// One of the translation units that include OpenVDB (docs/design.md).

#include "mlt/media/vdb_stats.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <vector>

#include "mlt/core/error.h"
#include "vdb_io.h"

namespace mlt {
namespace {

constexpr int kBins = 4096;

/// Two passes over the active values: range and mean, then a histogram for p95.
template <typename GridT>
bool Summarise(const openvdb::GridBase& base, VdbValueStats* s) {
    const auto* grid = dynamic_cast<const GridT*>(&base);
    if (!grid) return false;
    double sum = 0;
    bool first = true;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const double v = double(*it), n = double(it.getVoxelCount());
        s->min = first ? v : std::min(s->min, v);
        s->max = first ? v : std::max(s->max, v);
        first = false;
        sum += v * n;
        s->count += it.getVoxelCount();
    }
    if (s->count == 0) return true;
    s->mean = sum / double(s->count);
    const double width = (s->max - s->min) / kBins;
    if (!(width > 0)) {
        s->p95 = s->max;
        return true;
    }
    std::vector<uint64_t> histogram(kBins, 0);
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const int bin = std::min(kBins - 1, int((double(*it) - s->min) / width));
        histogram[size_t(std::max(0, bin))] += it.getVoxelCount();
    }
    const double target = 0.95 * double(s->count);
    double below = 0;
    for (int b = 0; b < kBins; ++b) {
        below += double(histogram[size_t(b)]);
        if (below >= target) {
            s->p95 = s->min + (b + 1) * width;
            break;
        }
    }
    return true;
}

}  // namespace

VdbValueStats ReadVdbValueStats(const std::string& path, const std::string& gridName) {
    VdbValueStats stats;
    try {
        vdb::CheckedFile file(path, /*needGrids=*/true);
        if (!file.HasGrid(gridName))
            throw InputError(path, "", "no grid named '" + gridName + "'");
        const openvdb::GridBase::Ptr grid = file.ReadGrid(gridName);
        if (!Summarise<openvdb::FloatGrid>(*grid, &stats) &&
            !Summarise<openvdb::DoubleGrid>(*grid, &stats))
            throw InputError(path, "",
                             "grid '" + gridName + "' holds " + grid->valueType() +
                                 " values, not float or double");
    } catch (...) {
        vdb::RethrowAsInputError(path);
    }
    return stats;
}

}  // namespace mlt
