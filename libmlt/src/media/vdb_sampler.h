#pragma once
/// Internal to libmlt/src/media: trilinear look-ups in an OpenVDB FloatGrid from any
/// number of threads, each with its own cached ValueAccessor (vdb_sampler.cpp keeps
/// the per-thread cache, with internal linkage so that its use compiles to an inline
/// guard check).

#include <openvdb/openvdb.h>

#include <cstdint>

namespace mlt::vdb {

/// Trilinear sampling of one float grid in index space. Thread-safe.
class GridSampler {
public:
    explicit GridSampler(openvdb::FloatGrid::ConstPtr grid);
    /// Trilinear value at the index-space point `x`: OpenVDB's BoxSampler, with a fast
    /// path (same arithmetic) when the eight voxels lie in one leaf node.
    float Sample(const openvdb::Vec3d& x) const;
    const openvdb::FloatGrid& Grid() const { return *grid_; }

private:
    openvdb::FloatGrid::ConstPtr grid_;
    uint64_t id_;  ///< never reused: keys this grid's accessors in every thread's cache
};

}  // namespace mlt::vdb
