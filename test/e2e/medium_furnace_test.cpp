// End-to-end checks of volumetric path tracing against closed forms:
// - a medium furnace: a closed box of black walls emitting Le, filled with a
//   non-absorbing medium of any density, shows Le in every pixel;
// - an absorbing slab in front of a uniform emitter shows Le exp(-tau);
// - an emitting, absorbing slab shows Le_V (1 - exp(-sigma_a d)) / sigma_a (pt and mlt).
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "mlt/media/vdb_generate.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

const char* kBoxFurnace = R"({
  "camera": { "eye": [0.1, 0.2, -0.1], "look_at": [1, 0.3, 0.5], "up": [0, 1, 0], "fov": 70 },
  "film": { "width": 24, "height": 24 },
  "render": { "integrator": "pt", "spp": SPP, "max_depth": 1000000, "seed": 3,
              "marcher": { "method": "METHOD", "step": 0.5 } },
  "materials": { "black": { "type": "lambert", "albedo": 0 } },
  "shapes": [ { "type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "flip_normals": true,
                "material": "black", "emission": 0.75 } ],
  "media": [ MEDIUM ]
})";

std::string Fill(std::string s, const std::string& key, const std::string& value) {
    size_t at = s.find(key);
    EXPECT_NE(at, std::string::npos) << key;
    if (at != std::string::npos) s.replace(at, key.size(), value);
    return s;
}

void CheckFurnace(const std::string& medium, const std::string& method, int spp) {
    std::string json = Fill(Fill(Fill(kBoxFurnace, "MEDIUM", medium), "METHOD", method), "SPP",
                            std::to_string(spp));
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
const char* kSlab = R"({
  "camera": { "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 8 },
  "film": { "width": 16, "height": 16 },
  "render": { "integrator": "pt", "spp": SPP, "seed": 11 },
  "materials": { "black": { "type": "lambert", "albedo": 0 } },
  "shapes": [ EMITTER ],
  "media": [ { "type": "homogeneous", "sigma_a": SIGMA, "emission": LE,
               "bounds": { "min": [-5, -5, 1], "max": [5, 5, 2] } } ]
})";

TEST(AbsorbingSlab, EmitterSeenThroughItIsAttenuated) {
    std::string json = Fill(Fill(Fill(Fill(kSlab, "SPP", "1024"), "SIGMA", "1.2"), "LE", "0"),
                            "EMITTER", R"({ "type": "quad", "center": [0, 0, -1],
        "normal": [0, 0, 1], "size": [20, 20], "material": "black", "emission": 2 })");
    RenderResult r = test::RenderSceneJson(json);
    test::PixelMean m = test::MeanOverPixels(r.image);
    // Paths cross the 1-unit slab within 0.2% of normal incidence (fov 8 degrees).
    double expected = 2 * std::exp(-1.2 * 1.0008);
    EXPECT_NEAR(m.mean, expected, 4 * m.stdErr + 0.002 * expected);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected);
}

TEST(EmittingSlab, ShowsItsIntegratedEmission) {
    std::string json = Fill(Fill(Fill(Fill(kSlab, "SPP", "1024"), "SIGMA", "0.7"), "LE", "3"),
                            "EMITTER", R"({ "type": "quad", "center": [0, 0, -1],
        "normal": [0, 0, 1], "size": [20, 20], "material": "black" })");
    RenderResult r = test::RenderSceneJson(json);
    test::PixelMean m = test::MeanOverPixels(r.image);
    double expected = 3 * (1 - std::exp(-0.7 * 1.0008)) / 0.7;
    EXPECT_NEAR(m.mean, expected, 4 * m.stdErr + 0.002 * expected);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected);
}

// The same slab with mlt, whose medium emission is rendered outside the chains by
// camera subpaths (integrators/mlt/medium_emission.h): mutations_per_pixel 2048 gives
// its most, 256 per pixel; 32 x 32 pixels keep four standard errors under 1%.
TEST(EmittingSlab, MltShowsItsIntegratedEmission) {
    std::string json = Fill(Fill(Fill(Fill(kSlab, "SPP", "1"), "SIGMA", "0.7"), "LE", "3"),
                            "EMITTER", R"({ "type": "quad", "center": [0, 0, -1],
        "normal": [0, 0, 1], "size": [20, 20], "material": "black" })");
    json = Fill(json, R"("integrator": "pt")",
                R"("integrator": "mlt", "mutations_per_pixel": 2048, "bootstrap_samples": 1024)");
    json = Fill(json, R"("width": 16, "height": 16)", R"("width": 32, "height": 32)");
    RenderResult r = test::RenderSceneJson(json);
    test::PixelMean m = test::MeanOverPixels(r.image);
    EXPECT_EQ(r.image.metadata.at("mlt/medium_emission_spp"), "256");
    EXPECT_EQ(r.stats.badSamples, 0u);
    double expected = 3 * (1 - std::exp(-0.7 * 1.0008)) / 0.7;
    std::printf("mlt emitting slab: %.5f +- %.5f, expected %.5f\n", m.mean, m.stdErr, expected);
    EXPECT_NEAR(m.mean, expected, 4 * m.stdErr + 0.002 * expected);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected);
}

}  // namespace
}  // namespace mlt
