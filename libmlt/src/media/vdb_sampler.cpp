// GridSampler: trilinear look-ups through a small per-thread cache of accessors.

#include "vdb_sampler.h"

#include <openvdb/tools/Interpolation.h>

#include <atomic>
#include <optional>

namespace mlt::vdb {
namespace {

/// Unregistered: the tree does not know about it, so it may outlive the tree.
using FloatAccessor =
    openvdb::tree::ValueAccessor<const openvdb::FloatTree, /*IsSafe=*/false>;

/// A few accessors per thread, keyed by grid id (ids are never reused, so an entry of
/// a destroyed grid is never matched again; it is dropped when its slot is reused).
struct AccessorCache {
    static constexpr int kSlots = 8;  // a medium has up to 3 grids (its roles)
    uint64_t ids[kSlots] = {};
    std::optional<FloatAccessor> accessors[kSlots];
    int next = 0;
};

thread_local AccessorCache tAccessorCache;
std::atomic<uint64_t> gNextGridId{1};

const FloatAccessor& ThreadAccessor(const openvdb::FloatGrid& grid, uint64_t id) {
    AccessorCache& cache = tAccessorCache;
    for (int i = 0; i < AccessorCache::kSlots; ++i)
        if (cache.ids[i] == id) return *cache.accessors[i];
    const int slot = cache.next;
    cache.next = (slot + 1) % AccessorCache::kSlots;
    cache.accessors[slot].emplace(grid.tree());
    cache.ids[slot] = id;
    return *cache.accessors[slot];
}

}  // namespace

GridSampler::GridSampler(openvdb::FloatGrid::ConstPtr grid)
    : grid_(std::move(grid)), id_(gNextGridId.fetch_add(1)) {}

float GridSampler::Sample(const openvdb::Vec3d& x) const {
    const FloatAccessor& acc = ThreadAccessor(*grid_, id_);
    const openvdb::Coord ijk = openvdb::Coord::floor(x);
    const int lx = ijk.x() & 7, ly = ijk.y() & 7, lz = ijk.z() & 7;
    if (lx == 7 || ly == 7 || lz == 7) return openvdb::tools::BoxSampler::sample(acc, x);
    const openvdb::FloatTree::LeafNodeType* leaf = acc.probeConstLeaf(ijk);
    // No leaf: the eight voxels share one tile (or the background): a constant.
    if (leaf == nullptr) return acc.getValue(ijk);
    const float* v = leaf->buffer().data() + ((lx << 6) | (ly << 3) | lz);
    const openvdb::Vec3d w = x - ijk.asVec3d();
    // BoxSampler::trilinearInterpolation's order and rounding.
    auto lerp = [](float a, float b, double t) { return float(a + float((b - a) * t)); };
    return lerp(lerp(lerp(v[0], v[1], w[2]), lerp(v[8], v[9], w[2]), w[1]),
                lerp(lerp(v[64], v[65], w[2]), lerp(v[72], v[73], w[2]), w[1]), w[0]);
}

}  // namespace mlt::vdb
