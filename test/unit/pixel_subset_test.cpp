// A render confined to a subset of its pixels (integrator.h PixelSubset; `auto`'s
// pilots): the subsets nest and hold their share of the pixels, a confined pt render
// is the whole render's image bit for bit on its pixels, and the variance a confined
// render reports as a whole render's (SampleGroups::Confine) follows its rule exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "mlt/integrators/sample_groups.h"
#include "support/mlt_scenes.h"
#include "support/render.h"

namespace mlt {
namespace {

TEST(PixelSubset, SubsetsNestAndHoldTheirShare) {
    constexpr uint64_t kPixels = 1 << 16, kRun = PixelSubset::kRun;
    for (uint64_t seed : {0, 1, 7}) {
        for (int stride : {2, 7, 16, 64}) {
            const PixelSubset s{stride, seed}, finer{stride * 2, seed};
            // Stratified: every run of kRun pixels holds its share, to one pixel.
            for (uint64_t run = 0; run < kPixels / kRun; ++run) {
                int n = 0;
                for (uint64_t j = 0; j < kRun; ++j) n += s.Contains(run * kRun + j);
                ASSERT_NEAR(n, double(kRun) / stride, 1.0) << stride << " " << run;
            }
            for (uint64_t i = 0; i < kPixels; ++i) {
                if (finer.Contains(i)) {
                    ASSERT_TRUE(s.Contains(i)) << stride << " " << i;
                }
            }
        }
    }
    // Another seed, other pixels.
    int same = 0;
    for (uint64_t i = 0; i < kPixels; ++i)
        same += PixelSubset{8, 1}.Contains(i) && PixelSubset{8, 2}.Contains(i);
    EXPECT_LT(same, int(kPixels / 8 / 4));
    EXPECT_EQ(PixelSubset{1}.Count(100), 100u);
    EXPECT_FALSE(PixelSubset{1}.Active());
}

TEST(PixelSubset, ConfinedPtIsTheWholeRenderOnItsPixels) {
    const std::string json = test::Sized(test::FogBoxScene(false), 24, 16,
                                         ", \"integrator\": \"pt\", \"spp\": 16");
    RenderControl whole, confined;
    confined.subset.stride = 3;
    const RenderResult a = test::RenderSceneJsonWith(json, whole, 2);
    const RenderResult b = test::RenderSceneJsonWith(json, confined, 2);
    ASSERT_TRUE(a.image.HasVariance() && b.image.HasVariance());
    size_t in = 0;
    for (size_t i = 0; i < a.image.pixels.size(); ++i) {
        const bool inside = confined.subset.Contains(i);
        in += inside;
        for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(b.image.pixels[i][c], inside ? a.image.pixels[i][c] : 0.0f) << i;
            EXPECT_EQ(b.image.variance[i][c], inside ? a.image.variance[i][c] : 0.0f)
                << i;
        }
    }
    EXPECT_EQ(b.stats.samples, 16 * in);
    EXPECT_DOUBLE_EQ(b.stats.sppDone, 16);
    EXPECT_TRUE(b.stats.error.valid);
    EXPECT_NE(b.image.metadata.at("error/method").find("one pixel in 3"),
              std::string::npos);
}

/// Groups of 8 x 8 pixels, 8 samples each, whose samples have value `camera(i, s)` and
/// splat `splat(i, s)` into pixel (i + 5 s) mod 64; confined to one pixel in 2.
template <class Camera, class Splat>
SampleGroups Confined(Camera camera, Splat splat) {
    SampleGroups g(8, 8, 8, 0);
    const PixelSubset subset{2};
    g.Confine(subset);
    for (size_t i = 0; i < 64; ++i) {
        if (!subset.Contains(i)) continue;
        for (int s = 0; s < 8; ++s) {
            g.AddSample(i, s, RGB(float(camera(i, s))));
            const size_t to = (i + 5 * size_t(s)) % 64;
            g.AddSplat(g.GroupOf(s), Vec2(float(to % 8) + 0.5f, float(to / 8) + 0.5f),
                       RGB(float(splat(i, s))));
        }
    }
    return g;
}

TEST(PixelSubset, AsWholeVarianceCountsTheSplatsAtTheSubsetsShare) {
    const double share = double(PixelSubset{2}.Count(64)) / 64;
    // Splats alone vary: the whole render's variance is the share of the subset's.
    const SampleGroups splatsOnly =
        Confined([](size_t, int) { return 1.0; },
                 [](size_t i, int s) { return double((i * 7 + size_t(s) * 3) % 5); });
    // The samples alone vary (every splat 0): the two are one.
    const SampleGroups samplesOnly =
        Confined([](size_t i, int s) { return double((i * 3 + size_t(s) * 5) % 7); },
                 [](size_t, int) { return 0.0; });
    for (const SampleGroups* g : {&splatsOnly, &samplesOnly}) {
        const std::vector<RGB> taken = g->Variance(),
                               whole = g->Variance(GroupHalf::All, true);
        ASSERT_EQ(taken.size(), 64u);
        double sum = 0;
        for (size_t i = 0; i < 64; ++i) {
            if (!PixelSubset{2}.Contains(i)) {
                EXPECT_EQ(taken[i].r, 0.0f);
                EXPECT_EQ(whole[i].r, 0.0f);
                continue;
            }
            const double expected = g == &splatsOnly ? share * taken[i].r : taken[i].r;
            EXPECT_NEAR(whole[i].r, expected, 1e-6 * (1 + expected)) << i;
            sum += taken[i].r;
        }
        EXPECT_GT(sum, 0);
    }
}

}  // namespace
}  // namespace mlt
