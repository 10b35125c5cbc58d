// The variance layer pixel by pixel (docs/accuracy.md): each pixel's layer value must
// agree with the spread of independent renders of that pixel. For pixel p and channel
// c over R = 24 renders with different seeds, A = the sample variance of the renders'
// values and B = the mean of their layers estimate the same variance when the layer is
// unbiased. The statistic per pixel is d = mean over c of (A - B) / N, N the mean layer
// of 8 further renders (independent of A and B, so E[d] = 0 whatever N) plus a tenth of
// its image mean (so that no pixel divides by nearly 0); the ratio test is the mean of
// d over the pixels, against its standard error from the pixels' own spread: Student's
// t at pixels - 1 degrees of freedom. (The chi-square spread of A, 2 sigma^4 / 23, holds
// for normal pixel values only; a mean of 64 samples of a path tracer has a heavier
// tail, so the spread is measured, not assumed.) The printed ratio is
// sum(A / N) / sum(B / N), and the t a layer 10% too small or too large would give.
//
// Cases: pt and bdpt on the fog box (Lambert walls, point and area light, 16 x 16, 64
// samples: 8 groups of 8) and mlt's direct image (stratified, 16 samples, probed; the
// pixels on the edges of the light it sees, chosen by the 8 further renders).
// Pixels are independent estimates for pt and the direct image; bdpt's light-tracing
// splats couple them slightly (a light subpath splats into a few pixels).
// False-alarm rate: 2e-6 per case (one comparison).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "mlt/integrators/mlt/direct.h"
#include "support/mlt_scenes.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

constexpr int kNormRuns = 8;

using RenderFn = std::function<Image(uint64_t seed)>;

struct PixelSums {
    std::vector<double> sum, sum2, layer;  // per pixel and channel
    explicit PixelSums(size_t values) : sum(values), sum2(values), layer(values) {}
    void Add(const Image& img) {
        ASSERT_TRUE(img.HasVariance());
        for (size_t i = 0; i < sum.size(); ++i) {
            const double v = img.pixels[i / 3][int(i % 3)];
            sum[i] += v;
            sum2[i] += v * v;
            layer[i] += img.variance[i / 3][int(i % 3)];
        }
    }
};

/// Mean over the runs of the layer (N), and its image mean.
std::vector<double> Normalizer(const RenderFn& render, size_t values, double* mean) {
    PixelSums n(values);
    for (int r = 0; r < kNormRuns; ++r) n.Add(render(test::Seed(7000 + uint64_t(r))));
    *mean = 0;
    for (double& v : n.layer) *mean += (v /= kNormRuns) / double(values);
    return n.layer;
}

/// `onlyVarying`: only pixels whose normalizer is positive (the direct image's edges).
void CheckLayer(const char* what, const RenderFn& render, int runs, size_t pixels,
                bool onlyVarying) {
    double normMean = 0;
    const std::vector<double> norm = Normalizer(render, 3 * pixels, &normMean);
    PixelSums s(3 * pixels);
    for (int r = 0; r < runs; ++r) s.Add(render(test::Seed(6000 + uint64_t(r))));
    std::vector<double> d;
    double sumA = 0, sumB = 0;
    for (size_t p = 0; p < pixels; ++p) {
        if (onlyVarying && norm[3 * p] + norm[3 * p + 1] + norm[3 * p + 2] <= 0) continue;
        double dp = 0;
        for (size_t i = 3 * p; i < 3 * p + 3; ++i) {
            const double mean = s.sum[i] / runs;
            const double a = (s.sum2[i] - runs * mean * mean) / (runs - 1);
            const double b = s.layer[i] / runs, n = norm[i] + 0.1 * normMean;
            dp += (a - b) / n / 3;
            sumA += a / n;
            sumB += b / n;
        }
        d.push_back(dp);
    }
    ASSERT_GE(d.size(), 30u) << what;
    const test::SampleMean m = test::MeanOf(d);
    test::Family family(1);
    const test::TStat t = test::Against(m, 0);
    std::printf(
        "%-12s %zu pixels: sum(A/N) / sum(B/N) = %.3f, t %+.2f (critical %.2f; a layer "
        "10%% off would be at %.1f)\n",
        what, d.size(), sumA / sumB, t.t, family.Critical(t.dof),
        0.1 * sumB / double(3 * d.size()) / m.stdErr);
    EXPECT_TRUE(family.Check(t)) << what << ": " << family.Describe(t);
}

RenderFn BoxRender(const std::string& integrator) {
    return [integrator](uint64_t seed) {
        const std::string json =
            test::Sized(test::FogBoxScene(false), 16, 16,
                        ", \"integrator\": \"" + integrator +
                            "\", \"spp\": 64, \"seed\": " + std::to_string(seed));
        return test::RenderSceneJson(json, 0).image;
    };
}

TEST(VarianceLayer, PtAgreesWithRenderSpread) {
    CheckLayer("pt", BoxRender("pt"), 24, 16 * 16, false);
}

TEST(VarianceLayer, BdptAgreesWithRenderSpread) {
    CheckLayer("bdpt", BoxRender("bdpt"), 24, 16 * 16, false);
}

TEST(VarianceLayer, StratifiedDirectImageAgreesWithRenderSpread) {
    test::MltFixture fx =
        test::MakeMltFixture(test::Sized(test::FogBoxScene(false), 256, 256, ""));
    ThreadPool pool(0);
    const RenderControl control;
    const Stop stop(control);
    CheckLayer(
        "mlt direct",
        [&](uint64_t seed) { return RenderDirect(*fx.ctx, seed, 16, pool, stop).image; },
        48, 256 * 256, true);
}

}  // namespace
}  // namespace mlt
