#pragma once
/// Internal to libmlt/src/media: reading .vdb files, once for every user (VdbMedium,
/// DescribeVdbFile). Opening runs the checks of vdb_check.h before OpenVDB sees the
/// file; reading a grid checks it against the statistics written with it. Problems are
/// thrown as ReadError, whose text never names the file: each caller words its own
/// InputError around it.

#include <openvdb/openvdb.h>

#include <stdexcept>
#include <string>

#include "mlt/media/vdb_file.h"

namespace mlt::vdb {

/// Why a .vdb file or one of its grids could not be read.
class ReadError : public std::runtime_error {
public:
    enum class Kind {
        NoSuchFile,  ///< the path names nothing
        Layout,      ///< the file's layout is wrong (LayoutProblem's text)
        OpenVdb,     ///< OpenVDB threw while reading (ReadFailure's text)
        Damaged,     ///< a grid read contradicts its file ("damaged: ...")
    };
    ReadError(Kind kind, const std::string& text)
        : std::runtime_error(text), kind(kind) {}
    Kind kind;
};

/// openvdb::initialize(), then the file's layout check (LayoutProblem: the file must
/// hold a grid when `needGrids`), then io::File::open without delayed loading.
/// Throws ReadError (NoSuchFile, Layout or OpenVdb).
openvdb::io::File OpenFile(const std::string& path, bool needGrids);

/// "the grids 'a' (float, fog volume), 'b' (vec3s, unknown class)" or "no grids": the
/// grids of an open file, for messages. Throws what OpenVDB throws.
std::string ListGrids(openvdb::io::File& file);

/// Reads grid `name` (which the file must have: io::File::hasGrid) and checks it
/// against its file's statistics. Throws ReadError (OpenVdb or Damaged).
openvdb::GridBase::Ptr ReadGrid(openvdb::io::File& file, const std::string& name);

/// Reads every grid of the file, each checked as ReadGrid does, in io::File::getGrids
/// order. Throws ReadError (OpenVdb or Damaged).
openvdb::GridPtrVec ReadAllGrids(openvdb::io::File& file);

/// The grid's class (OpenVDB's staggered and unknown classes are both Unknown) and its
/// name in messages: "level set", "fog volume", "staggered" or "unknown class".
VdbGridClass ClassOf(const openvdb::GridBase& grid);
std::string ClassName(const openvdb::GridBase& grid);

}  // namespace mlt::vdb
