#pragma once
/// Internal to libmlt/src/media (the vdb_*.cpp files): the checks made on a .vdb file
/// before and after OpenVDB reads it. OpenVDB trusts every length and offset in the
/// file: a truncated or damaged one makes it allocate whatever a garbage length says
/// (gigabytes, then std::bad_alloc), or read nothing and report no grids.

#include <openvdb/openvdb.h>

#include <string>

namespace mlt::vdb {

/// Why the file at `path` cannot be a readable .vdb, or "" when its layout holds:
/// a regular file of at most kMaxVdbFileBytes whose header, file metadata, grid
/// descriptors and grid metadata each fit in the file, with every grid's declared
/// byte range inside the file and in order. Problems read "not a regular file",
/// "not a VDB file", "damaged: ..." or "the file has no grids" (when `needGrids`).
std::string LayoutProblem(const std::string& path, bool needGrids);

/// Why a grid that OpenVDB read does not match the statistics its file wrote with it
/// (file_voxel_count, file_bbox_min/max: a damaged value mask or node), or "".
std::string ConsistencyProblem(const openvdb::GridBase& grid);

/// The message for an exception thrown by OpenVDB while reading: std::bad_alloc
/// (a damaged length) becomes "damaged: ...", others keep OpenVDB's text.
std::string ReadFailure(const std::exception& e);

}  // namespace mlt::vdb
