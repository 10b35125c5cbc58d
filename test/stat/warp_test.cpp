// Tests of the warps of core/sampling.h: each maps the square onto its domain with
// the density its *Pdf function claims (checked pointwise through the Jacobian of
// the map, by integration, and by a chi-square test), plus the chi-square helper's
// own maths.
//
// Every chi-square case below makes one chi-square test, at the case rate
// test::kCaseFalseAlarm = 2e-6 (support/stat_rule.h); the Jacobian and integration
// checks are deterministic (the Rng is software, the same on every CPU).

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "support/chi2.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

using test::Chi2Result;

constexpr int kJacobianPoints = 2000;
/// Central differences of step kStep in float: truncation about (kStep / margin)^2 / 8
/// (see SmoothPoint) plus rounding about 1e-7 / (kStep |dw/du|), where |dw/du| is
/// down to ~0.03 for the 10 degree cone; both well under kJacobianTolerance.
constexpr float kStep = 4e-3f;
constexpr float kJacobianTolerance = 2e-3f;

using Warp2 = std::function<Vec2(Vec2)>;
using Warp3 = std::function<Vec3(Vec2)>;

/// A point of the square at least `margin` away from its border (where the maps have
/// square-root poles that spoil the differences) and from the lines
/// where `kink` is true (creases of a piecewise map).
Vec2 SmoothPoint(Rng& rng, const std::function<bool(Vec2, float)>& kink) {
    const float margin = 20 * kStep;
    for (;;) {
        Vec2 u = rng.Uniform2();
        bool nearBorder = std::min({u.x, u.y, 1 - u.x, 1 - u.y}) < margin;
        if (!nearBorder && !(kink && kink(u, margin))) return u;
    }
}

/// Solid angle swept per unit area of the square at u: |dw/du1 x dw/du2|.
float DirectionJacobian(const Warp3& warp, Vec2 u) {
    Vec3 d1 = (warp(u + Vec2(kStep, 0)) - warp(u - Vec2(kStep, 0))) / (2 * kStep);
    Vec3 d2 = (warp(u + Vec2(0, kStep)) - warp(u - Vec2(0, kStep))) / (2 * kStep);
    return Length(Cross(d1, d2));
}

/// Area swept per unit area of the square at u: |det dp/du|.
float AreaJacobian(const Warp2& warp, Vec2 u) {
    Vec2 d1 = (warp(u + Vec2(kStep, 0)) - warp(u - Vec2(kStep, 0))) * (0.5f / kStep);
    Vec2 d2 = (warp(u + Vec2(0, kStep)) - warp(u - Vec2(0, kStep))) * (0.5f / kStep);
    return std::abs(d1.x * d2.y - d1.y * d2.x);
}

/// pdf(warp(u)) * Jacobian(u) must be 1: the map's density is the claimed one.
void ExpectDirectionDensity(const Warp3& warp, const test::DirectionPdf& pdf,
                            const std::function<bool(Vec2, float)>& kink = nullptr) {
    Rng rng(11);
    for (int i = 0; i < kJacobianPoints; ++i) {
        Vec2 u = SmoothPoint(rng, kink);
        Vec3 w = warp(u);
        ASSERT_NEAR(Length(w), 1, 1e-5) << "u = " << u;
        ASSERT_NEAR(pdf(w) * DirectionJacobian(warp, u), 1, kJacobianTolerance)
            << "u = " << u << " w = " << w;
    }
}

void ExpectAreaDensity(const Warp2& warp, float density,
                       const std::function<bool(Vec2, float)>& kink) {
    Rng rng(12);
    for (int i = 0; i < kJacobianPoints; ++i) {
        Vec2 u = SmoothPoint(rng, kink);
        ASSERT_NEAR(density * AreaJacobian(warp, u), 1, kJacobianTolerance)
            << "u = " << u;
    }
}

Chi2Result DirectionChi2(const Warp3& warp, const test::DirectionPdf& pdf,
                         uint64_t seed) {
    test::SphereChi2Options options;  // one test per case: numTests = 1
    options.seed = test::Seed(seed);
    auto sample = [&](Rng& rng) -> std::optional<Vec3> { return warp(rng.Uniform2()); };
    Chi2Result r = test::SphereChi2Test(sample, pdf, options);
    std::cout << "[chi2] " << r.summary << "\n";
    return r;
}

/// The concentric map creases along the diagonals of the square.
bool NearConcentricKink(Vec2 u, float margin) {
    return std::abs(std::abs(2 * u.x - 1) - std::abs(2 * u.y - 1)) < 2 * margin;
}

float ConePdf(const Vec3& w, float cosThetaMax) {
    return w.z >= cosThetaMax ? UniformConePdf(cosThetaMax) : 0.0f;
}

TEST(Chi2Support, IncompleteGammaMatchesKnownValues) {
    for (double x : {0.0, 0.1, 1.0, 3.0, 20.0}) {
        EXPECT_NEAR(test::RegularizedGammaQ(1, x), std::exp(-x), 1e-12);
    }
    // Critical values of the chi-square distribution at p = 0.01 (any statistics
    // table): Q(dof / 2, chi2 / 2) = 0.01.
    EXPECT_NEAR(test::RegularizedGammaQ(0.5, 6.6349 / 2), 0.01, 1e-5);
    EXPECT_NEAR(test::RegularizedGammaQ(5, 23.2093 / 2), 0.01, 1e-5);
    EXPECT_NEAR(test::RegularizedGammaQ(50, 135.8067 / 2), 0.01, 1e-5);
    EXPECT_NEAR(test::SidakLevel(0.01, 1), 0.01, 1e-15);
    EXPECT_NEAR(1 - std::pow(1 - test::SidakLevel(0.01, 40), 40), 0.01, 1e-12);
    EXPECT_NEAR(-std::expm1(19 * std::log1p(-test::SidakLevel(2e-6, 19))), 2e-6, 1e-18);
}

TEST(Chi2Support, IntegratesPolynomialsAndSteps) {
    auto poly = [](double x, double y) { return x * x * y; };
    EXPECT_NEAR(test::IntegrateRect(poly, 0, 1, 0, 2), 2.0 / 3, 1e-9);
    auto step = [](double x, double y) { return x + y < 1 ? 2.0 : 0.0; };
    EXPECT_NEAR(test::IntegrateRect(step, 0, 1, 0, 1), 1, 1e-4);
}

// Power, not a false alarm: uniform samples against the cosine density must fail at
// the case level 2e-6 (the statistic is ~1e4 on 90 dof, p far below 1e-100).
TEST(Chi2Support, RejectsAWrongDensity) {
    auto pdf = [](const Vec3& w) { return double(CosineHemispherePdf(w.z)); };
    auto uniform = [](Rng& rng) -> std::optional<Vec3> {
        return SampleUniformHemisphere(rng.Uniform2());
    };
    test::SphereChi2Options options;
    options.sampleCount = 20000;
    options.seed = test::Seed(1);
    Chi2Result r = test::SphereChi2Test(uniform, pdf, options);
    std::cout << "[chi2] uniform against cosine: " << r.summary << "\n";
    EXPECT_FALSE(r.Passed()) << r.details;
}

TEST(CosineHemisphere, DensityMatchesMap) {
    auto pdf = [](const Vec3& w) { return CosineHemispherePdf(w.z); };
    ExpectDirectionDensity(SampleCosineHemisphere, pdf, NearConcentricKink);
    EXPECT_NEAR(test::IntegrateSphere(pdf), 1, 1e-5);
    EXPECT_GE(SampleCosineHemisphere({0, 0}).z, 0);
    EXPECT_TRUE(IsFinite(SampleCosineHemisphere({kOneMinusEpsilon, kOneMinusEpsilon})));
}

// False-alarm rate: 2e-6 (one chi-square test).
TEST(CosineHemisphere, ChiSquare) {
    auto pdf = [](const Vec3& w) { return CosineHemispherePdf(w.z); };
    Chi2Result r = DirectionChi2(SampleCosineHemisphere, pdf, 1);
    EXPECT_TRUE(r.Passed()) << r.details;
}

TEST(UniformSphere, DensityMatchesMap) {
    auto pdf = [](const Vec3&) { return UniformSpherePdf(); };
    ExpectDirectionDensity(SampleUniformSphere, pdf);
    EXPECT_NEAR(test::IntegrateSphere(pdf), 1, 1e-5);
}

// False-alarm rate: 2e-6 (one chi-square test).
TEST(UniformSphere, ChiSquare) {
    auto pdf = [](const Vec3&) { return UniformSpherePdf(); };
    Chi2Result r = DirectionChi2(SampleUniformSphere, pdf, 2);
    EXPECT_TRUE(r.Passed()) << r.details;
}

TEST(UniformHemisphere, DensityMatchesMap) {
    auto pdf = [](const Vec3& w) { return w.z >= 0 ? UniformHemispherePdf() : 0.0f; };
    ExpectDirectionDensity(SampleUniformHemisphere, pdf);
    EXPECT_NEAR(test::IntegrateSphere(pdf), 1, 1e-5);
}

// False-alarm rate: 2e-6 (one chi-square test).
TEST(UniformHemisphere, ChiSquare) {
    auto pdf = [](const Vec3& w) { return w.z >= 0 ? UniformHemispherePdf() : 0.0f; };
    Chi2Result r = DirectionChi2(SampleUniformHemisphere, pdf, 3);
    EXPECT_TRUE(r.Passed()) << r.details;
}

class UniformConeTest : public testing::TestWithParam<float> {};

TEST_P(UniformConeTest, DensityMatchesMap) {
    float cosThetaMax = std::cos(Radians(GetParam()));
    auto warp = [=](Vec2 u) { return SampleUniformCone(u, cosThetaMax); };
    auto pdf = [=](const Vec3& w) { return ConePdf(w, cosThetaMax); };
    Rng rng(5);
    for (int i = 0; i < 1000; ++i) ASSERT_GE(warp(rng.Uniform2()).z, cosThetaMax - 1e-6f);
    ExpectDirectionDensity(warp, pdf);
    EXPECT_NEAR(test::IntegrateSphere(pdf), 1, 1e-4);
}

// False-alarm rate: 2e-6 (one chi-square test).
TEST_P(UniformConeTest, ChiSquare) {
    float cosThetaMax = std::cos(Radians(GetParam()));
    auto warp = [=](Vec2 u) { return SampleUniformCone(u, cosThetaMax); };
    auto pdf = [=](const Vec3& w) { return ConePdf(w, cosThetaMax); };
    Chi2Result r = DirectionChi2(warp, pdf, 4 + uint64_t(GetParam()));
    EXPECT_TRUE(r.Passed()) << r.details;
}

INSTANTIATE_TEST_SUITE_P(HalfAngles, UniformConeTest,
                         testing::Values(10.f, 45.f, 90.f, 150.f), [](const auto& info) {
                             return std::to_string(int(info.param)) + "deg";
                         });

TEST(ConcentricDisk, DensityMatchesMap) {
    auto warp = [](Vec2 u) { return SampleConcentricDisk(u); };
    ExpectAreaDensity(warp, ConcentricDiskPdf(), NearConcentricKink);
    Rng rng(6);
    for (int i = 0; i < 1000; ++i) {
        Vec2 p = warp(rng.Uniform2());
        ASSERT_LE(p.x * p.x + p.y * p.y, 1 + 1e-6f);
    }
    EXPECT_EQ(warp({0.5f, 0.5f}).x, 0);
}

// False-alarm rate: 2e-6 (one chi-square test).
TEST(ConcentricDisk, ChiSquare) {
    // Binned in polar coordinates (r, phi), where the density is r / pi.
    auto sample = [](Rng& rng) -> std::optional<Vec2> {
        Vec2 p = SampleConcentricDisk(rng.Uniform2());
        float phi = std::atan2(p.y, p.x);
        return Vec2(std::sqrt(p.x * p.x + p.y * p.y), phi < 0 ? phi + 2 * kPi : phi);
    };
    auto pdf = [](double r, double) { return r * ConcentricDiskPdf(); };
    test::RectChi2Options options;
    options.hi = Vec2(1, 2 * kPi);
    options.seed = test::Seed(7);
    Chi2Result r = test::RectChi2Test(sample, pdf, options);
    std::cout << "[chi2] " << r.summary << "\n";
    EXPECT_TRUE(r.Passed()) << r.details;
}

TEST(UniformTriangle, DensityMatchesMap) {
    // Barycentrics (b0, b1) fill the half square of area 1/2: density 2.
    auto warp = [](Vec2 u) { return SampleUniformTriangle(u); };
    auto nearDiagonal = [](Vec2 u, float margin) {
        return std::abs(u.x - u.y) < 2 * margin;
    };
    ExpectAreaDensity(warp, 2, nearDiagonal);
    Rng rng(8);
    for (int i = 0; i < 1000; ++i) {
        Vec2 b = warp(rng.Uniform2());
        ASSERT_GE(b.x, 0);
        ASSERT_GE(b.y, 0);
        ASSERT_LE(b.x + b.y, 1 + 1e-6f);
    }
}

// False-alarm rate: 2e-6 (one chi-square test).
TEST(UniformTriangle, ChiSquare) {
    auto sample = [](Rng& rng) -> std::optional<Vec2> {
        return SampleUniformTriangle(rng.Uniform2());
    };
    auto pdf = [](double b0, double b1) { return b0 + b1 <= 1 ? 2.0 : 0.0; };
    test::RectChi2Options options;
    options.seed = test::Seed(9);
    Chi2Result r = test::RectChi2Test(sample, pdf, options);
    std::cout << "[chi2] " << r.summary << "\n";
    EXPECT_TRUE(r.Passed()) << r.details;
}

}  // namespace
}  // namespace mlt
