// A render's own error figure (EstimateError: the estimated relative RMSE from its
// variance layer, docs/accuracy.md) against its actual relative RMSE, on small versions
// of cornell (64 x 64: glass, mirror, a small light seen directly, so heavy-tailed
// pixels), fog-room (48 x 36), cloud-box (32 x 32: a dense cloud, HG phase, the lamp
// seen directly) and volume-caustic (32 x 32: a point light through glass into fog),
// max_depth 6, for pt, bdpt and mlt: the median over the runs (different seeds) of
// estimate / actual must lie within [0.75, 1.33] for pt and bdpt and within [0.5, 2]
// for mlt (issue 12).
//
// The long reference of run i is the mean of the other runs (14 to 30 times its
// samples); its own variance, the other runs' per-pixel sample variance over their
// number, is subtracted from the mean squared difference, so that the actual error is
// measured without any variance layer.
//
// False-alarm rate. A run's ratio varies from seed to seed: on cornell a few pixels (the
// light seen in the glass and the chrome) carry much of the error. Over 150 runs of
// each (6 seed sets, MLT_TEST_SEED=0..5), the log ratio had a deviation of 0.09 to 0.14
// for pt, 0.12 to 0.18 for bdpt and 0.16 to 0.23 for mlt on cornell, 0.01 to 0.04 on
// fog-room, its mean within 0.07 of 0; beyond the band fell 1 pt run (above), 8 bdpt
// runs (6 below, 2 above) and no mlt run. The median of n runs leaves the band only when
// n/2 + 1 of them fall beyond one end: for bdpt on cornell, with 0.08 a run (twice the
// rate seen), C(25, 13) 0.08^13 0.92^12 = 1e-8; fog-room's 9 runs lie within 4% of 1.
// On cloud-box and volume-caustic, 75 runs each (5 seed sets): log sd 0.18 / 0.10 (pt),
// 0.13 / 0.06 (bdpt), 0.20 / 0.34 (mlt), mean within 0.05 of 0; beyond one end at most
// 6 pt runs (cloud-box, below), 3 bdpt (cloud-box, above), 3 mlt (volume-caustic,
// below). With twice those rates: C(31, 16) 0.16^16 0.84^15 = 4e-6 (pt, 31 runs),
// C(15, 8) 0.08^8 0.92^7 = 6e-6 (bdpt, 15), C(25, 13) 0.08^13 0.92^12 = 1e-7 (mlt, 25);
// the others lower. Every case below 2e-5 (four scenes at 5e-6 or less each). Budget:
// 18, 20 and 28 s for pt, bdpt and mlt in Release on 2 idle cores.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "mlt/io/metrics.h"
#include "mlt/scene/scene_parser.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

/// A scene file of scenes/ at a small size.
struct SceneSize {
    const char* name;
    int width, height;
};
constexpr SceneSize kCornell{"cornell", 64, 64}, kFogRoom{"fog-room", 48, 36},
    kCloudBox{"cloud-box", 32, 32}, kCaustic{"volume-caustic", 32, 32};

Image Render(const SceneSize& s, const std::string& integrator, uint64_t seed,
             const std::vector<SceneOverride>& work) {
    std::vector<SceneOverride> o = {
        {"/film/width", std::to_string(s.width)},
        {"/film/height", std::to_string(s.height)},
        {"/render/integrator", "\"" + integrator + "\""},
        {"/render/seed", std::to_string(seed)},
        {"/render/max_depth", "6"},
    };
    if (std::string(s.name) == "cloud-box") o.push_back(test::kCloudBoxTestMarcher);
    o.insert(o.end(), work.begin(), work.end());
    SceneDesc desc =
        ParseSceneFile(test::SourcePath(std::string("scenes/") + s.name + ".json"), o);
    RenderResult r = test::RenderDescription(desc, 0);
    EXPECT_TRUE(r.image.HasVariance()) << s.name << " " << integrator;
    return r.image;
}

/// The actual relative RMSE of run i against the mean of the others (see the top).
double ActualRelRmse(const std::vector<Image>& runs, size_t i) {
    const double n = double(runs.size() - 1);
    double err = 0, sum = 0;
    for (size_t p = 0; p < runs[i].pixels.size(); ++p) {
        for (int c = 0; c < 3; ++c) {
            double s = 0, s2 = 0;
            for (size_t j = 0; j < runs.size(); ++j) {
                if (j == i) continue;
                s += runs[j].pixels[p][c];
                s2 += double(runs[j].pixels[p][c]) * runs[j].pixels[p][c];
            }
            const double mean = s / n, var = (s2 - n * mean * mean) / (n - 1);
            err += Sqr(runs[i].pixels[p][c] - mean) - var / n;
            sum += mean;
        }
    }
    const double values = 3.0 * double(runs[i].pixels.size());
    return std::sqrt(std::max(0.0, err / values)) / (sum / values);
}

/// `runs` renders of `s` with `integrator` and `work`: the median of estimate / actual
/// within [lo, hi].
void CheckScene(const SceneSize& s, int count, const std::string& integrator,
                const std::vector<SceneOverride>& work, double lo, double hi) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<Image> runs;
    for (int i = 0; i < count; ++i)
        runs.push_back(Render(s, integrator, test::Seed(9100 + uint64_t(i)), work));
    std::vector<double> ratios, logs;
    for (size_t i = 0; i < runs.size(); ++i) {
        ratios.push_back(EstimateError(runs[i])->relRmse / ActualRelRmse(runs, i));
        logs.push_back(std::log(ratios.back()));
    }
    std::sort(ratios.begin(), ratios.end());
    const double median = ratios[size_t(count / 2)];
    const test::SampleMean m = test::MeanOf(logs);
    const int below = int(
        std::count_if(ratios.begin(), ratios.end(), [&](double r) { return r < lo; }));
    const int above = int(
        std::count_if(ratios.begin(), ratios.end(), [&](double r) { return r > hi; }));
    std::printf(
        "%-8s %-4s median estimate/actual %.3f (band %.2f..%.2f): %d of %d runs below, "
        "%d above, log ratio mean %+.3f sd %.3f; %.1f s\n  ratios",
        s.name, integrator.c_str(), median, lo, hi, below, count, above, m.mean,
        m.stdErr * std::sqrt(double(m.n)),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    for (double r : ratios) std::printf(" %.2f", r);
    std::printf("\n");
    EXPECT_GE(median, lo) << s.name << " " << integrator;
    EXPECT_LE(median, hi) << s.name << " " << integrator;
}

std::vector<SceneOverride> Spp(int spp) { return {{"/render/spp", std::to_string(spp)}}; }

TEST(ErrorEstimate, PtMatchesActualError) {
    CheckScene(kCornell, 25, "pt", Spp(64), 0.75, 1.33);
    CheckScene(kFogRoom, 9, "pt", Spp(64), 0.75, 1.33);
    CheckScene(kCloudBox, 31, "pt", Spp(64), 0.75, 1.33);
    CheckScene(kCaustic, 15, "pt", Spp(64), 0.75, 1.33);
}

TEST(ErrorEstimate, BdptMatchesActualError) {
    CheckScene(kCornell, 25, "bdpt", Spp(32), 0.75, 1.33);
    CheckScene(kFogRoom, 9, "bdpt", Spp(32), 0.75, 1.33);
    CheckScene(kCloudBox, 15, "bdpt", Spp(16), 0.75, 1.33);
    CheckScene(kCaustic, 15, "bdpt", Spp(32), 0.75, 1.33);
}

std::vector<SceneOverride> Mlt(const SceneSize& s) {
    return {{"/render/mutations_per_pixel", "128"},
            {"/render/bootstrap_samples", std::to_string(20 * s.width * s.height)}};
}

// mlt's estimate: the chains in 8 replica groups, b's variance, and the direct image's
// (16 stratified samples, probed: cornell's light is seen directly and its edges are
// much of the error). 15 runs on cornell: none of 150 fell beyond [0.5, 2].
TEST(ErrorEstimate, MltMatchesActualError) {
    CheckScene(kCornell, 15, "mlt", Mlt(kCornell), 0.5, 2);
    CheckScene(kFogRoom, 9, "mlt", Mlt(kFogRoom), 0.5, 2);
    CheckScene(kCloudBox, 15, "mlt", Mlt(kCloudBox), 0.5, 2);
    CheckScene(kCaustic, 25, "mlt", Mlt(kCaustic), 0.5, 2);
}

}  // namespace
}  // namespace mlt
