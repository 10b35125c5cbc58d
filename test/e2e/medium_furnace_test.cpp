// End-to-end checks of volumetric path tracing against closed forms:
// - a medium furnace: a closed box of black walls emitting Le, filled with a
//   non-absorbing medium of any density, shows Le in every pixel;
// - an absorbing slab in front of a uniform emitter shows Le exp(-tau);
// - an emitting, absorbing slab shows Le_V (1 - exp(-sigma_a d)) / sigma_a (pt and mlt),
//   also as a vdb medium whose Le is the blackbody of a constant temperature grid.
// Each check is a t-test of the pixel mean, pixels being independent samples (pt's have
// their own streams; mlt's medium emission is pt-like, see below), at pixels - 1 dof,
// that also asserts the budget resolves 1% of the answer (support/furnace_scenes.h).
// False-alarm rate: 2e-6 per test (Sidak over the marchers of a test: 4 for the VDB
// grid, 1 elsewhere).
#include <gtest/gtest.h>

#include <cmath>

#include "mlt/core/blackbody.h"
#include "mlt/core/transform.h"
#include "mlt/media/vdb_generate.h"
#include "support/furnace_scenes.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

void CheckFurnace(test::Family& family, const std::string& medium,
                  const std::string& method, int size, int spp, double tolerance = 0.01) {
    std::string json = test::BoxFurnaceScene("pt", size, spp, medium, method);
    RenderResult r = test::RenderSceneJson(json);
    EXPECT_EQ(r.stats.badSamples, 0u);
    test::ExpectClosedForm(family, test::PixelSample(r.image), 0.75, tolerance,
                           medium.substr(0, 40) + " " + method);
}

// 16 spp (8 before, which resolved 0.85% only).
TEST(MediumFurnace, ThinHomogeneous) {
    test::Family family(1);
    CheckFurnace(
        family,
        R"({ "type": "homogeneous", "sigma_s": 0.1, "phase": { "type": "hg", "g": 0.6 } })",
        "random_offset", 24, 16);
}

TEST(MediumFurnace, DenseHomogeneousAlbedoOne) {
    // Optical thickness 30 from the centre to a wall: hundreds of scattering events.
    test::Family family(1);
    CheckFurnace(
        family,
        R"({ "type": "homogeneous", "sigma_s": 30, "phase": { "type": "hg", "g": -0.3 } })",
        "random_offset", 24, 2);
}

TEST(MediumFurnace, DenseStronglyForwardSchlickMix) {
    test::Family family(1);
    CheckFurnace(family, R"({ "type": "homogeneous", "sigma_s": 10,
        "phase": { "type": "schlick_mix", "lobes": [ { "k": 0.95, "weight": 0.8 },
                                                     { "k": -0.5, "weight": 0.2 } ] } })",
                 "delta", 24, 2);
}

// 24 x 24 pixels at 16 spp (4 before, which resolved only 2.4%: its 1% bound failed a
// correct renderer now and then); 2% is 1.6 times the resolution now reached.
TEST(MediumFurnace, VdbGridWithEveryStrategy) {
    const std::string medium = test::NoiseVdbMedium(test::TempDir("vdb-furnace"), 6);
    test::Family family(4);
    for (const char* method : {"equidistant", "stratified", "random_offset", "delta"})
        CheckFurnace(family, medium, method, 24, 16, 0.02);
}

// 32 x 32 pixels x 1024 samples: the estimators are Bernoulli-like (a path passes or is
// absorbed); the slack of 0.2% is the spread of the camera paths' lengths through the
// slab about kSlabPath. 16 x 16 before resolved 1.7% and 1.2%, not the 1% they checked:
// now about 0.95% (absorbing, checked at 1.5%) and 0.7% (emitting, at 1%).
TEST(AbsorbingSlab, EmitterSeenThroughItIsAttenuated) {
    test::SlabSetup s;
    s.size = 32;
    s.sigmaA = 1.2;
    s.behind = 2;
    RenderResult r = test::RenderSceneJson(test::SlabScene(s));
    double expected = 2 * std::exp(-1.2 * test::kSlabPath);
    test::Family family(1);
    test::ExpectClosedForm(family, test::PixelSample(r.image), expected, 0.015,
                           "absorbing slab", 0.002 * expected);
}

TEST(EmittingSlab, ShowsItsIntegratedEmission) {
    test::SlabSetup s;
    s.size = 32;
    s.sigmaA = 0.7;
    s.Le = 3;
    RenderResult r = test::RenderSceneJson(test::SlabScene(s));
    double expected = 3 * (1 - std::exp(-0.7 * test::kSlabPath)) / 0.7;
    test::Family family(1);
    test::ExpectClosedForm(family, test::PixelSample(r.image), expected, 0.01,
                           "emitting slab", 0.002 * expected);
}

// The same slab with mlt, whose medium emission is rendered outside the chains by
// camera subpaths (integrators/mlt/medium_emission.h), each pixel on its own stream:
// mutations_per_pixel 2048 gives its most, 256 per pixel; 48 x 48 pixels resolve about
// 0.8% (32 x 32 before: 1.1%).
TEST(EmittingSlab, MltShowsItsIntegratedEmission) {
    test::SlabSetup s;
    s.integrator = "mlt";
    s.size = 48;
    s.spp = 1;
    s.sigmaA = 0.7;
    s.Le = 3;
    s.renderExtra = R"(, "mutations_per_pixel": 2048, "bootstrap_samples": 1024)";
    RenderResult r = test::RenderSceneJson(test::SlabScene(s));
    EXPECT_EQ(r.image.metadata.at("mlt/medium_emission_spp"), "256");
    EXPECT_EQ(r.stats.badSamples, 0u);
    double expected = 3 * (1 - std::exp(-0.7 * test::kSlabPath)) / 0.7;
    test::Family family(1);
    test::ExpectClosedForm(family, test::PixelSample(r.image), expected, 0.01,
                           "mlt emitting slab", 0.002 * expected);
}

// The emitting slab as a vdb medium: a constant density grid (voxel 0.125) clipped to
// the slab, and a constant temperature grid of another voxel size and placement (0.3)
// at 1500 K: Le = intensity * BlackbodyRadiance(1500), the closed form as above in
// each channel (luminance and red checked; 1500 K has almost no blue).
TEST(EmittingSlab, VdbTemperatureShowsPlanckColourTimesItsIntegral) {
    const std::string dir = test::TempDir("vdb-blackbody-slab");
    VdbGridSpec density{"density", [](int, int, int) { return 1.0f; }};
    density.indexToWorld =
        Transform::Translate(Vec3(-1, -1, 0.5f)) * Transform::Scale(Vec3(0.125f));
    density.dims = std::array<int, 3>{17, 17, 17};
    VdbGridSpec temperature{"temperature", [](int, int, int) { return 1.0f; }};
    temperature.indexToWorld =
        Transform::Translate(Vec3(-1.5f, -1.5f, 0)) * Transform::Scale(Vec3(0.3f));
    temperature.dims = std::array<int, 3>{11, 11, 11};
    WriteVdbFromFunctions(dir + "/slab.vdb", {1, 1, 1}, Transform(),
                          {density, temperature});
    test::SlabSetup s;
    s.size = 32;
    std::string json = test::SlabScene(s);
    json = json.substr(0, json.find(R"("media": [)")) + R"("media": [ { "type": "vdb",
      "file": ")" +
           dir + R"(/slab.vdb", "density_scale": 0.7, "sigma_a": 1,
      "sigma_s": 0, "temperature_scale": 1500, "blackbody_intensity": 0.6,
      "bounds": { "min": [-0.9, -0.9, 1], "max": [0.9, 0.9, 2] } } ]
})";
    RenderResult r = test::RenderSceneJson(json);
    EXPECT_EQ(r.stats.badSamples, 0u);
    const RGB Le = BlackbodyRadiance(1500) * 0.6f;
    const double integral = (1 - std::exp(-0.7 * test::kSlabPath)) / 0.7;
    test::Family family(2);
    test::ExpectClosedForm(family, test::PixelSample(r.image), Le.Luminance() * integral,
                           0.01, "blackbody slab, luminance",
                           0.002 * Le.Luminance() * integral);
    test::ExpectClosedForm(family, test::PixelSample(r.image, 0), Le.r * integral, 0.01,
                           "blackbody slab, red", 0.002 * Le.r * integral);
}

}  // namespace
}  // namespace mlt
