// GridSamplerT: trilinear look-ups through a small per-thread cache of accessors.

#include "vdb_sampler.h"

#include <openvdb/tools/Interpolation.h>

#include <atomic>
#include <optional>

namespace mlt::vdb {
namespace {

/// Unregistered: the tree does not know about it, so it may outlive the tree.
template <typename TreeT>
using Accessor = openvdb::tree::ValueAccessor<const TreeT, /*IsSafe=*/false>;

/// A few accessors per thread and tree type, keyed by grid id (ids are never reused,
/// so an entry of a destroyed grid is never matched again; it is dropped when its slot
/// is reused).
template <typename TreeT>
struct AccessorCache {
    static constexpr int kSlots = 8;  // a medium has up to 3 float grids (its roles)
    uint64_t ids[kSlots] = {};
    std::optional<Accessor<TreeT>> accessors[kSlots];
    int next = 0;
};

template <typename TreeT>
thread_local AccessorCache<TreeT> tAccessorCache;
std::atomic<uint64_t> gNextGridId{1};

template <typename TreeT>
const Accessor<TreeT>& ThreadAccessor(const TreeT& tree, uint64_t id) {
    AccessorCache<TreeT>& cache = tAccessorCache<TreeT>;
    for (int i = 0; i < AccessorCache<TreeT>::kSlots; ++i)
        if (cache.ids[i] == id) return *cache.accessors[i];
    const int slot = cache.next;
    cache.next = (slot + 1) % AccessorCache<TreeT>::kSlots;
    cache.accessors[slot].emplace(tree);
    cache.ids[slot] = id;
    return *cache.accessors[slot];
}

}  // namespace

template <typename GridT>
GridSamplerT<GridT>::GridSamplerT(typename GridT::ConstPtr grid)
    : grid_(std::move(grid)), id_(gNextGridId.fetch_add(1)) {}

template <typename GridT>
typename GridSamplerT<GridT>::Value GridSamplerT<GridT>::Sample(
    const openvdb::Vec3d& x) const {
    using TreeT = typename GridT::TreeType;
    const Accessor<TreeT>& acc = ThreadAccessor(grid_->tree(), id_);
    const openvdb::Coord ijk = openvdb::Coord::floor(x);
    const int lx = ijk.x() & 7, ly = ijk.y() & 7, lz = ijk.z() & 7;
    if (lx == 7 || ly == 7 || lz == 7) return openvdb::tools::BoxSampler::sample(acc, x);
    const typename TreeT::LeafNodeType* leaf = acc.probeConstLeaf(ijk);
    // No leaf: the eight voxels share one tile (or the background): a constant.
    if (leaf == nullptr) return acc.getValue(ijk);
    const Value* v = leaf->buffer().data() + ((lx << 6) | (ly << 3) | lz);
    const openvdb::Vec3d w = x - ijk.asVec3d();
    // BoxSampler::trilinearInterpolation's order and rounding.
    auto lerp = [](const Value& a, const Value& b, double t) {
        return Value(a + Value((b - a) * t));
    };
    return lerp(lerp(lerp(v[0], v[1], w[2]), lerp(v[8], v[9], w[2]), w[1]),
                lerp(lerp(v[64], v[65], w[2]), lerp(v[72], v[73], w[2]), w[1]), w[0]);
}

template class GridSamplerT<openvdb::FloatGrid>;
template class GridSamplerT<openvdb::Vec3SGrid>;

}  // namespace mlt::vdb
