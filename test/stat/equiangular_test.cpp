// Equiangular distance sampling (path/equiangular.h): the sampled distances
// against the stated density, chi-square over 64 equal-width bins of [a, b] (a finite
// interval with the light beside its middle, and one near its start), and an infinite
// interval over [0, 20] and the rest; the density integrates
// to one. False-alarm rate: 2e-6 for the case, Sidak over its three chi-square tests.
#include "mlt/path/equiangular.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mlt/core/rng.h"
#include "support/chi2.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

/// Chi-square of n samples over `bins` bins of [a, hi] (hi finite), expected counts
/// from the density integrated by a fine midpoint rule.
test::Chi2Result Histogram(const EquiangularSegment& s, float hi, int n, double alpha,
                           uint64_t seed) {
    const int bins = 64;
    std::vector<double> observed(bins + 1, 0), expected(bins + 1, 0);
    Rng rng(seed);
    const double width = (double(hi) - s.a) / bins;
    for (int i = 0; i < n; ++i) {
        std::optional<float> t = SampleEquiangular(s, rng.Uniform());
        if (!t) {
            ADD_FAILURE() << "no sample";
            return {};
        }
        const int k = *t >= hi ? bins : std::min(bins - 1, int((*t - s.a) / width));
        observed[size_t(k)] += 1;
    }
    double inside = 0;
    for (int k = 0; k < bins; ++k) {
        for (int j = 0; j < 200; ++j) {
            float t = float(s.a + (k + (j + 0.5) / 200) * width);
            expected[size_t(k)] += EquiangularPdf(s, t) * width / 200 * n;
        }
        inside += expected[size_t(k)];
    }
    expected[bins] = std::max(0.0, n - inside);  // beyond hi (infinite intervals)
    if (expected[bins] < 1e-9) {
        observed.pop_back();
        expected.pop_back();
    }
    return test::Chi2FromCounts(observed, expected, alpha);
}

TEST(Equiangular, SamplesHaveTheStatedDensity) {
    const double alpha = test::SidakLevel(test::kCaseFalseAlarm, 3);
    EquiangularSegment mid{Ray(Vec3(0, 0, 0), Vec3(1, 0, 0)), 0.0f, 4.0f,
                           Vec3(2, 0.3f, 0)};
    EquiangularSegment nearStart{Ray(Vec3(1, 1, 1), Normalize(Vec3(1, 2, 2))), 0.5f, 3.0f,
                                 Vec3(1, 1.2f, 1.1f)};
    EquiangularSegment open{Ray(Vec3(0, 0, 0), Vec3(0, 0, 1)), 0.0f, INFINITY,
                            Vec3(0.5f, 0, 1)};
    test::Chi2Result a = Histogram(mid, mid.b, 200000, alpha, test::Seed(91));
    test::Chi2Result b = Histogram(nearStart, nearStart.b, 200000, alpha, test::Seed(92));
    test::Chi2Result c = Histogram(open, 20.0f, 200000, alpha, test::Seed(93));
    EXPECT_TRUE(a.Passed()) << a.details;
    EXPECT_TRUE(b.Passed()) << b.details;
    EXPECT_TRUE(c.Passed()) << c.details;
}

TEST(Equiangular, DensityIntegratesToOneAndDegenerateCasesHaveNone) {
    EquiangularSegment s{Ray(Vec3(0, 0, 0), Vec3(1, 0, 0)), 0.0f, 4.0f,
                         Vec3(2, 0.05f, 0)};
    double sum = 0;
    const int n = 400000;
    for (int i = 0; i < n; ++i) sum += EquiangularPdf(s, float((i + 0.5) * 4.0 / n));
    EXPECT_NEAR(sum * 4.0 / n, 1.0, 2e-3);
    EXPECT_EQ(EquiangularPdf(s, -0.1f), 0.0);
    EXPECT_EQ(EquiangularPdf(s, 4.1f), 0.0);
    EquiangularSegment onLine{Ray(Vec3(0, 0, 0), Vec3(1, 0, 0)), 0.0f, 4.0f,
                              Vec3(2, 0, 0)};
    EXPECT_FALSE(SampleEquiangular(onLine, 0.3f));
    EXPECT_EQ(EquiangularPdf(onLine, 1.0f), 0.0);
    EquiangularSegment empty = s;
    empty.b = empty.a;
    EXPECT_FALSE(SampleEquiangular(empty, 0.3f));
    EXPECT_EQ(EquiangularSpan(onLine), 0.0);
    EXPECT_EQ(EquiangularSpan(empty), 0.0);
}

// The span is the angle the interval subtends at the light.
TEST(Equiangular, SpanIsTheAngleSubtendedAtTheLight) {
    const Ray ray(Vec3(0, 0, 0), Vec3(1, 0, 0));
    // Light 1 above the middle of [0, 2]: atan(1) on either side.
    EXPECT_NEAR(EquiangularSpan({ray, 0.0f, 2.0f, Vec3(1, 1, 0)}), 0.5 * kPi, 1e-6);
    // Far from a short interval: about its length over the distance.
    EXPECT_NEAR(EquiangularSpan({ray, 0.0f, 0.1f, Vec3(0.05f, 100, 0)}), 1e-3, 1e-7);
    // An infinite interval starting beside the light: a right angle.
    EXPECT_NEAR(EquiangularSpan({ray, 3.0f, INFINITY, Vec3(3, 0, 2)}), 0.5 * kPi, 1e-6);
}

// The trig-free test agrees with the arctangents' span on random segments, finite and
// infinite, wherever the span is not within 1e-9 of the angle (deterministic).
TEST(Equiangular, SpanAtLeastAgreesWithTheSpan) {
    Rng rng(17);
    int compared = 0, above = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 o(rng.Uniform() * 4 - 2, rng.Uniform() * 4 - 2, rng.Uniform() * 4 - 2);
        const Vec3 d = Normalize(Vec3(rng.Uniform() - 0.5f, rng.Uniform() - 0.5f,
                                      rng.Uniform() - 0.5f + 1e-3f));
        const Vec3 c(rng.Uniform() * 4 - 2, rng.Uniform() * 4 - 2, rng.Uniform() * 4 - 2);
        const float a = rng.Uniform() * 3, len = rng.Uniform() * 5;
        const EquiangularSegment s{Ray(o, d), a, i % 5 == 0 ? INFINITY : a + len, c};
        for (double angle : {0.05, 0.25 * kPi, 1.0, 1.5}) {
            const double span = EquiangularSpan(s);
            if (std::abs(span - angle) < 1e-9) continue;
            EXPECT_EQ(EquiangularSpanAtLeast(s, std::tan(angle)), span >= angle)
                << "span " << span << " angle " << angle << " segment " << i;
            ++compared;
            above += span >= angle;
        }
    }
    EXPECT_GT(above, compared / 10);  // both answers well represented
    EXPECT_LT(above, compared * 9 / 10);
}

// The prepared sampler gives the free functions' samples and densities exactly.
TEST(Equiangular, PreparedSamplerIsTheFreeFunctions) {
    const EquiangularSegment s{Ray(Vec3(1, 1, 1), Normalize(Vec3(1, 2, 2))), 0.5f, 3.0f,
                               Vec3(1, 1.2f, 1.1f)};
    const std::optional<Equiangular> e = Equiangular::For(s);
    ASSERT_TRUE(e);
    for (float u : {0.0f, 0.1f, 0.5f, 0.9f, 0.999f}) {
        const std::optional<float> t = e->Sample(u);
        ASSERT_TRUE(t);
        EXPECT_EQ(*t, *SampleEquiangular(s, u));
        EXPECT_EQ(e->Pdf(*t), EquiangularPdf(s, *t));
    }
    EXPECT_EQ(e->Span(), EquiangularSpan(s));
    EXPECT_FALSE(Equiangular::For({s.ray, 1.0f, 1.0f, s.light}));
}

}  // namespace
}  // namespace mlt
