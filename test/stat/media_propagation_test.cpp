// Propagation through media: transmittance and free-flight sampling by every strategy,
// against closed forms (homogeneous, constant and linear VDB grids) and against each
// other; unbiasedness of tracking by t-tests (widened for skewness, skew_mean.h).
//
// False alarms (support/stat_rule.h): each statistical case has the rate 2e-6, Sidak
// over its comparisons, stated at the case; the closed-form checks are deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/chi2.h"
#include "support/media.h"
#include "support/skew_mean.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

constexpr MarchMethod kMarching[] = {MarchMethod::Equidistant, MarchMethod::Stratified,
                                     MarchMethod::RandomOffset};
constexpr MarchMethod kAll[] = {MarchMethod::Equidistant, MarchMethod::Stratified,
                                MarchMethod::RandomOffset, MarchMethod::Delta};

// A ray that stays inside the interior of the unit cube, where trilinear interpolation
// of a linear function of j is exact.
const Ray kRay(Vec3(0.2f, 0.15f, 0.3f), Normalize(Vec3(0.3f, 1.0f, 0.2f)));
float RayLength() { return 0.7f / kRay.d.y; }

// Density (j + 1) / n: linear in the index y; world y = (y_index + 0.5) / n.
constexpr int kN = 32;
float Gradient(int, int j, int) { return float(j + 1) / kN; }
double GradientDepth(double scale, double t) {
    double y0 = kRay.o.y * kN - 0.5, dy = kRay.d.y * kN;  // index y along the ray
    return scale * ((y0 + 1) * t + dy * t * t / 2) / kN;
}

TEST(Transmittance, HomogeneousIsExactForEveryStrategy) {
    RGB sigma_a(0.2f, 0.5f, 1.0f), sigma_s(0.3f, 0.1f, 2.0f);
    for (MarchMethod m : kAll) {
        MediaSet set = test::HomogeneousSet(sigma_a, sigma_s, test::March(m));
        Rng rng(1);
        RGB T = set.Transmittance(Ray(Vec3(0), Vec3(0, 0, 1)), 1.7f, rng);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(T[c], std::exp(-(sigma_a[c] + sigma_s[c]) * 1.7), 1e-6)
                << ToString(m);
        // A box: only the part of the ray inside counts.
        MediaSet boxed = test::HomogeneousSet(sigma_a, sigma_s, test::March(m),
                                              AABB(Vec3(-1, -1, 0.5f), Vec3(1, 1, 1.0f)));
        RGB Tb = boxed.Transmittance(Ray(Vec3(0), Vec3(0, 0, 1)), 10, rng);
        EXPECT_NEAR(Tb.b, std::exp(-3.0 * 0.5), 1e-6) << ToString(m);
    }
}

TEST(Transmittance, ConstantVdbBoxIsExactForMarching) {
    MediumPtr cube = test::VdbCube(
        kN, [](int, int, int) { return 1.0f; }, 3.0f);
    for (MarchMethod m : kMarching) {
        MediaSet set = test::SetOf(cube, test::March(m, 0.7f));
        Rng rng(2);
        RGB T = set.Transmittance(kRay, RayLength(), rng);
        EXPECT_NEAR(T.g, std::exp(-3.0 * RayLength()), 2e-5) << ToString(m);
    }
}

TEST(Transmittance, LinearVdbGradientMatchesTheClosedForm) {
    const float scale = 4;
    MediumPtr slab = test::VdbCube(kN, Gradient, scale);
    double exact = std::exp(-GradientDepth(scale, RayLength()));
    // The midpoint rule integrates a linear function exactly.
    MediaSet eq = test::SetOf(slab, test::March(MarchMethod::Equidistant, 1.0f));
    Rng rng(3);
    EXPECT_NEAR(eq.Transmittance(kRay, RayLength(), rng).g, exact, 2e-5);
}

// Each marching strategy converges as the step shrinks; the measured order is printed.
// False-alarm rate: 2e-6 (Sidak over the 3 strategies): the order's standard error,
// from the spread of the per-run squared errors (delta method, the two ends taken as
// independent, which overstates it), must put the 0.3 margin beyond the critical value.
TEST(Transmittance, MarchingConvergesAsTheStepShrinks) {
    // A quadratic density: trilinear interpolation makes it piecewise linear between
    // voxel centres, so no step is exact; the reference integrates that interpolant
    // finely.
    auto quad = [](int, int j, int) { return float((j + 1) * (j + 1)) / (kN * kN); };
    const float scale = 6;
    MediumPtr medium = test::VdbCube(kN, quad, scale);
    const int fine = 400000;
    double depth = 0, len = RayLength();
    for (int i = 0; i < fine; ++i) {
        double t = (i + 0.5) * len / fine;
        double yi = (kRay.o.y + t * kRay.d.y) * kN - 0.5;
        int j = int(std::floor(yi));
        double f = yi - j;
        depth += scale * ((1 - f) * quad(0, j, 0) + f * quad(0, j + 1, 0)) * len / fine;
    }
    double exact = std::exp(-depth);
    test::Family family(3);
    for (MarchMethod m : kMarching) {
        std::vector<double> errors, logSe;  // RMS error and the SE of its log2
        for (float step : {4.0f, 2.0f, 1.0f, 0.5f, 0.25f}) {
            MediaSet set = test::SetOf(medium, test::March(m, step));
            std::vector<double> sq;
            const int runs = m == MarchMethod::Equidistant ? 1 : 200;
            for (int r = 0; r < runs; ++r) {
                Rng rng(test::Seed(100 + r));
                double e = set.Transmittance(kRay, RayLength(), rng).g - exact;
                sq.push_back(e * e);
            }
            test::SampleMean msq = test::MeanOf(sq);
            errors.push_back(std::sqrt(msq.mean));
            logSe.push_back(msq.mean > 0 ? msq.stdErr / msq.mean / (2 * std::log(2.0))
                                         : 0);
        }
        std::printf("%-13s RMS error of T by step (voxels) 4, 2, 1, 0.5, 0.25:",
                    ToString(m).c_str());
        for (double e : errors) std::printf(" %.2e", e);
        std::printf("   orders:");
        for (size_t i = 1; i < errors.size(); ++i)
            std::printf(" %.2f", std::log2(errors[i - 1] / std::max(errors[i], 1e-12)));
        std::printf("\n");
        // Expected orders: the midpoint rule 2; fresh offsets per segment average their
        // O(step^2) errors over O(1/step) segments, 1.5; one offset per ray makes them
        // add up coherently, 1 (random offset trades per-ray error for no aliasing).
        double expected = m == MarchMethod::Equidistant  ? 2.0
                          : m == MarchMethod::Stratified ? 1.5
                                                         : 1.0;
        double order = std::log2(errors.front() / errors.back()) / (errors.size() - 1);
        double orderSe = std::hypot(logSe.front(), logSe.back()) / (errors.size() - 1);
        ASSERT_LE(family.Critical(199) * orderSe, 0.3)
            << ToString(m) << ": 200 runs cannot resolve the order to 0.3 (SE " << orderSe
            << ")";
        EXPECT_GT(order, expected - 0.3)
            << ToString(m) << " (order SE " << orderSe << ")";
    }
}

// False-alarm rate: 2e-6 (one comparison; the SE bound is a budget check: the test
// must resolve a bias of 0.05).
TEST(Transmittance, RatioTrackingIsUnbiased) {
    const float scale = 4;
    MediumPtr slab = test::VdbCube(kN, Gradient, scale, 0.7f);
    MediaSet set = test::SetOf(slab, test::March(MarchMethod::Delta));
    double exact = std::exp(-GradientDepth(scale, RayLength()));
    Rng rng(test::Seed(4));
    std::vector<double> values;
    for (int i = 0; i < 20000; ++i)
        values.push_back(set.Transmittance(kRay, RayLength(), rng).r);
    test::SkewedMean e = test::SkewedMeanOf(values);
    test::Family family(1);
    std::string why;
    EXPECT_TRUE(test::WithinSkewRobustBound(family, e, exact, 0, &why)) << why;
    EXPECT_LT(e.mean.stdErr, 0.01);
}

// The marched transmittance's Russian roulette (MediaSet::kTransmittanceRoulette)
// keeps it unbiased: along the linear gradient at 4 times the density above (optical
// depth about 6, T about 2e-3, where roulette decides), equidistant marching's midpoint
// rule is exact without it, so the mean of 80000 rouletted estimates must match the
// closed form (measured over 100 seed sets: 0.0021552 +- 0.0000038 against
// 0.0021573). Power: most estimates are 0, and the standard error resolves a bias of
// 10%. A homogeneous span stays exact (no roulette) at the same depth.
// False-alarm rate: 2e-6 (one comparison, skew-robust bound as ratio tracking's).
TEST(Transmittance, MarchedRouletteIsUnbiased) {
    const float scale = 16;
    MediumPtr slab = test::VdbCube(kN, Gradient, scale);
    MediaSet set = test::SetOf(slab, test::March(MarchMethod::Equidistant, 1.0f));
    const double exact = std::exp(-GradientDepth(scale, RayLength()));
    ASSERT_LT(exact, 0.2 * MediaSet::kTransmittanceRoulette);
    Rng rng(test::Seed(5));
    std::vector<double> values;
    int zeros = 0;
    for (int i = 0; i < 80000; ++i) {
        values.push_back(set.Transmittance(kRay, RayLength(), rng).g);
        zeros += values.back() == 0;
    }
    test::SkewedMean e = test::SkewedMeanOf(values);
    test::Family family(1);
    std::string why;
    std::printf("T exact %.6g, rouletted mean %.6g +- %.2g, %d of 80000 killed\n", exact,
                e.mean.mean, e.mean.stdErr, zeros);
    EXPECT_TRUE(test::WithinSkewRobustBound(family, e, exact, 0, &why)) << why;
    EXPECT_GT(zeros, 40000);
    EXPECT_LT(e.mean.stdErr, 0.1 * exact / family.Critical(e.mean.Dof()));
    MediaSet dense =
        test::HomogeneousSet(RGB(0), RGB(4), test::March(MarchMethod::RandomOffset));
    EXPECT_NEAR(dense.Transmittance(Ray(Vec3(0), Vec3(0, 0, 1)), 1.5f, rng).g,
                std::exp(-6.0), 1e-7);
}

// Histogram of sampled distances against sigma_t T, plus the discrete mass of passing.
// `tests` is the number of histograms of the calling case (the Sidak size).
void CheckFreeFlightHistogram(const MediaSet& set, const Ray& ray, float tMax,
                              const std::function<double(double)>& T, const char* what,
                              int tests, uint64_t seed) {
    const int bins = 25, n = 100000;
    std::vector<double> observed(bins + 1, 0), expected(bins + 1, 0);
    Rng rng(test::Seed(seed));
    for (int i = 0; i < n; ++i) {
        FreeFlight ff = set.SampleFreeFlight(ray, tMax, rng);
        int b = ff.scattered ? std::min(bins - 1, int(ff.t / tMax * bins)) : bins;
        observed[b] += 1;
    }
    for (int b = 0; b < bins; ++b)
        expected[b] = n * (T(double(b) / bins * tMax) - T(double(b + 1) / bins * tMax));
    expected[bins] = n * T(tMax);
    test::Chi2Result r = test::Chi2FromCounts(
        observed, expected, test::SidakLevel(test::kCaseFalseAlarm, tests));
    EXPECT_TRUE(r.Passed()) << what << ": " << r.details;
}

// False-alarm rate: 2e-6 (Sidak over 4 chi-square tests, one per strategy).
TEST(FreeFlight, HomogeneousHistogramForEveryStrategy) {
    for (MarchMethod m : kAll) {
        MediaSet set = test::HomogeneousSet(RGB(0.5f), RGB(1.5f), test::March(m));
        CheckFreeFlightHistogram(
            set, Ray(Vec3(0), Vec3(1, 0, 0)), 0.8f,
            [](double t) { return std::exp(-2.0 * t); }, ToString(m).c_str(), 4,
            HashSeed(5, int(m)));
    }
}

// False-alarm rate: 2e-6 (Sidak over 2 chi-square tests).
TEST(FreeFlight, GradientHistogram) {
    const float scale = 3;
    MediumPtr slab = test::VdbCube(kN, Gradient, scale);
    for (MarchMethod m : {MarchMethod::Delta, MarchMethod::RandomOffset}) {
        MediaSet set = test::SetOf(slab, test::March(m, 0.25f));
        CheckFreeFlightHistogram(
            set, kRay, RayLength(),
            [&](double t) { return std::exp(-GradientDepth(scale, t)); },
            ToString(m).c_str(), 2, HashSeed(5, int(m)));
    }
}

// Chromatic media: the weights make every channel's expectations right. Passing
// estimates T_c(tMax); scattering before t estimates 1 - T_c(t) once weighted by
// sigma_t,c (the vertex's factor). False-alarm rate: 2e-6 (Sidak over 12 comparisons:
// 2 strategies x 3 channels x pass and scatter; 1e-6 allowance for float weights).
TEST(FreeFlight, ChromaticWeightsAreUnbiased) {
    RGB sigma_s(1, 2, 4);
    const float tMax = 0.6f;
    test::Family family(12);
    for (MarchMethod m : {MarchMethod::RandomOffset, MarchMethod::Delta}) {
        MediaSet set = test::HomogeneousSet(RGB(0), sigma_s, test::March(m));
        Rng rng(test::Seed(HashSeed(6, int(m))));
        std::vector<double> pass[3], scatter[3];
        for (int i = 0; i < 100000; ++i) {
            FreeFlight ff = set.SampleFreeFlight(Ray(Vec3(0), Vec3(0, 1, 0)), tMax, rng);
            for (int c = 0; c < 3; ++c) {
                pass[c].push_back(ff.scattered ? 0 : ff.weight[c]);
                scatter[c].push_back(ff.scattered ? ff.weight[c] * ff.point.sigma_t[c]
                                                  : 0);
            }
        }
        for (int c = 0; c < 3; ++c) {
            double T = std::exp(-sigma_s[c] * tMax);
            const std::pair<const std::vector<double>*, double> checks[] = {
                {&pass[c], T}, {&scatter[c], 1 - T}};
            for (auto [values, expected] : checks) {
                std::string why;
                EXPECT_TRUE(test::WithinSkewRobustBound(
                    family, test::SkewedMeanOf(*values), expected, 1e-6, &why))
                    << ToString(m) << c << ": " << why;
            }
        }
    }
}

TEST(MediaSet, OverlappingMediaAddAndMixTheirPhaseFunctions) {
    auto a = std::make_shared<HomogeneousMedium>(RGB(0.1f), RGB(1), RGB(0),
                                                 std::make_shared<IsotropicPhase>(),
                                                 std::nullopt, Transform());
    auto b = std::make_shared<HomogeneousMedium>(RGB(0), RGB(3), RGB(0),
                                                 std::make_shared<HenyeyGreenstein>(0.8f),
                                                 AABB(Vec3(0), Vec3(1)), Transform());
    MediaSet set({a, b}, test::March(MarchMethod::RandomOffset));
    MediumPoint inside = set.At(Vec3(0.5f));
    EXPECT_EQ(inside.count, 2);
    EXPECT_NEAR(inside.sigma_t.g, 4.1f, 1e-6);
    Rng rng(7);
    RGB T = set.Transmittance(Ray(Vec3(-1, 0.5f, 0.5f), Vec3(1, 0, 0)), 3, rng);
    EXPECT_NEAR(T.r, std::exp(-1.1 * 3 - 3.0 * 1), 1e-6);
    // The mixture's density integrates to one and matches its sampling.
    Vec3 wo = Normalize(Vec3(0.2f, 0.5f, -1));
    for (int i = 0; i < 1000; ++i) {
        float uc = rng.Uniform();
        auto s = set.SampleScatter(inside, wo, uc, rng.Uniform2());
        ASSERT_TRUE(s);
        EXPECT_NEAR(s->pdf, set.ScatterPdf(inside, wo, s->wi), 1e-4 * s->pdf);
        RGB f = set.ScatterEval(inside, wo, s->wi);
        EXPECT_NEAR(s->f.g, f.g, 1e-4 * f.g);
    }
}

}  // namespace
}  // namespace mlt
