// One of the few translation units that include OpenVDB (docs/design.md): where the
// generators' grids are constructed and written.
#include "vdb_write.h"

#include "mlt/core/error.h"
#include "mlt/io/atomic_file.h"

namespace mlt {

openvdb::FloatGrid::Ptr NewFloatGrid(float background) {
    return openvdb::FloatGrid::create(background);
}

openvdb::Vec3SGrid::Ptr NewVec3Grid(const openvdb::Vec3s& background) {
    return openvdb::Vec3SGrid::create(background);
}

void WriteVdbGrids(const std::string& path, const openvdb::GridPtrVec& grids) {
    openvdb::initialize();
    openvdb::MetaMap fileMeta;
    fileMeta.insertMeta("creator", openvdb::StringMetadata("mlt"));
    WriteFileAtomically(path, [&](const std::string& tmpPath) {
        try {
            openvdb::io::File file(tmpPath);
            file.write(grids, fileMeta);
            file.close();
        } catch (const openvdb::Exception& e) {
            throw InputError(path, "", std::string("cannot write VDB file: ") + e.what());
        }
    });
}

}  // namespace mlt
