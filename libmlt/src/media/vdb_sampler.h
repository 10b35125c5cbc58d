#pragma once
/// Internal to libmlt/src/media: trilinear look-ups in an OpenVDB float or Vec3s grid
/// from any number of threads, each with its own cached ValueAccessor (vdb_sampler.cpp
/// keeps the per-thread caches, with internal linkage so that their use compiles to an
/// inline guard check).

#include <openvdb/openvdb.h>

#include <cstdint>

namespace mlt::vdb {

/// Trilinear sampling of one grid in index space. Thread-safe. Instantiated for
/// openvdb::FloatGrid and openvdb::Vec3SGrid (vdb_sampler.cpp).
template <typename GridT>
class GridSamplerT {
public:
    using Value = typename GridT::ValueType;
    explicit GridSamplerT(typename GridT::ConstPtr grid);
    /// Trilinear value at the index-space point `x`: OpenVDB's BoxSampler, with a fast
    /// path (same arithmetic) when the eight voxels lie in one leaf node.
    Value Sample(const openvdb::Vec3d& x) const;
    const GridT& Grid() const { return *grid_; }

private:
    typename GridT::ConstPtr grid_;
    uint64_t id_;  ///< never reused: keys this grid's accessors in every thread's cache
};

using GridSampler = GridSamplerT<openvdb::FloatGrid>;
using Vec3GridSampler = GridSamplerT<openvdb::Vec3SGrid>;

extern template class GridSamplerT<openvdb::FloatGrid>;
extern template class GridSamplerT<openvdb::Vec3SGrid>;

}  // namespace mlt::vdb
