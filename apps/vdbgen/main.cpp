// mlt-vdbgen: writes a deterministic procedural fog volume (.vdb) for tests and demos.
// Exit codes: 0 success, 1 bad input or usage (one line on stderr), 2 internal error.

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <string>

#include "mlt/core/error.h"
#include "mlt/media/vdb_fire.h"
#include "mlt/media/vdb_generate.h"

namespace {

const std::map<std::string, mlt::ProceduralVolume> kKinds = {
    {"cloud", mlt::ProceduralVolume::Cloud},
    {"plume", mlt::ProceduralVolume::Plume},
    {"smoke", mlt::ProceduralVolume::Smoke},
    {"box", mlt::ProceduralVolume::Box},
    {"slab", mlt::ProceduralVolume::Slab}};

struct Options {
    std::string kind, output;
    int resolution = 64;
};

void AddOptions(CLI::App& app, Options& o) {
    app.add_option("KIND", o.kind,
                   "cloud: noise-displaced sphere with a soft edge, world box [-1,1]^3; "
                   "plume: rising, widening, twisting smoke column, world box "
                   "[-0.5,0.5] x [0,2] x [-0.5,0.5]; smoke: billowing, leaning, "
                   "turbulent smoke column, world box [-0.6,0.6] x [0,1.8] x "
                   "[-0.6,0.6]; box: density 1 in the cube [-0.5,0.5]^3; slab: density "
                   "rising linearly with y from 0 to 1 in the same cube; fire: a "
                   "campfire, world box "
                   "[-0.5,0.5] x [0,2] x [-0.5,0.5], with the grids density (voxel "
                   "2/resolution), temperature (thousands of kelvin, voxel 4/resolution, "
                   "a quarter voxel off), flame (voxel 1/resolution) and Cd (vec3s smoke "
                   "colour, voxel 4/resolution)")
        ->required()
        ->check(CLI::IsMember({"cloud", "plume", "smoke", "box", "slab", "fire"}));
    app.add_option("--resolution", o.resolution,
                   "voxels along the longest side of the world box (default 64; the "
                   "voxel size is that side / resolution)")
        ->check(CLI::Range(2, 1024));
    app.add_option("-o,--output", o.output,
                   "output .vdb file (written atomically; replaced if it exists)")
        ->required();
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app(
        "mlt-vdbgen: write a procedural fog volume: one FloatGrid 'density' (class fog "
        "volume, values in [0, 1], background 0; fire: four grids, see KIND), saved as "
        "half floats. The same "
        "arguments always give the same values.\n"
        "Errors print one line 'mlt-vdbgen: <message>' on stderr and exit with code 1 "
        "(2 for an internal error).");
    app.name("mlt-vdbgen");
    Options options;
    AddOptions(app, options);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "mlt-vdbgen: " << e.what() << " (see --help)\n";
        return 1;
    }
    try {
        if (options.kind == "fire") {
            if (options.resolution < 8)
                throw mlt::InputError("", "--resolution",
                                      "fire needs a resolution of at least 8");
            mlt::WriteFireVolume(options.resolution, options.output);
        } else {
            mlt::WriteProceduralVolume(kKinds.at(options.kind), options.resolution,
                                       options.output);
        }
        return 0;
    } catch (const mlt::InputError& e) {
        std::cerr << "mlt-vdbgen: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "mlt-vdbgen: internal error: " << e.what() << "\n";
        return 2;
    }
}
