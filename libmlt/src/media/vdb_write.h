#pragma once
/// Internal to libmlt/src/media: making and writing .vdb grids (the generators of
/// vdb_generate.h and vdb_fire.h).
///
/// OpenVDB 10 declares no explicit instantiation of Grid and Tree, so each translation
/// unit that constructs a grid compiles all their virtual functions (about 25 s a grid
/// type at -O3): the grids are constructed here only.

#include <openvdb/openvdb.h>

#include <string>

namespace mlt {

/// An empty float grid with `background`.
openvdb::FloatGrid::Ptr NewFloatGrid(float background);

/// An empty Vec3s grid with `background`.
openvdb::Vec3SGrid::Ptr NewVec3Grid(const openvdb::Vec3s& background);

/// Writes `grids` to `path` atomically, with the file metadata creator = "mlt";
/// OpenVDB errors become InputError naming `path`.
void WriteVdbGrids(const std::string& path, const openvdb::GridPtrVec& grids);

}  // namespace mlt
