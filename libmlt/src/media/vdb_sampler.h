#pragma once
/// Internal to libmlt/src/media: trilinear look-ups in an OpenVDB FloatGrid from any
/// number of threads, each with its own cached ValueAccessor. Everything is inline:
/// VdbMedium::At calls Sample for every point a ray marcher visits.

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <atomic>
#include <cstdint>
#include <optional>

namespace mlt::vdb {

/// Unregistered: the tree does not know about it, so it may outlive the tree.
using FloatAccessor =
    openvdb::tree::ValueAccessor<const openvdb::FloatTree, /*IsSafe=*/false>;

/// A few accessors per thread, keyed by grid id (ids are never reused, so an entry of
/// a destroyed grid is never matched again; it is dropped when its slot is reused).
struct AccessorCache {
    static constexpr int kSlots = 4;
    uint64_t ids[kSlots] = {};
    std::optional<FloatAccessor> accessors[kSlots];
    int next = 0;
};

inline thread_local AccessorCache tAccessorCache;
inline std::atomic<uint64_t> gNextGridId{1};

/// Trilinear sampling of one float grid in index space. Thread-safe.
class GridSampler {
public:
    explicit GridSampler(openvdb::FloatGrid::ConstPtr grid)
        : grid_(std::move(grid)), id_(gNextGridId.fetch_add(1)) {}
    /// Trilinear value at the index-space point `x`: OpenVDB's BoxSampler, with a fast
    /// path (same arithmetic) when the eight voxels lie in one leaf node.
    float Sample(const openvdb::Vec3d& x) const {
        const FloatAccessor& acc = ThreadAccessor();
        const openvdb::Coord ijk = openvdb::Coord::floor(x);
        const int lx = ijk.x() & 7, ly = ijk.y() & 7, lz = ijk.z() & 7;
        if (lx == 7 || ly == 7 || lz == 7)
            return openvdb::tools::BoxSampler::sample(acc, x);
        const openvdb::FloatTree::LeafNodeType* leaf = acc.probeConstLeaf(ijk);
        // No leaf: the eight voxels share one tile (or the background): a constant.
        if (leaf == nullptr) return acc.getValue(ijk);
        const float* v = leaf->buffer().data() + ((lx << 6) | (ly << 3) | lz);
        const openvdb::Vec3d w = x - ijk.asVec3d();
        // BoxSampler::trilinearInterpolation's order and rounding.
        auto lerp = [](float a, float b, double t) {
            return float(a + float((b - a) * t));
        };
        return lerp(lerp(lerp(v[0], v[1], w[2]), lerp(v[8], v[9], w[2]), w[1]),
                    lerp(lerp(v[64], v[65], w[2]), lerp(v[72], v[73], w[2]), w[1]), w[0]);
    }
    const openvdb::FloatGrid& Grid() const { return *grid_; }

private:
    const FloatAccessor& ThreadAccessor() const {
        AccessorCache& cache = tAccessorCache;
        for (int i = 0; i < AccessorCache::kSlots; ++i)
            if (cache.ids[i] == id_) return *cache.accessors[i];
        const int slot = cache.next;
        cache.next = (slot + 1) % AccessorCache::kSlots;
        cache.accessors[slot].emplace(grid_->tree());
        cache.ids[slot] = id_;
        return *cache.accessors[slot];
    }

    openvdb::FloatGrid::ConstPtr grid_;
    uint64_t id_;
};

}  // namespace mlt::vdb
