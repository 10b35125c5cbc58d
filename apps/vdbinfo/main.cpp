// mlt-vdbinfo: describes every grid of a .vdb file, one 'key: value' a line.
// Exit codes: 0 success, 1 bad input or usage (one line on stderr), 2 internal error.

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "mlt/core/error.h"
#include "mlt/media/vdb_file.h"

namespace {

std::string Triple(const mlt::Vec3& v) {
    std::ostringstream os;
    os << v.x << " " << v.y << " " << v.z;
    return os.str();
}

void PrintGrid(const mlt::VdbGridInfo& g) {
    std::cout << "name: " << g.name << "\n"
              << "class: " << mlt::ToString(g.gridClass) << "\n"
              << "value_type: " << g.valueType << "\n"
              << "transform: " << (g.affine ? "affine" : "frustum") << "\n"
              << "voxel_size: " << Triple(g.voxelSize) << "\n"
              << "active_voxels: " << g.activeVoxelCount << "\n";
    if (g.activeVoxelCount > 0) {
        std::cout << "index_bbox: " << g.indexMin[0] << " " << g.indexMin[1] << " "
                  << g.indexMin[2] << " " << g.indexMax[0] << " " << g.indexMax[1] << " "
                  << g.indexMax[2] << "\n"
                  << "world_bbox: " << Triple(g.worldBounds.lo) << " "
                  << Triple(g.worldBounds.hi) << "\n";
    }
    if (g.valueRange)
        std::cout << "value_range: " << (*g.valueRange)[0] << " " << (*g.valueRange)[1]
                  << "\n";
    const std::string role = g.role == "velocity" ? "velocity (not used)" : g.role;
    std::cout << "role: " << (role.empty() ? "none" : role) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app(
        "mlt-vdbinfo: describe each grid of a .vdb file, one 'key: value' a line, a "
        "blank line between grids: name, class (fog volume, level set, unknown), "
        "value_type, transform (affine or frustum), voxel_size (world units along "
        "the index axes), active_voxels, index_bbox (min xyz, max xyz, inclusive), "
        "world_bbox (min xyz, max xyz, of the voxel centres), value_range (min max of "
        "the active values, scalar grids only), role (the role a vdb medium that names "
        "no grid gives it by its name: density, temperature, flame, color, velocity (not "
        "used: a vec3 grid named vel, velocity or v is reported, not read) or none).\n"
        "Errors print one line 'mlt-vdbinfo: <file>: <message>' on stderr and exit "
        "with code 1 (2 for an internal error).");
    app.name("mlt-vdbinfo");
    std::string path;
    app.add_option("FILE", path, ".vdb file")->required();
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "mlt-vdbinfo: " << e.what() << " (see --help)\n";
        return 1;
    }
    try {
        const std::vector<mlt::VdbGridInfo> grids = mlt::DescribeVdbFile(path);
        for (size_t i = 0; i < grids.size(); ++i) {
            if (i > 0) std::cout << "\n";
            PrintGrid(grids[i]);
        }
        return 0;
    } catch (const mlt::InputError& e) {
        std::cerr << "mlt-vdbinfo: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "mlt-vdbinfo: " << path << ": internal error: " << e.what() << "\n";
        return 2;
    }
}
