// Opening .vdb files and reading their grids, for VdbMedium and DescribeVdbFile.

#include "vdb_io.h"

#include "vdb_check.h"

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

}  // namespace

openvdb::io::File OpenFile(const std::string& path, bool needGrids) {
    openvdb::initialize();
    const std::string problem = LayoutProblem(path, needGrids);
    if (problem == "no such file") throw ReadError(ReadError::Kind::NoSuchFile, problem);
    if (!problem.empty()) throw ReadError(ReadError::Kind::Layout, problem);
    openvdb::io::File file(path);
    try {
        file.open(/*delayLoad=*/false);
    } catch (const std::exception& e) {
        throw ReadError(ReadError::Kind::OpenVdb, ReadFailure(e));
    }
    return file;
}

std::string ListGrids(openvdb::io::File& file) {
    std::string list;
    const openvdb::GridPtrVecPtr grids = file.readAllGridMetadata();
    for (const openvdb::GridBase::Ptr& g : *grids) {
        if (!list.empty()) list += ", ";
        list += "'" + g->getName() + "' (" + g->valueType() + ", " + ClassName(*g) + ")";
    }
    return list.empty() ? "no grids" : "the grids " + list;
}

openvdb::GridBase::Ptr ReadGrid(openvdb::io::File& file, const std::string& name) {
    openvdb::GridBase::Ptr grid;
    try {
        grid = file.readGrid(name);
    } catch (const std::exception& e) {
        throw ReadError(ReadError::Kind::OpenVdb, ReadFailure(e));
    }
    CheckConsistency(*grid);
    return grid;
}

openvdb::GridPtrVec ReadAllGrids(openvdb::io::File& file) {
    openvdb::GridPtrVecPtr grids;
    try {
        grids = file.getGrids();
    } catch (const std::exception& e) {
        throw ReadError(ReadError::Kind::OpenVdb, ReadFailure(e));
    }
    for (const openvdb::GridBase::Ptr& grid : *grids) CheckConsistency(*grid);
    return *grids;
}

VdbGridClass ClassOf(const openvdb::GridBase& grid) { return RowOf(grid).gridClass; }

std::string ClassName(const openvdb::GridBase& grid) { return RowOf(grid).name; }

}  // namespace mlt::vdb
