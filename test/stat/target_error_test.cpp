// --target-error (render.target_error, issue 12): a render without a sample cap stops
// at the first whole round whose error figure is reliable and at most the target, and
// its actual error is then close to the target: on fog-room at 48 x 36, max_depth 6,
// target 0.05, the actual relative RMSE must be at most 0.065 (1.3 x the target) for
// pt, bdpt and mlt.
//
// The actual error is measured against a reference: bdpt at 1024 spp (its own error,
// from its variance layer, is about 0.015 and is subtracted from the mean squared
// difference). False-alarm rate: the target is met at a figure <= 0.05, and the figure
// of one render tracks the actual error within a log sd of 0.01 to 0.04 on fog-room
// (test/stat/error_estimate_test.cpp, 150 runs); 1.3 x is then 6.5 sd or more away:
// below 1e-9 per integrator.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mlt/io/metrics.h"
#include "mlt/scene/scene_parser.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

SceneDesc FogRoom(const std::vector<SceneOverride>& extra) {
    std::vector<SceneOverride> o = {
        {"/film/width", "48"}, {"/film/height", "36"}, {"/render/max_depth", "6"}};
    o.insert(o.end(), extra.begin(), extra.end());
    return ParseSceneFile(test::SourcePath("scenes/fog-room.json"), o);
}

/// The actual relative RMSE of `img` against `ref`, less the reference's own variance.
double ActualRelRmse(const Image& img, const Image& ref) {
    double err = 0, sum = 0;
    for (size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            err += Sqr(double(img.pixels[i][c]) - ref.pixels[i][c]) - ref.variance[i][c];
            sum += ref.pixels[i][c];
        }
    const double n = 3.0 * double(img.pixels.size());
    return std::sqrt(std::max(0.0, err / n)) / (sum / n);
}

const Image& Reference() {
    static const Image ref = [] {
        SceneDesc d = FogRoom({{"/render/integrator", "\"bdpt\""},
                               {"/render/spp", "1024"},
                               {"/render/seed", "777"}});
        return test::RenderDescription(d).image;
    }();
    return ref;
}

/// The scene file's own spp and mutations_per_pixel are dropped: no cap.
SceneDesc Uncapped(const std::string& integrator, double target) {
    SceneDesc d = FogRoom({{"/render/integrator", "\"" + integrator + "\""},
                           {"/render/target_error", std::to_string(target)},
                           {"/render/seed", "31"}});
    d.render.sppGiven = d.render.mutationsGiven = false;
    return d;
}

void CheckTarget(const std::string& integrator) {
    const auto start = std::chrono::steady_clock::now();
    const RenderResult r = test::RenderDescription(Uncapped(integrator, 0.05));
    const double actual = ActualRelRmse(r.image, Reference());
    std::printf(
        "%-4s stopped by %s at %.1f spp (or mutations a pixel), figure %.4f "
        "(%s), actual %.4f; %.1f s\n",
        integrator.c_str(), ToString(r.stats.stoppedBy), r.stats.sppDone,
        r.stats.error.relRmse, r.stats.error.Reliability().c_str(), actual,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    EXPECT_EQ(r.stats.stoppedBy, StopReason::TargetError);
    EXPECT_FALSE(r.stats.interrupted);
    EXPECT_TRUE(r.stats.error.reliable);
    EXPECT_LE(r.stats.error.relRmseBound, 0.05);
    EXPECT_LE(actual, 0.065);
}

TEST(TargetError, PtStopsAtTheTargetAndMeetsIt) { CheckTarget("pt"); }
TEST(TargetError, BdptStopsAtTheTargetAndMeetsIt) { CheckTarget("bdpt"); }
TEST(TargetError, MltStopsAtTheTargetAndMeetsIt) { CheckTarget("mlt"); }

/// Scene `name` of scenes/ at `size` x `size`, max_depth 6, bdpt, target 0.05, no cap.
SceneDesc SmallUncapped(const char* name, int size, uint64_t seed) {
    std::vector<SceneOverride> o = {{"/film/width", std::to_string(size)},
                                    {"/film/height", std::to_string(size)},
                                    {"/render/max_depth", "6"},
                                    {"/render/integrator", "\"bdpt\""},
                                    {"/render/target_error", "0.05"},
                                    {"/render/seed", std::to_string(seed)}};
    if (std::string(name) == "cloud-box") o.push_back(test::kCloudBoxTestMarcher);
    SceneDesc d =
        ParseSceneFile(test::SourcePath(std::string("scenes/") + name + ".json"), o);
    d.render.sppGiven = d.render.mutationsGiven = false;
    return d;
}

// cloud-box of the calibration (error_estimate_test.cpp) and cornell, each at 24 x 24,
// with bdpt (pt needs 2400 samples a pixel on cloud-box). No reference is rendered: K
// renders A_k stopped by the rule, with independent seeds, have E[Sum_k (A_k - mean_k
// A)^2] = (K - 1) var A, so the root of the pixels' mean of Sum_k (A_k - mean_k A)^2 /
// (K - 1), over the image mean, is the root mean square of their actual relative
// RMSEs, and must be at most 0.065. At 24 x 24 a few pixels (cloud-box: the lamp's
// edge; cornell: the light seen in the glass) carry much of the error.
// False-alarm rate, measured over seed sets (MLT_TEST_SEED): cloud-box, 5 sets of 2
// renders at 0.74 to 1.20 x the target, log mean -0.10, sd 0.19, so with K = 8 a log
// sd of about 0.095 and 1.3 x 3.8 sd away: about 7e-5; cornell (Sobol sampler), 25
// sets of K = 8 at 0.84 to 1.06 x, log mean -0.076, sd 0.069, 1.3 x 4.9 sd away (t
// with 24 degrees of freedom: 3e-5). About 1e-4 for the test.
// Left out, measured (docs/accuracy.md): volume-caustic, where the rule waits for the
// halves test to accept the caustic's heavy tail, 600 to 18000 samples (4 to 64 s a
// pair; the pairs at 0.79 to 0.91 x).
TEST(TargetError, BdptMeetsTheTargetOnCloudBoxAndCornell) {
    const struct {
        const char* name;
        int renders;
    } scenes[] = {{"cloud-box", 8}, {"cornell", 8}};
    for (const auto& sc : scenes) {
        const auto start = std::chrono::steady_clock::now();
        std::vector<RenderResult> r;
        for (int k = 0; k < sc.renders; ++k)
            r.push_back(test::RenderDescription(
                SmallUncapped(sc.name, 24, test::Seed(41 + uint64_t(k)))));
        const double K = double(sc.renders);
        double spread = 0, sum = 0;
        for (size_t i = 0; i < r[0].image.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                double m = 0;
                for (const RenderResult& x : r) m += x.image.pixels[i][c] / K;
                for (const RenderResult& x : r) spread += Sqr(x.image.pixels[i][c] - m);
                sum += m;
            }
        const double n = 3.0 * double(r[0].image.pixels.size());
        const double actual = std::sqrt(spread / (K - 1) / n) / (sum / n);
        std::printf("%-14s bdpt, %d renders: spp", sc.name, sc.renders);
        for (const RenderResult& x : r) std::printf(" %.0f", x.stats.sppDone);
        std::printf(", figures");
        for (const RenderResult& x : r) std::printf(" %.4f", x.stats.error.relRmse);
        std::printf(
            "; their actual (rms) %.4f, %.2f x the target; %.1f s\n", actual,
            actual / 0.05,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                .count());
        for (const RenderResult& x : r) {
            EXPECT_EQ(x.stats.stoppedBy, StopReason::TargetError) << sc.name;
            EXPECT_LE(x.stats.error.relRmseBound, 0.05) << sc.name;
        }
        EXPECT_LE(actual, 0.065) << sc.name;
    }
}

// Stopping at whole rounds from the render's own figures keeps it deterministic.
TEST(TargetError, IsBitIdenticalForAnyThreadCount) {
    for (const char* integrator : {"pt", "mlt"}) {
        const RenderResult a = test::RenderDescription(Uncapped(integrator, 0.1));
        const RenderResult b = test::RenderDescription(Uncapped(integrator, 0.1), 1);
        EXPECT_EQ(a.stats.samples, b.stats.samples) << integrator;
        EXPECT_TRUE(a.image.pixels == b.image.pixels) << integrator;
    }
}

// A cap given with the target ends the render first when the target is out of reach.
TEST(TargetError, TheSampleCapStillHolds) {
    SceneDesc d = Uncapped("pt", 1e-4);
    d.render.spp = 24;
    d.render.sppGiven = true;
    const RenderResult r = test::RenderDescription(d);
    EXPECT_EQ(r.stats.stoppedBy, StopReason::Done);
    EXPECT_EQ(r.stats.sppDone, 24);
    EXPECT_GT(r.stats.error.relRmse, 1e-4);
}

}  // namespace
}  // namespace mlt
