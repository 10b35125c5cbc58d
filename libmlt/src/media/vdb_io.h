#pragma once
/// Internal to libmlt/src/media: reading .vdb files, once for every user (VdbMedium,
/// DescribeVdbFile). Opening runs the layout checks of vdb_check.h before OpenVDB sees
/// the file; reading a grid first checks its data, then checks it against the
/// statistics written with it. Problems are thrown as ReadError, whose text never names
/// the file: each caller words its own InputError around it.

#include <openvdb/openvdb.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "mlt/media/vdb_file.h"
#include "vdb_check.h"

namespace mlt::vdb {

/// Why a .vdb file or one of its grids could not be read.
class ReadError : public std::runtime_error {
public:
    enum class Kind {
        NoSuchFile,   ///< the path names nothing
        Layout,       ///< the file's layout is wrong (LayoutProblem's text)
        OpenVdb,      ///< OpenVDB threw while reading (ReadFailure's text)
        Damaged,      ///< a grid's data or statistics are wrong ("damaged: ...")
        Unsupported,  ///< a grid of a tree type whose data cannot be checked
    };
    ReadError(Kind kind, const std::string& text)
        : std::runtime_error(text), kind(kind) {}
    Kind kind;
};

/// An open .vdb file whose layout was checked. Each grid's data is checked before
/// OpenVDB reads it (GridDataProblem) and the grid read against the statistics its
/// file wrote with it (ConsistencyProblem). Not thread-safe; one per reader.
class CheckedFile {
public:
    /// openvdb::initialize(), then the file's layout check (LayoutProblem: the file must
    /// hold a grid when `needGrids`), then io::File::open without delayed loading.
    /// Throws ReadError (NoSuchFile, Layout or OpenVdb).
    CheckedFile(const std::string& path, bool needGrids);
    CheckedFile(const CheckedFile&) = delete;
    CheckedFile& operator=(const CheckedFile&) = delete;

    const std::string& Path() const { return path_; }
    bool HasGrid(const std::string& name) const { return file_.hasGrid(name); }
    /// The tree type of grid `name` as its header says ("Tree_vec3s_5_4_3"), "" when
    /// the file has no such grid. Reads no grid.
    std::string TreeType(const std::string& name) const;
    /// The grids' names in file order, each once (duplicates' suffixes stripped).
    std::vector<std::string> GridNames() const;

    /// "the grids 'a' (float, fog volume), 'b' (vec3s, unknown class)" or "no grids":
    /// the file's grids, for messages. Throws what OpenVDB throws.
    std::string ListGrids();

    /// Reads grid `name` (which the file must have: HasGrid). Every grid that OpenVDB
    /// could take for that name, and the parent of an instance, is checked first.
    /// Throws ReadError (Damaged, Unsupported or OpenVdb).
    openvdb::GridBase::Ptr ReadGrid(const std::string& name);

    /// Reads every grid, each checked first, in io::File::getGrids order. Throws
    /// ReadError (Damaged, Unsupported or OpenVdb).
    openvdb::GridPtrVec ReadAllGrids();

private:
    void CheckData(size_t i);

    std::string path_;
    std::vector<GridRecord> grids_;  ///< in file order
    std::vector<bool> checked_;      ///< grids_[i]'s data passed GridDataProblem
    openvdb::io::File file_;
};

/// For the whole-file readers (DescribeVdbFile, ReadVdbValueStats), called in a catch
/// block: rethrows the exception being handled as an InputError naming `path` ("not a
/// readable VDB file: ..." for what OpenVDB threw); an InputError passes unchanged.
[[noreturn]] void RethrowAsInputError(const std::string& path);

/// The grid's class (OpenVDB's staggered and unknown classes are both Unknown) and its
/// name in messages: "level set", "fog volume", "staggered" or "unknown class".
VdbGridClass ClassOf(const openvdb::GridBase& grid);
std::string ClassName(const openvdb::GridBase& grid);

}  // namespace mlt::vdb
