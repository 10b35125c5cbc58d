// The furnace scenes of furnace_test.cpp and medium_furnace_test.cpp, rendered by
// bdpt: every strategy must add up to the closed form.
// - a closed emitting Lambert sphere of albedo a shows Le / (1 - a);
// - a closed box of black emitting walls around a non-absorbing medium shows Le;
// - an absorbing slab shows Le exp(-tau), an emitting one Le_V (1 - exp(-tau)) / sigma_a.
// Pixels are independent samples for bdpt as for pt, except for the light-tracing
// splats, which land anywhere: the standard error over pixels is then a slight
// underestimate, so the checks also hold the 1% bound of the earlier issues.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "mlt/media/vdb_generate.h"
#include "support/furnace_scenes.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

void ExpectMean(const RenderResult& r, double expected, double tolerance,
                const std::string& what) {
    test::PixelMean m = test::MeanOverPixels(r.image);
    EXPECT_EQ(r.stats.badSamples, 0u) << what;
    EXPECT_NEAR(m.mean, expected, 4 * m.stdErr + 0.002 * expected)
        << what << ", standard error " << m.stdErr;
    EXPECT_NEAR(m.mean, expected, tolerance * expected) << what;
    std::cout << "[bdpt furnace] " << what << ": " << m.mean << " +- " << m.stdErr
              << " (expected " << expected << ")\n";
}

std::string SphereFurnace(float albedo, float emission, int spp) {
    std::ostringstream s;
    s << R"({
      "camera": { "eye": [0.1, -0.2, 0.3], "look_at": [1, 0.5, 0], "up": [0, 1, 0], "fov": 60 },
      "film": { "width": 32, "height": 32 },
      "render": { "integrator": "bdpt", "spp": )"
      << spp << R"(, "max_depth": 200, "seed": 7 },
      "materials": { "wall": { "type": "lambert", "albedo": )"
      << albedo << R"( } },
      "shapes": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "flip_normals": true,
                    "material": "wall", "emission": )"
      << emission << R"( } ]
    })";
    return s.str();
}

void CheckSphereFurnace(float albedo, float emission) {
    RenderResult r = test::RenderSceneJson(SphereFurnace(albedo, emission, 8));
    ExpectMean(r, emission / (1 - albedo), 0.01,
               "sphere albedo " + std::to_string(albedo));
}

TEST(BdptFurnace, SphereAlbedoHalf) { CheckSphereFurnace(0.5f, 1.0f); }
TEST(BdptFurnace, SphereAlbedoPoint8) { CheckSphereFurnace(0.8f, 0.5f); }
TEST(BdptFurnace, SphereBlackWalls) { CheckSphereFurnace(0.0f, 2.0f); }

void CheckMediumFurnace(const std::string& medium, const std::string& method, int size,
                        int spp) {
    std::string json = test::BoxFurnaceScene("bdpt", size, spp, medium, method);
    ExpectMean(test::RenderSceneJson(json), 0.75, 0.01, medium + " " + method);
}

TEST(BdptFurnace, ThinHomogeneousMedium) {
    CheckMediumFurnace(
        R"({ "type": "homogeneous", "sigma_s": 0.1, "phase": { "type": "hg", "g": 0.6 } })",
        "random_offset", 24, 8);
}

// medium_furnace_test's dense case has optical radius 30 and albedo 1: subpaths of
// a thousand vertices and more, all pairs connected; bdpt's per-sample standard
// deviation is then about 12 times its mean (pt's is far below 1) at 50 ms a sample,
// beyond any bounded test. Optical radius 2 keeps hundreds of strategies per sample.
TEST(BdptFurnace, DenserHomogeneousMediumAlbedoOne) {
    CheckMediumFurnace(
        R"({ "type": "homogeneous", "sigma_s": 2, "phase": { "type": "hg", "g": -0.3 } })",
        "random_offset", 64, 64);
}

TEST(BdptFurnace, DenseForwardSchlickMixWithDeltaTracking) {
    CheckMediumFurnace(R"({ "type": "homogeneous", "sigma_s": 10,
        "phase": { "type": "schlick_mix", "lobes": [ { "k": 0.95, "weight": 0.8 },
                                                     { "k": -0.5, "weight": 0.2 } ] } })",
                       "delta", 16, 2);
}

// Density scale 2 (pt's test has 6, where bdpt's per-sample deviation is three times
// larger and a 1% check would take a minute).
TEST(BdptFurnace, VdbGridWithEveryStrategy) {
    std::string dir = test::TempDir("bdpt-vdb-furnace");
    Transform toWorld =
        Transform::Translate(Vec3(-0.9f)) * Transform::Scale(Vec3(1.8f / 16));
    WriteVdbFromFunction(dir + "/noise.vdb", "density", {17, 17, 17}, toWorld,
                         [](int i, int j, int k) {
                             return float(((i * 7 + j * 13 + k * 5) % 11) + 1) / 11.0f;
                         });
    std::string medium = R"({ "type": "vdb", "file": ")" + dir +
                         R"(/noise.vdb", "density_scale": 2, "albedo": 1 })";
    for (const char* method : {"equidistant", "stratified", "random_offset", "delta"})
        CheckMediumFurnace(medium, method, 64, 16);
}

TEST(BdptFurnace, AbsorbingSlab) {
    test::SlabSetup s;
    s.integrator = "bdpt";
    s.spp = 256;
    s.sigmaA = 1.2;
    s.behind = 2;
    ExpectMean(test::RenderSceneJson(test::SlabScene(s)), 2 * std::exp(-1.2 * test::kSlabPath),
               0.01, "absorbing slab");
}

TEST(BdptFurnace, EmittingSlab) {
    test::SlabSetup s;
    s.integrator = "bdpt";
    s.sigmaA = 0.7;
    s.Le = 3;
    ExpectMean(test::RenderSceneJson(test::SlabScene(s)),
               3 * (1 - std::exp(-0.7 * test::kSlabPath)) / 0.7, 0.01, "emitting slab");
}

}  // namespace
}  // namespace mlt
