#pragma once
/// Internal to libmlt/src/media: writing .vdb files (the generators of vdb_generate.h
/// and vdb_fire.h).

#include <openvdb/openvdb.h>

#include <string>

namespace mlt {

/// Writes `grids` to `path` atomically, with the file metadata creator = "mlt";
/// OpenVDB errors become InputError naming `path`.
void WriteVdbGrids(const std::string& path, const openvdb::GridPtrVec& grids);

}  // namespace mlt
