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

#include <cstdint>
#include <string>

#include "mlt/core/image.h"
#include "support/stat_rule.h"

namespace mlt::test {

constexpr double kSlabPath = 1.0008;

struct SlabSetup {
    std::string integrator = "pt";
    int size = 16;  ///< film width and height
    int spp = 1024;
    double sigmaA = 1, Le = 0, behind = 0;
    std::string renderExtra;  ///< more keys of the render block, e.g. R"(, "chains": 4)"
    uint64_t seed = 11;       ///< the scene's seed is Seed(seed)
};

std::string SlabScene(const SlabSetup& s);

/// The medium furnace for `integrator` at size x size pixels, spp samples, marcher
/// `method` (step 0.5), unbounded depth, seed Seed(seed).
std::string BoxFurnaceScene(const std::string& integrator, int size, int spp,
                            const std::string& medium, const std::string& method,
                            uint64_t seed = 3);

/// The sphere furnace: a closed emitting sphere of Lambert albedo a and emission Le
/// (every pixel sees Le / (1 - a)) at size x size pixels; `render` holds the keys of
/// the render block (integrator, samples, seed, depth).
std::string SphereFurnaceScene(float albedo, float emission, int size,
                               const std::string& render);

/// A 16^3 noisy density grid filling most of the medium furnace's box, written to
/// dir/noise.vdb, as a medium object of albedo 1 and density scale `densityScale`.
std::string NoiseVdbMedium(const std::string& dir, double densityScale);

/// The pixels of `img` as independent samples of one channel (-1: luminance): true for
/// pt, whose pixels have their own random streams, not for bdpt's light-tracing splats
/// or mlt's chains (use independent runs there).
SampleMean PixelSample(const Image& img, int channel = -1);

/// A Monte Carlo estimate `m` against its closed form, one comparison of `family`:
/// passes when |mean - expected| - slack is within the family's critical t at m's
/// degrees of freedom, `slack` being a deterministic allowance (the slab's spread of
/// path lengths; float rounding, 1e-6 relative, is always added). It also asserts that
/// the budget resolves `tolerance` (relative to expected): crit * SE + slack must not
/// exceed it, so that the test has at least the power of the fixed bound it replaced.
void ExpectClosedForm(Family& family, const SampleMean& m, double expected,
                      double tolerance, const std::string& what, double slack = 0);

}  // namespace mlt::test
