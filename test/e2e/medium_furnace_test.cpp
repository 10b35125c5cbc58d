// End-to-end checks of volumetric path tracing against closed forms:
// - a medium furnace: a closed box of black walls emitting Le, filled with a
//   non-absorbing medium of any density, shows Le in every pixel;
// - an absorbing slab in front of a uniform emitter shows Le exp(-tau);
// - an emitting, absorbing slab shows Le_V (1 - exp(-sigma_a d)) / sigma_a (pt and mlt).
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "mlt/media/vdb_generate.h"
#include "support/furnace_scenes.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

void CheckFurnace(const std::string& medium, const std::string& method, int spp) {
    std::string json = test::BoxFurnaceScene("pt", 24, spp, medium, method);
    RenderResult r = test::RenderSceneJson(json);
    test::PixelMean m = test::MeanOverPixels(r.image);
    EXPECT_EQ(r.stats.badSamples, 0u);
    EXPECT_NEAR(m.mean, 0.75, 4 * m.stdErr) << medium << " " << method;
    EXPECT_NEAR(m.mean, 0.75, 0.01 * 0.75) << medium << " " << method;
}

TEST(MediumFurnace, ThinHomogeneous) {
    CheckFurnace(R"({ "type": "homogeneous", "sigma_s": 0.1, "phase": { "type": "hg", "g": 0.6 } })",
                 "random_offset", 8);
}

TEST(MediumFurnace, DenseHomogeneousAlbedoOne) {
    // Optical thickness 30 from the centre to a wall: hundreds of scattering events.
    CheckFurnace(R"({ "type": "homogeneous", "sigma_s": 30, "phase": { "type": "hg", "g": -0.3 } })",
                 "random_offset", 2);
}

TEST(MediumFurnace, DenseStronglyForwardSchlickMix) {
    CheckFurnace(R"({ "type": "homogeneous", "sigma_s": 10,
        "phase": { "type": "schlick_mix", "lobes": [ { "k": 0.95, "weight": 0.8 },
                                                     { "k": -0.5, "weight": 0.2 } ] } })",
                 "delta", 2);
}

TEST(MediumFurnace, VdbGridWithEveryStrategy) {
    std::string dir = test::TempDir("vdb-furnace");
    // A 16^3 noisy density grid filling most of the box.
    Transform toWorld = Transform::Translate(Vec3(-0.9f)) * Transform::Scale(Vec3(1.8f / 16));
    WriteVdbFromFunction(dir + "/noise.vdb", "density", {17, 17, 17}, toWorld,
                         [](int i, int j, int k) {
                             return float(((i * 7 + j * 13 + k * 5) % 11) + 1) / 11.0f;
                         });
    std::string medium = R"({ "type": "vdb", "file": ")" + dir +
                         R"(/noise.vdb", "density_scale": 6, "albedo": 1 })";
    for (const char* method : {"equidistant", "stratified", "random_offset", "delta"})
        CheckFurnace(medium, method, 4);
}

// 16 x 16 pixels x 1024 samples: the estimators are Bernoulli-like (a path passes or is
// absorbed), so this many keep four standard errors under 1% of the answer.
TEST(AbsorbingSlab, EmitterSeenThroughItIsAttenuated) {
    test::SlabSetup s;
    s.sigmaA = 1.2;
    s.behind = 2;
    RenderResult r = test::RenderSceneJson(test::SlabScene(s));
    test::PixelMean m = test::MeanOverPixels(r.image);
    double expected = 2 * std::exp(-1.2 * test::kSlabPath);
    EXPECT_NEAR(m.mean, expected, 4 * m.stdErr + 0.002 * expected);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected);
}

TEST(EmittingSlab, ShowsItsIntegratedEmission) {
    test::SlabSetup s;
    s.sigmaA = 0.7;
    s.Le = 3;
    RenderResult r = test::RenderSceneJson(test::SlabScene(s));
    test::PixelMean m = test::MeanOverPixels(r.image);
    double expected = 3 * (1 - std::exp(-0.7 * test::kSlabPath)) / 0.7;
    EXPECT_NEAR(m.mean, expected, 4 * m.stdErr + 0.002 * expected);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected);
}

// The same slab with mlt, whose medium emission is rendered outside the chains by
// camera subpaths (integrators/mlt/medium_emission.h): mutations_per_pixel 2048 gives
// its most, 256 per pixel; 32 x 32 pixels keep four standard errors under 1%.
TEST(EmittingSlab, MltShowsItsIntegratedEmission) {
    test::SlabSetup s;
    s.integrator = "mlt";
    s.size = 32;
    s.spp = 1;
    s.sigmaA = 0.7;
    s.Le = 3;
    s.renderExtra = R"(, "mutations_per_pixel": 2048, "bootstrap_samples": 1024)";
    RenderResult r = test::RenderSceneJson(test::SlabScene(s));
    test::PixelMean m = test::MeanOverPixels(r.image);
    EXPECT_EQ(r.image.metadata.at("mlt/medium_emission_spp"), "256");
    EXPECT_EQ(r.stats.badSamples, 0u);
    double expected = 3 * (1 - std::exp(-0.7 * test::kSlabPath)) / 0.7;
    std::printf("mlt emitting slab: %.5f +- %.5f, expected %.5f\n", m.mean, m.stdErr, expected);
    EXPECT_NEAR(m.mean, expected, 4 * m.stdErr + 0.002 * expected);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected);
}

}  // namespace
}  // namespace mlt
