// White-furnace checks of the path tracer: inside a closed emitting sphere of Lambert
// albedo a and emission Le, every pixel sees L = Le + a L = Le / (1 - a).
// Each check is a t-test of the pixel mean (pt's pixels are independent samples: 1024
// of them, so t at 1023 dof) that also asserts the budget resolves 1% of the answer.
// False-alarm rate: 2e-6 per test (Sidak over 4 comparisons: luminance, r, g, b).
#include <gtest/gtest.h>

#include "support/furnace_scenes.h"
#include "support/render.h"

namespace mlt {
namespace {

void CheckFurnace(float albedo, float emission, int spp) {
    const std::string render = R"("integrator": "pt", "spp": )" + std::to_string(spp) +
                               R"(, "max_depth": 200, "seed": )" +
                               std::to_string(test::Seed(7));
    RenderResult r =
        test::RenderSceneJson(test::SphereFurnaceScene(albedo, emission, 32, render));
    double expected = emission / (1 - albedo);
    EXPECT_EQ(r.stats.badSamples, 0u);
    test::Family family(4);
    test::ExpectClosedForm(family, test::PixelSample(r.image), expected, 0.01,
                           "luminance");
    // The estimator is per pixel, so every channel must agree too (grey scene).
    for (int c = 0; c < 3; ++c)
        test::ExpectClosedForm(family, test::PixelSample(r.image, c), expected, 0.01,
                               "channel " + std::to_string(c));
}

// At 16 spp (all three before) albedo 0.5 resolved 0.86%, albedo 0.8 only 2.7%: its 1%
// bound was two standard errors. 32 and 256 spp resolve about 0.6% and 0.7%.
TEST(Furnace, PathTracerAlbedoHalf) { CheckFurnace(0.5f, 1.0f, 32); }
TEST(Furnace, PathTracerAlbedoPoint8) { CheckFurnace(0.8f, 0.5f, 256); }
TEST(Furnace, PathTracerBlackWalls) { CheckFurnace(0.0f, 2.0f, 16); }

}  // namespace
}  // namespace mlt
