// The false-alarm rate and the power of mlt-imgtool check (io/image_check.h) on
// images with Gaussian noise of known variance, so that the stated rate is exact:
// - at alpha = 0.05, the number of "differ" verdicts over 400 independent pairs is
//   Binomial(400, p) with p the rate the Sidak correction gives for independent tiles
//   (1 - (1 - 0.05) exactly); its two-sided binomial bounds at the case's rate 2e-6;
// - a region 2% brighter, with noise of 0.125% per tile mean, is found at alpha 1e-3.
// False-alarm rate: 2e-6 for the case (the binomial bound; the power check fails a
// correct implementation with a probability below 1e-12: its tiles' z is about 11,
// the critical value 4.3).
#include <gtest/gtest.h>

#include <cmath>

#include "mlt/core/rng.h"
#include "mlt/io/image_check.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

float Gaussian(Rng& rng) {
    // Box-Muller from two uniforms in (0, 1].
    const double u1 = 1.0 - double(rng.Uniform()), u2 = double(rng.Uniform());
    return float(std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2));
}

/// `mean` plus noise of per-channel standard deviation `sigma`, with its variance.
Image Noisy(int w, int h, float mean, float sigma, Rng& rng) {
    Image img(w, h);
    img.variance.assign(img.pixels.size(), RGB(sigma * sigma));
    for (RGB& p : img.pixels)
        p = RGB(mean + sigma * Gaussian(rng), mean + sigma * Gaussian(rng),
                mean + sigma * Gaussian(rng));
    return img;
}

/// P(X <= k) for X ~ Binomial(n, p).
double BinomialCdf(int k, int n, double p) {
    double sum = 0;
    for (int i = 0; i <= k; ++i)
        sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) -
                        std::lgamma(n - i + 1.0) + i * std::log(p) +
                        (n - i) * std::log1p(-p));
    return sum;
}

TEST(ImageCheckStat, FalseAlarmRateIsAlpha) {
    Rng rng(test::Seed(71));
    const int trials = 400;
    const double alpha = 0.05;
    int differ = 0;
    for (int i = 0; i < trials; ++i) {
        Image a = Noisy(32, 24, 0.4f, 0.1f, rng), b = Noisy(32, 24, 0.4f, 0.1f, rng);
        differ += !CheckImages(a, b, {8, alpha}).agree;
    }
    // The acceptance region of Binomial(400, 0.05) at the case's two-sided level.
    int lo = 0, hi = trials;
    while (BinomialCdf(lo, trials, alpha) < test::kCaseFalseAlarm / 2) ++lo;
    while (1 - BinomialCdf(hi - 1, trials, alpha) < test::kCaseFalseAlarm / 2) --hi;
    EXPECT_GE(differ, lo);
    EXPECT_LE(differ, hi);
    std::printf("differ %d of %d at alpha %.2f (accepted %d..%d)\n", differ, trials,
                alpha, lo, hi);
}

TEST(ImageCheckStat, FindsARegionTwoPercentBrighter) {
    Rng rng(test::Seed(72));
    // sigma 0.02 per pixel, 16 x 16 tiles: the tile mean's SE is 0.00125 of 1, the
    // difference's 0.0018: a 2% step is z = 11.
    Image ref = Noisy(64, 64, 1.0f, 0.02f, rng), test = Noisy(64, 64, 1.0f, 0.02f, rng);
    EXPECT_TRUE(CheckImages(test, ref, {16, 1e-3}).agree);
    for (int y = 16; y < 48; ++y)
        for (int x = 16; x < 48; ++x) test.at(x, y) *= 1.02f;
    ImageCheck c = CheckImages(test, ref, {16, 1e-3});
    EXPECT_FALSE(c.agree);
    EXPECT_EQ(c.failed, 12);  // the 4 bright tiles' 3 channels, and no other
}

}  // namespace
}  // namespace mlt
