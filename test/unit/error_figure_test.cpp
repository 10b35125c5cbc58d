// The halves test of the error figure (integrators/error_figure.h) and the F law under
// it (core/statistics.h), against closed forms and published table values, and its
// false-alarm rate and power on simulated group estimates.
#include "mlt/integrators/error_figure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/statistics.h"
#include "mlt/scene/group_moments.h"

namespace mlt {
namespace {

TEST(Statistics, RegularizedBetaMatchesClosedForms) {
    // I_x(2, 3) = sum_{j=2}^{4} C(4, j) x^j (1 - x)^(4 - j); I_x(1, 1) = x.
    EXPECT_NEAR(RegularizedBeta(2, 3, 0.4), 0.5248, 1e-12);
    EXPECT_NEAR(RegularizedBeta(1, 1, 0.3), 0.3, 1e-12);
    EXPECT_NEAR(RegularizedBeta(7.5, 7.5, 0.5), 0.5, 1e-12);
    EXPECT_EQ(RegularizedBeta(2, 2, 0), 0);
    EXPECT_EQ(RegularizedBeta(2, 2, 1), 1);
}

TEST(Statistics, FLawMatchesTables) {
    // Upper critical values of F (e.g. NIST/SEMATECH e-Handbook, sec. 1.3.6.7.3).
    EXPECT_NEAR(FCdf(9.277, 3, 3), 0.95, 1e-4);
    EXPECT_NEAR(FCdf(4.849, 10, 10), 0.99, 1e-4);
    EXPECT_NEAR(FCdf(1, 12, 12), 0.5, 1e-12);
    // Two-sided: the ratio and its inverse are equally extreme.
    EXPECT_NEAR(EqualVarianceP(9.277, 3), 0.10, 2e-4);
    EXPECT_NEAR(EqualVarianceP(1 / 9.277, 3), 0.10, 2e-4);
    EXPECT_NEAR(EqualVarianceP(1, 5), 1, 1e-12);
}

/// The figure of `pixels` pixels of mean 1 whose 8 group means (of 100 samples each)
/// are drawn by `draw`; the halves as SampleGroups makes them.
template <class Draw>
ErrorFigure Simulate(int pixels, Rng& rng, Draw draw) {
    const size_t n = size_t(pixels);
    std::vector<RGB> image(n), var(n), a(n), b(n);
    for (size_t i = 0; i < n; ++i) {
        GroupMoments all, even, odd;
        for (int g = 0; g < 8; ++g) {
            const double x = draw(rng);
            all.Add(x, x, x, 100);
            (g % 2 == 0 ? even : odd).Add(x, x, x, 100);
        }
        image[i] = RGB(float(all.mean[0]));
        var[i] = all.VarianceOfMean();
        a[i] = even.VarianceOfMean(800);
        b[i] = odd.VarianceOfMean(800);
    }
    return AssessError(image, var, a, b);
}

/// A uniform variate in (0, 1).
double U(Rng& rng) { return (double(rng.NextU32()) + 0.5) * 0x1p-32; }

/// A standard normal variate (Box-Muller).
double Normal(Rng& rng) {
    const double u1 = U(rng), u2 = U(rng);
    return std::sqrt(-2 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// Normal group means (light tails): the halves test must reject at its level. 4000
// figures of 50 pixels, each pixel its own standard deviation (0.01 to 0.2, so that
// the effective count matters), rejections at p < 0.05 counted: expectation 200,
// binomial sd 13.8; the band of +-5.3 sd has a false-alarm rate of 1e-7. (Over 100000
// figures: 5.06%, 0.955% and 0.086% rejected at the levels 5%, 1% and 0.1%.)
TEST(ErrorFigure, HalvesTestHasItsLevelForNormalGroups) {
    Rng rng(HashSeed(1201, 7));
    int rejected = 0;
    const int figures = 4000;
    for (int k = 0; k < figures; ++k) {
        std::vector<double> sd(50);
        for (double& s : sd) s = 0.01 + 0.19 * U(rng);
        size_t pixel = 0;
        const ErrorFigure f = Simulate(
            50, rng, [&](Rng& r) { return 1 + sd[(pixel++ / 8) % 50] * Normal(r); });
        ASSERT_TRUE(f.valid);
        rejected += f.halvesP < 0.05;
    }
    const double expected = 0.05 * figures, sd = std::sqrt(expected * 0.95);
    std::printf("halves test at 0.05: %d of %d rejected (expected %.0f +- %.1f)\n",
                rejected, figures, expected, sd);
    EXPECT_NEAR(rejected, expected, 5.3 * sd);
}

// A heavy tail: 1 sample in 51200 is 4000 times the others (a caustic, a point light
// in fog): about one in each figure of 64 pixels x 8 groups x 100 samples. Most
// figures where exactly one half caught spikes must be flagged. Deterministic (fixed
// stream).
TEST(ErrorFigure, HalvesTestFlagsRareSpikes) {
    Rng rng(HashSeed(1202, 3));
    int lopsided = 0, flagged = 0;
    for (int k = 0; k < 400; ++k) {
        int spikes[2] = {0, 0}, g = 0;
        const ErrorFigure f = Simulate(64, rng, [&](Rng& r) {
            double sum = 0;
            int hit = 0;
            for (int s = 0; s < 100; ++s) {
                const bool spike = U(r) < 1.0 / 51200;
                hit += spike;
                sum += spike ? 4000 : 1 + 0.3 * Normal(r);
            }
            spikes[(g++ % 8) % 2] += hit;
            return sum / 100;
        });
        if ((spikes[0] == 0) != (spikes[1] == 0)) {
            ++lopsided;
            flagged += !f.reliable;
        }
    }
    std::printf("spikes in one half: %d of %d figures flagged\n", flagged, lopsided);
    ASSERT_GT(lopsided, 50);
    EXPECT_GT(flagged, 0.9 * lopsided) << flagged << " of " << lopsided;
}

TEST(ErrorFigure, WithoutHalvesOrVarianceTheFigureIsNotReliable) {
    const std::vector<RGB> image(4, RGB(1)), var(4, RGB(0.01f));
    ErrorFigure f = AssessError(image, var, {}, {});
    EXPECT_TRUE(f.valid);
    EXPECT_NEAR(f.relRmse, 0.1, 1e-6);
    EXPECT_FALSE(f.reliable);
    EXPECT_EQ(f.Reliability(), "no (fewer than 8 groups)");
    EXPECT_FALSE(AssessError(image, {}, {}, {}).valid);
    f = AssessError(image, var, var, var);
    EXPECT_TRUE(f.reliable);
    EXPECT_EQ(f.Reliability(), "yes");
}

}  // namespace
}  // namespace mlt
