// Opening .vdb files and reading their grids, for VdbMedium and DescribeVdbFile.

#include "vdb_io.h"

#include <openvdb/io/GridDescriptor.h>

#include <algorithm>

#include "mlt/core/error.h"

namespace mlt::vdb {
namespace {

/// OpenVDB's grid classes: the one list of what each is called and how it is seen.
struct ClassRow {
    openvdb::GridClass openvdbClass;
    VdbGridClass gridClass;
    const char* name;
};
constexpr ClassRow kClasses[] = {
    {openvdb::GRID_LEVEL_SET, VdbGridClass::LevelSet, "level set"},
    {openvdb::GRID_FOG_VOLUME, VdbGridClass::FogVolume, "fog volume"},
    {openvdb::GRID_STAGGERED, VdbGridClass::Unknown, "staggered"},
};
constexpr ClassRow kUnknownClass = {openvdb::GRID_UNKNOWN, VdbGridClass::Unknown,
                                    "unknown class"};

const ClassRow& RowOf(const openvdb::GridBase& grid) {
    for (const ClassRow& row : kClasses)
        if (row.openvdbClass == grid.getGridClass()) return row;
    return kUnknownClass;
}

void CheckConsistency(const openvdb::GridBase& grid) {
    const std::string damage = ConsistencyProblem(grid);
    if (!damage.empty()) throw ReadError(ReadError::Kind::Damaged, damage);
}

/// Whether OpenVDB's io::File::readGrid(name) could take `grid`: by its name without
/// the suffix that tells duplicates apart, or by its unique name ("name[1]").
bool MayBeRead(const GridRecord& grid, const std::string& name) {
    using openvdb::io::GridDescriptor;
    const std::string unique = GridDescriptor::stringAsUniqueName(name);
    const std::string gridName = GridDescriptor::stripSuffix(grid.uniqueName);
    return gridName == name || gridName == GridDescriptor::stripSuffix(unique) ||
           grid.uniqueName == name || grid.uniqueName == unique;
}

/// OpenVDB's registries are filled before the first io::File is made.
const std::string& AfterInitialize(const std::string& path) {
    openvdb::initialize();
    return path;
}

}  // namespace

CheckedFile::CheckedFile(const std::string& path, bool needGrids)
    : path_(AfterInitialize(path)), file_(path) {
    const std::string problem = LayoutProblem(path, needGrids, &grids_);
    if (problem == "no such file") throw ReadError(ReadError::Kind::NoSuchFile, problem);
    if (!problem.empty()) throw ReadError(ReadError::Kind::Layout, problem);
    checked_.assign(grids_.size(), false);
    try {
        file_.open(/*delayLoad=*/false);
    } catch (const std::exception& e) {
        throw ReadError(ReadError::Kind::OpenVdb, ReadFailure(e));
    }
}

void CheckedFile::CheckData(size_t i) {
    if (checked_[i]) return;
    const std::string problem = GridDataProblem(path_, grids_[i]);
    if (!problem.empty())
        throw ReadError(problem.rfind("damaged: ", 0) == 0 ? ReadError::Kind::Damaged
                                                           : ReadError::Kind::Unsupported,
                        problem);
    checked_[i] = true;
}

std::vector<std::string> CheckedFile::GridNames() const {
    std::vector<std::string> names;
    for (const GridRecord& g : grids_) {
        const std::string name = openvdb::io::GridDescriptor::stripSuffix(g.uniqueName);
        if (std::find(names.begin(), names.end(), name) == names.end())
            names.push_back(name);
    }
    return names;
}

std::string CheckedFile::TreeType(const std::string& name) const {
    for (const GridRecord& g : grids_)
        if (MayBeRead(g, name)) return g.type;
    return "";
}

std::string CheckedFile::ListGrids() {
    std::string list;
    const openvdb::GridPtrVecPtr grids = file_.readAllGridMetadata();
    for (const openvdb::GridBase::Ptr& g : *grids) {
        if (!list.empty()) list += ", ";
        list += "'" + g->getName() + "' (" + g->valueType() + ", " + ClassName(*g) + ")";
    }
    return list.empty() ? "no grids" : "the grids " + list;
}

openvdb::GridBase::Ptr CheckedFile::ReadGrid(const std::string& name) {
    for (size_t i = 0; i < grids_.size(); ++i) {
        if (!MayBeRead(grids_[i], name)) continue;
        CheckData(i);
        for (size_t j = 0; j < grids_.size(); ++j)
            if (grids_[j].uniqueName == grids_[i].instanceParent) CheckData(j);
    }
    openvdb::GridBase::Ptr grid;
    try {
        grid = file_.readGrid(name);
    } catch (const std::exception& e) {
        throw ReadError(ReadError::Kind::OpenVdb, ReadFailure(e));
    }
    CheckConsistency(*grid);
    return grid;
}

openvdb::GridPtrVec CheckedFile::ReadAllGrids() {
    for (size_t i = 0; i < grids_.size(); ++i) CheckData(i);
    openvdb::GridPtrVecPtr grids;
    try {
        grids = file_.getGrids();
    } catch (const std::exception& e) {
        throw ReadError(ReadError::Kind::OpenVdb, ReadFailure(e));
    }
    for (const openvdb::GridBase::Ptr& grid : *grids) CheckConsistency(*grid);
    return *grids;
}

VdbGridClass ClassOf(const openvdb::GridBase& grid) { return RowOf(grid).gridClass; }

std::string ClassName(const openvdb::GridBase& grid) { return RowOf(grid).name; }

void RethrowAsInputError(const std::string& path) {
    try {
        throw;
    } catch (const InputError&) {
        throw;
    } catch (const ReadError& e) {
        if (e.kind == ReadError::Kind::OpenVdb)
            throw InputError(path, "",
                             std::string("not a readable VDB file: ") + e.what());
        throw InputError(path, "", e.what());
    } catch (const std::exception& e) {
        throw InputError(path, "", "not a readable VDB file: " + ReadFailure(e));
    }
}

}  // namespace mlt::vdb
