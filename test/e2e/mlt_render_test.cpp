// The mlt integrator end to end: the same seed gives a bit-identical image with one or
// two threads (films summed in chain order); a time limit stops every chain and still
// gives an image scaled by the mutations done (its chain part then has mean b exactly:
// each step splats a total luminance of one); cancellation and a time limit stop the
// direct image too; statistics reach the metadata; no NaN or Inf contribution on the
// test scenes.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "mlt/scene/scene_parser.h"
#include "support/mlt_scenes.h"

namespace mlt {
namespace {

std::string Scene(const std::string& render) {
    return test::Sized(test::FogBoxScene(), 40, 30,
                       R"(, "integrator": "mlt", "bootstrap_samples": 5000)" + render);
}

TEST(MltRender, OneAndTwoThreadsGiveTheSameImage) {
    const std::string json =
        Scene(R"(, "mutations_per_pixel": 16, "seed": 5, "chains": 24)");
    RenderResult one = test::RenderSceneJson(json, 1),
                 two = test::RenderSceneJson(json, 2);
    ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
    size_t differing = 0;
    for (size_t i = 0; i < one.image.pixels.size(); ++i)
        differing += !(one.image.pixels[i] == two.image.pixels[i]);
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(one.stats.samples, two.stats.samples);
    EXPECT_EQ(one.image.metadata.at("mlt/b"), two.image.metadata.at("mlt/b"));
}

TEST(MltRender, DifferentSeedsGiveDifferentImages) {
    RenderResult a =
        test::RenderSceneJson(Scene(R"(, "mutations_per_pixel": 4, "seed": 1)"));
    RenderResult b =
        test::RenderSceneJson(Scene(R"(, "mutations_per_pixel": 4, "seed": 2)"));
    EXPECT_NE(a.image.metadata.at("mlt/b"), b.image.metadata.at("mlt/b"));
}

TEST(MltRender, TimeLimitStopsTheChainsAndKeepsTheScale) {
    SceneDesc desc = ParseSceneString(Scene(R"(, "mutations_per_pixel": 1e6, "seed": 3)"),
                                      "test.json", ".");
    // 6 s: the direct image (256 samples per pixel here, ~0.1 s in Release, ~0.5 s under
    // the sanitizers) completes within its eighth of the limit, so the image is exactly
    // b plus the full direct image.
    desc.render.timeLimit = 6;
    std::unique_ptr<const mlt::Scene> scene = mlt::Scene::Build(desc);
    auto integrator = MakeIntegrator("mlt", "", "");
    ThreadPool pool(0);
    RenderControl control;
    control.timeLimit = desc.render.timeLimit;
    RenderResult r = integrator->Render(*scene, pool, control);
    EXPECT_TRUE(r.stats.interrupted);
    EXPECT_LT(r.stats.seconds, 12.0);
    EXPECT_GT(r.stats.samples, 0u);
    EXPECT_LT(r.stats.sppDone, 1e6);
    // Chain part: mean luminance b exactly, whatever the number of mutations done.
    desc.render.maxDepth = 0;  // no path for the chains: the directly seen emitters only
    desc.render.timeLimit = 0;
    ThreadPool pool2(0);
    RenderResult direct =
        integrator->Render(*mlt::Scene::Build(desc), pool2, RenderControl{});
    if (r.image.metadata.at("mlt/direct_spp") !=
        direct.image.metadata.at("mlt/direct_spp"))
        GTEST_SKIP() << "the direct image did not complete within its share of the limit "
                        "(a slow machine): the scale cannot be compared";
    double b = std::atof(r.image.metadata.at("mlt/b").c_str());
    EXPECT_GT(b, 0);
    double mean = test::MeanOverPixels(r.image).mean;
    EXPECT_NEAR(mean, b + test::MeanOverPixels(direct.image).mean, 1e-4 * mean);
    EXPECT_EQ(r.image.metadata.at("mlt/rejected_nan_inf"), "0");
}

/// A render whose direct image alone is long (256 x 256 pixels at 256 samples each,
/// 16.8M rays through the fog), stopped by `control` from the start or soon after.
RenderResult RenderStopped(const RenderControl& control) {
    SceneDesc desc = ParseSceneString(
        test::Sized(test::FogBoxScene(), 256, 256,
                    R"(, "integrator": "mlt", "mutations_per_pixel": 2048,
                       "bootstrap_samples": 1000000, "seed": 6)"),
        "test.json", ".");
    ThreadPool pool(0);
    return MakeIntegrator("mlt", "", "")->Render(*mlt::Scene::Build(desc), pool, control);
}

/// Every pixel finite and non-negative, and some light in the image.
void ExpectValidImage(const Image& img) {
    EXPECT_EQ(img.width, 256);
    size_t invalid = 0;
    for (const RGB& c : img.pixels) invalid += !c.IsFinite() || c.HasNegative();
    EXPECT_EQ(invalid, 0u);
    EXPECT_GT(test::MeanOverPixels(img).mean, 0);
}

TEST(MltRender, CancelledBeforeTheStartReturnsAtOnceWithAValidImage) {
    const std::atomic<bool> cancel{true};
    RenderControl control;
    control.cancel = &cancel;
    RenderResult r = RenderStopped(control);
    EXPECT_TRUE(r.stats.interrupted);
    EXPECT_LT(r.stats.seconds, 2.0);
    EXPECT_EQ(r.stats.samples, 0u);  // no chain ran
    // The direct image's first two passes, two samples per pixel, always complete.
    EXPECT_EQ(r.image.metadata.at("mlt/direct_spp"), "2");
    ExpectValidImage(r.image);
}

TEST(MltRender, TimeLimitStopsTheDirectImage) {
    RenderControl control;
    control.timeLimit = 0.3;
    RenderResult r = RenderStopped(control);
    EXPECT_TRUE(r.stats.interrupted);
    EXPECT_LT(r.stats.seconds, 2.5);
    const double spp = std::atof(r.image.metadata.at("mlt/direct_spp").c_str());
    EXPECT_GE(spp, 1.0);
    EXPECT_LT(spp, 256.0);
    ExpectValidImage(r.image);
}

TEST(MltRender, StatisticsAreInTheMetadata) {
    RenderResult r =
        test::RenderSceneJson(Scene(R"(, "mutations_per_pixel": 8, "seed": 4)"));
    for (const char* key :
         {"mlt/b", "mlt/chains", "mlt/mutations", "mlt/mutations_per_second",
          "mlt/rejected_nan_inf", "mlt/acceptance/bidirectional", "mlt/acceptance/sensor",
          "mlt/acceptance/light", "mlt/acceptance/propagation", "mlt/bootstrap_samples"})
        EXPECT_TRUE(r.image.metadata.count(key)) << key;
    EXPECT_EQ(r.image.metadata.at("mlt/rejected_nan_inf"), "0");
    EXPECT_EQ(r.stats.badSamples, 0u);
    EXPECT_EQ(r.stats.samples, uint64_t(8 * 40 * 30));
}

}  // namespace
}  // namespace mlt
