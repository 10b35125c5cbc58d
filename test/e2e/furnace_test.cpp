// White-furnace checks of the path tracer: inside a closed emitting sphere of Lambert
// albedo a and emission Le, every pixel sees L = Le + a L = Le / (1 - a).
#include <gtest/gtest.h>

#include <sstream>

#include "support/render.h"

namespace mlt {
namespace {

std::string FurnaceScene(float albedo, float emission, const std::string& integrator,
                         int spp) {
    std::ostringstream s;
    s << R"({
      "camera": { "eye": [0.1, -0.2, 0.3], "look_at": [1, 0.5, 0], "up": [0, 1, 0], "fov": 60 },
      "film": { "width": 32, "height": 32 },
      "render": { "integrator": ")" << integrator << R"(", "spp": )" << spp
      << R"(, "max_depth": 200, "seed": 7 },
      "materials": { "wall": { "type": "lambert", "albedo": )" << albedo << R"( } },
      "shapes": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "flip_normals": true,
                    "material": "wall", "emission": )" << emission << R"( } ]
    })";
    return s.str();
}

void CheckFurnace(float albedo, float emission) {
    RenderResult r = test::RenderSceneJson(FurnaceScene(albedo, emission, "pt", 16));
    double expected = emission / (1 - albedo);
    test::PixelMean m = test::MeanOverPixels(r.image);
    EXPECT_EQ(r.stats.badSamples, 0u);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected) << "standard error " << m.stdErr;
    EXPECT_NEAR(m.mean, expected, 4 * m.stdErr) << "mean " << m.mean;
    // The estimator is per pixel, so every channel must agree too (grey scene).
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(test::MeanOverPixels(r.image, c).mean, expected, 0.01 * expected);
}

TEST(Furnace, PathTracerAlbedoHalf) { CheckFurnace(0.5f, 1.0f); }
TEST(Furnace, PathTracerAlbedoPoint8) { CheckFurnace(0.8f, 0.5f); }
TEST(Furnace, PathTracerBlackWalls) { CheckFurnace(0.0f, 2.0f); }

}  // namespace
}  // namespace mlt
