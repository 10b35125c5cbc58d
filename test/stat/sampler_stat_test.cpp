#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "mlt/core/sampler.h"
#include "mlt/core/statistics.h"
#include "support/chi2.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

/// The sampler of sample s of `pixel` as the pixel loop makes it (G groups).
PixelSampler LoopSampler(uint64_t seed, uint64_t pixel, int s, int groups, Rng& stream) {
    return PixelSampler::Sobol(PixelSampler::SobolScramble(seed, pixel, s % groups),
                               uint32_t(s / groups), stream);
}

// Across pixels, a given sample's point is uniform: one chi-square test per case (a
// sample index and a dimension pair, or two 1D dimensions of one sample drawn jointly,
// which also checks that the dimensions' scrambles are independent), Sidak over the
// cases at the case's rate test::kCaseFalseAlarm.
TEST(SobolSampler, PointsAreUniformAcrossPixels) {
    struct Case {
        int sample;
        uint32_t dimX, dimY;  // dimY == dimX: Get2D(dimX); else (Get1D(x), Get1D(y))
    };
    const uint32_t pixelDim = kPixelDim, dir = SampleDim(2, SampleUse::Direction),
                   lobe = SampleDim(2, SampleUse::Lobe),
                   rr = SampleDim(0, SampleUse::Roulette);
    const Case cases[] = {{0, pixelDim, pixelDim},  {8, pixelDim, pixelDim},
                          {61, pixelDim, pixelDim}, {0, dir, dir},
                          {27, dir, dir},           {0, lobe, rr},
                          {45, lobe, dir},          {3, pixelDim, lobe}};
    const int numTests = int(std::size(cases));
    const uint64_t seed = test::Seed(11);
    for (const Case& c : cases) {
        uint64_t pixel = 0;
        Rng stream(1);
        test::PointSampler sample = [&](Rng&) -> std::optional<Vec2> {
            const PixelSampler s = LoopSampler(seed, pixel++, c.sample, 8, stream);
            if (c.dimX == c.dimY) return s.Get2D(c.dimX);
            return Vec2(s.Get1D(c.dimX), s.Get1D(c.dimY));
        };
        test::RectChi2Options options;
        options.sampleCount = 100000;
        options.numTests = numTests;
        const test::Chi2Result r = test::RectChi2Test(
            sample, [](double, double) { return 1.0; }, options);
        std::cout << "[chi2] sample " << c.sample << " dims " << c.dimX << "," << c.dimY
                  << ": " << r.summary << "\n";
        EXPECT_TRUE(r.Passed()) << r.details;
    }
}

/// A smooth integrand of [0,1]^2 and its integral: x e^(x y), integral e - 2.
double Smooth(Vec2 u) { return double(u.x) * std::exp(double(u.x) * double(u.y)); }
const double kSmoothIntegral = std::exp(1.0) - 2;

/// The root mean square error of an n-sample estimate of the integral over `runs`
/// independent scrambles (seeds), with the standard error of its logarithm (delta
/// method from the squared errors' spread).
struct Rmse {
    double logRmse = 0, stdErr = 0;
};
Rmse MeasureRmse(int n, int runs, uint64_t seedBase, bool sobol) {
    std::vector<double> sq;
    for (int r = 0; r < runs; ++r) {
        const uint64_t seed = HashSeed(seedBase, uint64_t(n), uint64_t(r));
        double sum = 0;
        for (int s = 0; s < n; ++s) {
            Rng stream(HashSeed(seed, 0, uint64_t(s)));
            const PixelSampler sampler = sobol ? LoopSampler(seed, 0, s, 8, stream)
                                               : PixelSampler::Independent(stream);
            sum += Smooth(sampler.Get2D(SampleDim(0, SampleUse::LightPoint)));
        }
        sq.push_back(Sqr(sum / n - kSmoothIntegral));
    }
    double mean = 0, m2 = 0;
    for (double v : sq) mean += v / runs;
    for (double v : sq) m2 += Sqr(v - mean);
    const double seMse = std::sqrt(m2 / (runs - 1) / runs);
    return {0.5 * std::log(mean), 0.5 * seMse / mean};
}

/// The least-squares slope of log RMSE against log n and its standard error (the
/// points are independent).
struct Slope {
    double slope = 0, stdErr = 0;
};
Slope FitSlope(const std::vector<int>& ns, const std::vector<Rmse>& e) {
    double xm = 0;
    for (int n : ns) xm += std::log(double(n)) / double(ns.size());
    double sxx = 0;
    for (int n : ns) sxx += Sqr(std::log(double(n)) - xm);
    Slope f;
    double var = 0;
    for (size_t i = 0; i < ns.size(); ++i) {
        const double w = (std::log(double(ns[i])) - xm) / sxx;
        f.slope += w * e[i].logRmse;
        var += Sqr(w * e[i].stdErr);
    }
    f.stdErr = std::sqrt(var);
    return f;
}

// The error of a smooth 2D integral through the sampler, as the pixel loop draws it (8
// groups, sample s the (s / 8)-th point of group s mod 8), falls faster than 1 / sqrt(n):
// the slope of log RMSE against log n over n = 16, 64, 256 (RMSE over 2000 scramble
// seeds each) has its upper bound slope + z SE below -0.6, z the normal critical value
// of the case's rate alpha = test::kCaseFalseAlarm (2e-6) with Sidak over its two
// comparisons (two-sided, conservative for this one-sided one). A sampler whose true
// slope is at most -0.6 - 2 z SE fails with probability below alpha / 2 (measured:
// -1.32, SE 0.008, over 7 seed sets). The independent sampler's slope, the check's
// control, lies within z SE of -0.5 (measured -0.49 to -0.51).
TEST(SobolSampler, ErrorOfASmoothIntegralFallsFasterThanMonteCarlo) {
    const std::vector<int> ns = {16, 64, 256};
    const int runs = 2000;
    const double z = NormalTwoSidedCritical(SidakLevel(test::kCaseFalseAlarm, 2));
    std::vector<Rmse> qmc, mc;
    for (int n : ns) {
        qmc.push_back(MeasureRmse(n, runs, test::Seed(21), true));
        mc.push_back(MeasureRmse(n, runs, test::Seed(22), false));
    }
    const Slope q = FitSlope(ns, qmc), m = FitSlope(ns, mc);
    for (size_t i = 0; i < ns.size(); ++i)
        std::cout << "n " << ns[i] << ": rmse sobol " << std::exp(qmc[i].logRmse)
                  << ", independent " << std::exp(mc[i].logRmse) << "\n";
    std::cout << "slope sobol " << q.slope << " +- " << q.stdErr << ", independent "
              << m.slope << " +- " << m.stdErr << " (z " << z << ")\n";
    EXPECT_LT(q.slope + z * q.stdErr, -0.6);
    EXPECT_LT(std::abs(m.slope + 0.5), z * m.stdErr);
}

}  // namespace
}  // namespace mlt
