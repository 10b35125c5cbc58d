// Metropolis light transport with emitting media (integrators/mlt/medium_emission.h): a
// small room lit by a ceiling light around a VDB "fire" (a density grid and an emission
// grid in one file, scattering albedo 0.6).
// - The chains and the bootstrap never count medium emission: with and without the
//   emission grid, b is the same and the images differ by exactly the emission image.
// - mlt agrees with bdpt: image mean and 16 x 16 block means of 24 independent runs
//   each (32 x 32, bdpt 16 samples per pixel, mlt 64 mutations per pixel and so 16
//   emission subpaths), Welch's t. False-alarm rate 2e-6, Sidak over 6 comparisons
//   (support/stat_rule.h). The MLT run means are not quite normal (b): many short runs
//   rather than a few long ones.
// - 1 and 2 threads give the same image, bit for bit.
// - Stopped after its first pass, the emission image is still unbiased (a z over the
//   2304 pixels' independent differences; false-alarm rate 2e-6); a scene without
//   emitting media renders none.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "mlt/core/transform.h"
#include "mlt/integrators/mlt/medium_emission.h"
#include "mlt/media/vdb_generate.h"
#include "mlt/scene/scene_parser.h"
#include "support/block_stats.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"

namespace mlt {
namespace {

const char* kRoom = R"({
  "camera": { "eye": [0, 1, 3.3], "look_at": [0, 0.85, 0], "up": [0, 1, 0], "fov": 48 },
  "film": { "width": {W}, "height": {H} },
  "render": { "max_depth": 6, "seed": {SEED}, "integrator": "{INTEGRATOR}" {RENDER} },
  "materials": {
    "wall": { "type": "lambert", "albedo": 0.6 },
    "red": { "type": "lambert", "albedo": [0.6, 0.12, 0.08] }
  },
  "shapes": [
    { "type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0], "size": [2, 2], "material": "wall" },
    { "type": "quad", "center": [0, 2, 0], "normal": [0, -1, 0], "size": [2, 2], "material": "wall" },
    { "type": "quad", "center": [0, 1, -1], "normal": [0, 0, 1], "size": [2, 2], "material": "wall" },
    { "type": "quad", "center": [-1, 1, 0], "normal": [1, 0, 0], "size": [2, 2], "material": "red" },
    { "type": "quad", "center": [1, 1, 0], "normal": [-1, 0, 0], "size": [2, 2], "material": "wall" },
    { "type": "quad", "center": [0, 1.99, 0], "normal": [0, -1, 0], "size": [0.5, 0.5],
      "material": "wall", "emission": 16 }
  ],
  "media": [ { "type": "vdb", "file": "{FILE}", "density_scale": 4, "albedo": 0.6,
               "phase": { "type": "hg", "g": 0.3 } {EMISSION} } ]
})";

/// A 20^3 blob of radius 0.45 around (0.1, 0.55, -0.2) with noise, and an emission
/// grid hot in its lower core, written to `dir`/fire.vdb.
std::string WriteFire(const std::string& dir) {
    const std::string file = dir + "/fire.vdb";
    Transform toWorld = Transform::Translate(Vec3(-0.35f, 0.1f, -0.65f)) *
                        Transform::Scale(Vec3(0.9f / 20));
    auto r2 = [](int i, int j, int k) {
        float x = (i - 10) / 10.0f, y = (j - 10) / 10.0f, z = (k - 10) / 10.0f;
        return x * x + y * y + z * z;
    };
    WriteVdbFromFunctions(
        file, {21, 21, 21}, toWorld,
        {{"density",
          [&](int i, int j, int k) {
              float d = r2(i, j, k), noise = float((i * 7 + j * 13 + k * 5) % 5) / 10.0f;
              return d < 0.8f ? (1 - d / 0.8f) * (0.8f + noise) : 0.0f;
          }},
         {"emission", [&](int i, int j, int k) {
              float d = r2(i, j, k);
              return d < 0.4f ? (1 - d / 0.4f) * (j < 10 ? 1.0f : 0.35f) : 0.0f;
          }}});
    return file;
}

constexpr const char* kEmission =
    R"(, "emission_grid": "emission", "emission_scale": 40, "emission": [1, 0.45, 0.12])";

struct RenderSetup {
    std::string integrator = "mlt";
    uint64_t seed = 1;
    int width = 32, height = 32;
    bool emits = true;
    std::string render;  ///< extra render keys, starting with a comma
};

std::string SceneJson(const std::string& file, const RenderSetup& s) {
    std::string json = test::Fill(kRoom, "FILE", file);
    json = test::Fill(json, "EMISSION", s.emits ? kEmission : "");
    json = test::Fill(json, "SEED", std::to_string(s.seed));
    json = test::Fill(json, "INTEGRATOR", s.integrator);
    return test::Sized(json, s.width, s.height, s.render);
}

std::string MltKeys(int mpp, int bootstrapRounds, int pixels, int chains) {
    return ", \"mutations_per_pixel\": " + std::to_string(mpp) +
           ", \"bootstrap_samples\": " + std::to_string(bootstrapRounds * pixels) +
           ", \"chains\": " + std::to_string(chains);
}

RenderResult Render(const std::string& file, const RenderSetup& s, int threads = 0) {
    return test::RenderSceneJson(SceneJson(file, s), threads);
}

TEST(MltEmission, ChainsAndBootstrapIgnoreMediumEmission) {
    const std::string file = WriteFire(test::TempDir("mlt-emission-split"));
    RenderSetup s;
    s.render = MltKeys(64, 2, 32 * 32, 8);
    RenderResult with = Render(file, s);
    s.emits = false;
    RenderResult without = Render(file, s);
    // The same bootstrap (b), the same chains: the emission only adds its own image.
    EXPECT_EQ(with.image.metadata.at("mlt/b"), without.image.metadata.at("mlt/b"));
    EXPECT_EQ(with.image.metadata.at("mlt/medium_emission_spp"), "16");
    EXPECT_EQ(without.image.metadata.at("mlt/medium_emission_spp"), "0");
    EXPECT_EQ(with.stats.samples, without.stats.samples);

    s.emits = true;
    SceneDesc desc = ParseSceneString(SceneJson(file, s), "test.json", ".");
    std::unique_ptr<const Scene> scene = Scene::Build(desc);
    ThreadPool pool(0);
    MediumEmission e =
        RenderMediumEmission(*scene, s.seed, MediumEmissionSpp(*scene), pool, Stop());
    ASSERT_EQ(e.image.pixels.size(), with.image.pixels.size());
    EXPECT_EQ(e.spp, 16);
    EXPECT_EQ(e.samples, 16u * 32 * 32);
    EXPECT_FALSE(e.interrupted);
    size_t differ = 0;
    double emitted = 0;
    for (size_t i = 0; i < e.image.pixels.size(); ++i) {
        differ += !(with.image.pixels[i] == without.image.pixels[i] + e.image.pixels[i]);
        emitted += e.image.pixels[i].Luminance();
    }
    EXPECT_EQ(differ, 0u);
    // The fire is a good part of the image (and not all of it).
    const double total = test::MeanOverPixels(with.image).mean;
    emitted /= double(e.image.pixels.size());
    std::printf("image mean %.4f, of which medium emission %.4f\n", total, emitted);
    EXPECT_GT(emitted, 0.1 * total);
    EXPECT_LT(emitted, 0.8 * total);
}

TEST(MltEmission, AgreesWithBdpt) {
    const std::string file = WriteFire(test::TempDir("mlt-emission-agree"));
    constexpr int kRuns = 24;
    test::RunSamples bdpt, mlt;
    uint64_t bad = 0;
    for (int r = 0; r < kRuns; ++r) {
        RenderSetup s;
        s.integrator = "bdpt";
        s.seed = test::Seed(1000 + uint64_t(r));
        s.render = ", \"spp\": 16";
        bdpt.Add(Render(file, s).image);
        s.integrator = "mlt";
        s.seed = test::Seed(1 + uint64_t(r));
        s.render = MltKeys(64, 4, 32 * 32, 8);
        RenderResult rr = Render(file, s);
        bad += rr.stats.badSamples;
        mlt.Add(rr.image);
    }
    EXPECT_EQ(bad, 0u);
    test::Family family(test::AgreementComparisons(32, 32));
    test::ExpectAgreement(mlt, bdpt, family, "fire room");
}

TEST(MltEmission, SameImageForOneAndTwoThreads) {
    const std::string file = WriteFire(test::TempDir("mlt-emission-threads"));
    RenderSetup s;
    s.width = 24;
    s.height = 20;
    s.render = MltKeys(64, 2, 24 * 20, 8);
    RenderResult one = Render(file, s, 1), two = Render(file, s, 2);
    ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
    EXPECT_EQ(0, std::memcmp(one.image.pixels.data(), two.image.pixels.data(),
                             one.image.pixels.size() * sizeof(RGB)));
    EXPECT_EQ(one.image.metadata.at("mlt/b"), two.image.metadata.at("mlt/b"));
    EXPECT_EQ(one.stats.rays, two.stats.rays);
}

TEST(MltEmission, StoppedAfterTheFirstTwoPassesIsUnbiased) {
    const std::string file = WriteFire(test::TempDir("mlt-emission-stop"));
    RenderSetup s;
    s.width = s.height = 48;
    SceneDesc desc = ParseSceneString(SceneJson(file, s), "test.json", ".");
    std::unique_ptr<const Scene> scene = Scene::Build(desc);
    ThreadPool pool(0);
    // Stopped at once: two samples per pixel (the first two passes always complete, so
    // that the image has a variance layer).
    const std::atomic<bool> cancel{true};
    RenderControl control;
    control.cancel = &cancel;
    MediumEmission once =
        RenderMediumEmission(*scene, test::Seed(5), 64, pool, Stop(control));
    EXPECT_TRUE(once.interrupted);
    EXPECT_EQ(once.samples, uint64_t(2 * 48 * 48));
    // Two samples a pixel: a variance layer from two groups, the pixel loop's word for
    // it alone in the metadata.
    EXPECT_TRUE(once.image.HasVariance());
    EXPECT_EQ(once.image.metadata.size(), 1u);
    EXPECT_EQ(once.image.metadata["error/method"], "groups of samples (8)");
    MediumEmission full = RenderMediumEmission(*scene, test::Seed(6), 64, pool, Stop());
    EXPECT_FALSE(full.interrupted);
    EXPECT_EQ(full.samples, uint64_t(64 * 48 * 48));
    // Pixel by pixel (independent estimates in both images), so that the image's own
    // variation cancels.
    Image diff(48, 48);
    for (size_t i = 0; i < diff.pixels.size(); ++i)
        diff.pixels[i] = once.image.pixels[i] - full.image.pixels[i];
    test::PixelMean d = test::MeanOverPixels(diff);
    std::printf("two samples per pixel minus 64: %+.5f +- %.5f (image mean %.5f)\n",
                d.mean, d.stdErr, test::MeanOverPixels(full.image).mean);
    test::Family family(1);
    EXPECT_TRUE(family.CheckNormal(d.mean / d.stdErr)) << d.mean << " +- " << d.stdErr;
    Image img;
    once.AddMetadata(&img);
    EXPECT_EQ(img.metadata.at("mlt/medium_emission_spp"), "2");
}

TEST(MltEmission, NoneWithoutEmittingMedia) {
    const std::string file = WriteFire(test::TempDir("mlt-emission-none"));
    RenderSetup s;
    s.emits = false;
    SceneDesc desc = ParseSceneString(SceneJson(file, s), "test.json", ".");
    std::unique_ptr<const Scene> scene = Scene::Build(desc);
    ThreadPool pool(1);
    EXPECT_EQ(MediumEmissionSpp(*scene), 0);
    MediumEmission e = RenderMediumEmission(*scene, 1, 64, pool, Stop());
    EXPECT_TRUE(e.image.pixels.empty());
    EXPECT_EQ(e.samples, 0u);
    EXPECT_EQ(e.rays, 0u);
}

}  // namespace
}  // namespace mlt
