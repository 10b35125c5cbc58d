#pragma once
/// The furnace scenes the pt and bdpt (and mlt) tests share, as JSON text.
///
/// The medium furnace: inside a closed black box that emits 0.75 everywhere, filled with
/// `medium` (a JSON object of the media array) of albedo 1, every pixel is 0.75 whatever
/// the medium does.
///
/// The slab furnaces' scene: a homogeneous slab one unit thick (sigma_a, emission Le)
/// filling the view of a narrow camera, in front of a 20 x 20 black quad that emits
/// `behind` (0: not a light). Camera paths cross the slab within 0.2% of normal
/// incidence (fov 8 degrees): path length kSlabPath.

#include <string>

namespace mlt::test {

constexpr double kSlabPath = 1.0008;

struct SlabSetup {
    std::string integrator = "pt";
    int size = 16;  ///< film width and height
    int spp = 1024;
    double sigmaA = 1, Le = 0, behind = 0;
    std::string renderExtra;  ///< more keys of the render block, e.g. R"(, "chains": 4)"
};

std::string SlabScene(const SlabSetup& s);

/// The medium furnace for `integrator` at size x size pixels, spp samples, marcher
/// `method` (step 0.5), unbounded depth.
std::string BoxFurnaceScene(const std::string& integrator, int size, int spp,
                            const std::string& medium, const std::string& method);

}  // namespace mlt::test
