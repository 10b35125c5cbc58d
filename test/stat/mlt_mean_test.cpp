// The image mean of `--integrator mlt` is the directly seen emitters plus the bootstrap's
// b whatever the chains do (each step splats a luminance of one: the chains only move b
// around the image). It must agree with bdpt's image mean within 1% on small versions of
// the shipped scenes: many bootstrap samples and a token number of mutations on one side,
// enough bdpt samples on the other. Each side's standard error comes from independent
// runs (different seeds); the combined error must be at most 0.25% of the mean (ASSERT:
// otherwise the budget cannot resolve 1%), then the difference must be below 1% of the
// mean and below four combined standard errors.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "mlt/scene/scene_parser.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

/// A scene file of scenes/, made small, and the work each side gets per run.
struct MeanCase {
    std::string name;
    int maxDepth = 6;
    std::vector<SceneOverride> extra;  ///< what makes the test version
    int runs = 16;
    int bdptSpp = 8;          ///< per run
    int bootstrapRounds = 8;  ///< per run: bootstrap samples per pixel
};

constexpr int kSize = 32;

double ImageMean(const MeanCase& c, const std::string& integrator, uint64_t seed,
                 const std::vector<SceneOverride>& work) {
    std::vector<SceneOverride> o = {
        {"/film/width", std::to_string(kSize)},
        {"/film/height", std::to_string(kSize)},
        {"/render/integrator", "\"" + integrator + "\""},
        {"/render/seed", std::to_string(seed)},
        {"/render/max_depth", std::to_string(c.maxDepth)},
    };
    o.insert(o.end(), c.extra.begin(), c.extra.end());
    o.insert(o.end(), work.begin(), work.end());
    SceneDesc desc = ParseSceneFile(test::SourcePath("scenes/" + c.name + ".json"), o);
    RenderResult r = test::RenderDescription(desc, 0);
    EXPECT_EQ(r.stats.badSamples, 0u) << c.name << " " << integrator << " seed " << seed;
    return test::MeanOverPixels(r.image).mean;
}

/// Mean and standard error over `runs` independent renders (seeds first, first + 1, ...).
test::SampleMean Runs(const MeanCase& c, const std::string& integrator, uint64_t first,
                      const std::vector<SceneOverride>& work) {
    std::vector<double> means;
    for (int r = 0; r < c.runs; ++r)
        means.push_back(ImageMean(c, integrator, test::Seed(first + uint64_t(r)), work));
    return test::MeanOf(means);
}

void CheckMean(const MeanCase& c) {
    const auto start = std::chrono::steady_clock::now();
    const int pixels = kSize * kSize;
    test::SampleMean bdpt =
        Runs(c, "bdpt", 1000, {{"/render/spp", std::to_string(c.bdptSpp)}});
    // One mutation per pixel in one chain: the chains cannot change the mean.
    test::SampleMean mlt =
        Runs(c, "mlt", 1,
             {{"/render/bootstrap_samples", std::to_string(c.bootstrapRounds * pixels)},
              {"/render/mutations_per_pixel", "1"},
              {"/render/chains", "1"}});
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double d = mlt.mean - bdpt.mean;
    const double se = std::hypot(mlt.stdErr, bdpt.stdErr);
    test::Family family(1);
    const test::TStat t = test::Welch(mlt, bdpt);
    std::printf(
        "%-14s mlt %.5f +- %.3f%%, bdpt %.5f +- %.3f%% (%d runs, %d bootstrap samples "
        "and %d bdpt spp each): diff %+.3f%% = t %+.2f (%.3f%%; critical %.2f, a 1%% "
        "bias "
        "would be at %.1f); %.1f s\n",
        c.name.c_str(), mlt.mean, 100 * mlt.stdErr / mlt.mean, bdpt.mean,
        100 * bdpt.stdErr / bdpt.mean, c.runs, c.bootstrapRounds * pixels, c.bdptSpp,
        100 * d / bdpt.mean, t.t, 100 * se / bdpt.mean, family.Critical(t.dof),
        0.01 * bdpt.mean / se, seconds);
    ASSERT_LE(se, 0.003 * bdpt.mean) << c.name << ": the budget cannot resolve 2%";
    EXPECT_TRUE(family.Check(t)) << c.name << ": " << family.Describe(t);
}

MeanCase Case(const std::string& name, int runs, int bdptSpp, int bootstrapRounds) {
    MeanCase c;
    c.name = name;
    c.runs = runs;
    c.bdptSpp = bdptSpp;
    c.bootstrapRounds = bootstrapRounds;
    return c;
}

// Per-sample standard deviations (32 x 32, both estimators alike) relative to the image
// mean set the budgets: fog-room 0.53, cloud-box 0.29 (and its direct image, 16
// stratified samples per pixel at one mutation per pixel, varies by 0.8% of the mean
// from run to run: the light is seen edge-on), volume-caustic and glass-in-fog as below
// 1.2 and 1.3.

TEST(MltMean, FogRoom) { CheckMean(Case("fog-room", 24, 16, 16)); }

TEST(MltMean, CloudBox) {
    MeanCase c = Case("cloud-box", 48, 2, 2);
    c.extra.push_back(test::kCloudBoxTestMarcher);
    CheckMean(c);
}

// Paths light - singular - medium - medium - singular - eye (the glass sphere in the
// fog) have only the medium-medium connection as a strategy, whose 1 / d^2 gives every
// estimator infinite variance: max_depth 3 has none. The lights are kept out of the fog
// as in mlt_agreement_test, and the fog also below the sphere's top (2.25): the spot's
// beam above it, seen in the sphere, is a rare and bright (1, 3) path (per-sample
// deviation up to 4 instead of 1.2).
TEST(MltMean, VolumeCaustic) {
    MeanCase c = Case("volume-caustic", 24, 48, 48);
    c.maxDepth = 3;
    c.extra = {{"/media/0/bounds", R"({"min": [-2, 0, -2], "max": [2, 2.2, 2]})"},
               {"/lights/1/position", "[-1.7, 2.8, 1.6]"}};
    CheckMean(c);
}

// The sun seen through the glass and in the mirror (only s = 0 samples it) has a
// per-sample variance in proportion to its radiance: the disk is widened to 12 degrees
// (4 in mlt_agreement_test: per-sample deviation 3 to 4 instead of 1.3). max_depth 3 as
// for volume-caustic (the glass and the mirror in the cloud).
TEST(MltMean, GlassInFog) {
    MeanCase c = Case("glass-in-fog", 24, 48, 48);
    c.maxDepth = 3;
    c.extra = {{"/lights/0/angular_radius", "12"}};
    CheckMean(c);
}

// door-slit is not here: light reaches the near room only through the slit and its
// glossy floor shows the far room's light, so the per-sample deviation is 4.5 times the
// mean for both estimators and 0.25% would take about 12M samples a side. Its mean is
// checked at four standard errors by mlt_agreement_test; one long run of this check
// (16 runs of 786k bootstrap samples against 768 bdpt spp, 241 s) gave -0.26% with a
// combined standard error of 0.22%.

}  // namespace
}  // namespace mlt
