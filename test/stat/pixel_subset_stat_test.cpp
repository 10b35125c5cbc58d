// The variance a render confined to a subset of its pixels reports as a whole render's
// (SampleGroups::Confine, Variance(..., asWhole); `auto`'s pilots predict from it),
// against the variance layer of the whole render, on simulated samples with splats.
//
// Each sample of a 16 x 16 image (8 samples a pixel, 8 groups) has a camera value
// mu_i * E (E exponential, mu_i from 1 to 2) and splats 3 * E' into a pixel drawn
// uniformly: in the whole render every pixel samples; confined to one pixel in 4, only
// those do, so their splats are 4 times sparser and scaled 4 times up. Per replicate,
// W = the mean over the subset's pixels of the whole render's layer, C = the same of the
// confined render's as-whole variance: both estimate the same variance without bias
// (the splats' variance of a pixel is E[v^2] / (share * spp) confined, E[v^2] / spp
// whole), so Welch's t over 60 replicates each tests E[W] = E[C].
// False-alarm rate: kCaseFalseAlarm (one comparison). Power: the confined render's own
// layer (splats at their sparser density) is about 4.5 times W and must be rejected by
// the same test (a miss has probability far below 1e-9 at that effect).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/integrators/sample_groups.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

constexpr int kSide = 16, kSpp = 8;
constexpr size_t kPixels = size_t(kSide) * kSide;

double Exponential(Rng& rng) { return -std::log(1.0 - double(rng.Uniform())); }

/// Renders the simulated image (all pixels, or those of `subset`) with `rng`.
SampleGroups Simulate(const PixelSubset& subset, Rng& rng) {
    SampleGroups g(kSide, kSide, kSpp, 0);
    if (subset.Active()) g.Confine(subset);
    for (size_t i = 0; i < kPixels; ++i) {
        if (!subset.Contains(i)) continue;
        const double mu = 1 + double(i % 5) / 4;
        for (int s = 0; s < kSpp; ++s) {
            g.AddSample(i, s, RGB(float(mu * Exponential(rng))));
            const Vec2 p(float(rng.UniformInt(kSide)) + 0.5f,
                         float(rng.UniformInt(kSide)) + 0.5f);
            g.AddSplat(g.GroupOf(s), p, RGB(float(3 * Exponential(rng))));
        }
    }
    return g;
}

/// The mean of `v`'s red channel over the pixels of `subset`.
double MeanOver(const std::vector<RGB>& v, const PixelSubset& subset) {
    double sum = 0, n = 0;
    for (size_t i = 0; i < v.size(); ++i)
        if (subset.Contains(i)) {
            sum += v[i].r;
            ++n;
        }
    return sum / n;
}

TEST(PixelSubsetVariance, AsWholeAgreesWithTheWholeRendersLayer) {
    const PixelSubset subset{4};
    constexpr int kReplicates = 60;
    std::vector<double> whole, asWhole, own;
    for (int r = 0; r < kReplicates; ++r) {
        Rng a(test::Seed(8100 + uint64_t(r))), b(test::Seed(8300 + uint64_t(r)));
        whole.push_back(MeanOver(Simulate(PixelSubset{}, a).Variance(), subset));
        const SampleGroups confined = Simulate(subset, b);
        asWhole.push_back(MeanOver(confined.Variance(GroupHalf::All, true), subset));
        own.push_back(MeanOver(confined.Variance(), subset));
    }
    const test::SampleMean w = test::MeanOf(whole), c = test::MeanOf(asWhole),
                           o = test::MeanOf(own);
    test::Family family(1);
    const test::TStat t = test::Welch(w, c), power = test::Welch(w, o);
    std::printf(
        "whole %.4f +- %.4f, confined as whole %.4f +- %.4f (t %+.2f), confined's own "
        "layer %.4f (t %+.2f), critical %.2f\n",
        w.mean, w.stdErr, c.mean, c.stdErr, t.t, o.mean, power.t, family.Critical(t.dof));
    EXPECT_TRUE(family.Check(t)) << family.Describe(t);
    EXPECT_GT(std::abs(power.t), family.Critical(power.dof))
        << "the test cannot tell the confined render's own layer from the whole's";
}

}  // namespace
}  // namespace mlt
