// Fresnel reflectance, refraction, and the smooth dielectric BSDF built on them.

#include "mlt/materials/fresnel.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/materials/dielectric.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

constexpr float kIor = 1.5f;

Vec3 AtAngle(float thetaRadians, float phi = 0.3f) {
    return SphericalDirection(std::sin(thetaRadians), std::cos(thetaRadians), phi);
}

/// Closed-form s-polarised reflectance from index n1 into n2 at incidence theta_i.
double ReflectanceS(double n1, double n2, double thetaI) {
    double sinT = n1 / n2 * std::sin(thetaI);
    double cosI = std::cos(thetaI), cosT = std::sqrt(1 - sinT * sinT);
    return Sqr((n1 * cosI - n2 * cosT) / (n1 * cosI + n2 * cosT));
}

double ReflectanceP(double n1, double n2, double thetaI) {
    double sinT = n1 / n2 * std::sin(thetaI);
    double cosI = std::cos(thetaI), cosT = std::sqrt(1 - sinT * sinT);
    return Sqr((n2 * cosI - n1 * cosT) / (n2 * cosI + n1 * cosT));
}

TEST(Fresnel, NormalIncidenceFromEitherSide) {
    float expected = Sqr((kIor - 1) / (kIor + 1));
    EXPECT_NEAR(expected, 0.04f, 1e-7f);
    EXPECT_NEAR(FresnelDielectric(1, kIor), expected, 1e-6f);
    EXPECT_NEAR(FresnelDielectric(-1, kIor), expected, 1e-6f);
    EXPECT_EQ(FresnelDielectric(0.7f, 1), 0);
}

TEST(Fresnel, MatchesClosedFormAtManyAngles) {
    for (double deg = 0; deg < 90; deg += 7.5) {
        double theta = Radians(float(deg));
        double expected =
            (ReflectanceS(1, kIor, theta) + ReflectanceP(1, kIor, theta)) / 2;
        EXPECT_NEAR(FresnelDielectric(float(std::cos(theta)), kIor), expected, 1e-6)
            << deg;
    }
    EXPECT_EQ(FresnelDielectric(0, kIor), 1);
}

TEST(Fresnel, BrewsterAngleLeavesHalfTheSPolarisedPart) {
    double brewster = std::atan(double(kIor));
    EXPECT_NEAR(ReflectanceP(1, kIor, brewster), 0, 1e-12);
    double rs = ReflectanceS(1, kIor, brewster);
    EXPECT_NEAR(FresnelDielectric(float(std::cos(brewster)), kIor), rs / 2, 1e-6);
    // From inside, Brewster's angle is atan(1 / n).
    double inside = std::atan(1 / double(kIor));
    double rsInside = ReflectanceS(kIor, 1, inside);
    EXPECT_NEAR(FresnelDielectric(-float(std::cos(inside)), kIor), rsInside / 2, 1e-6);
}

TEST(Fresnel, TotalInternalReflectionBeyondTheCriticalAngle) {
    float critical = std::asin(1 / kIor);
    EXPECT_EQ(FresnelDielectric(-std::cos(critical + Radians(0.5f)), kIor), 1);
    EXPECT_EQ(FresnelDielectric(-std::cos(Radians(60)), kIor), 1);
    EXPECT_LT(FresnelDielectric(-std::cos(critical - Radians(0.5f)), kIor), 1);
    // The same incidence from outside never reflects totally.
    EXPECT_LT(FresnelDielectric(std::cos(critical + Radians(0.5f)), kIor), 0.1f);
}

TEST(Fresnel, SameReflectanceBothWaysThroughTheInterface) {
    for (double deg = 0; deg < 89; deg += 4) {
        double thetaI = deg * M_PI / 180;
        double thetaT = std::asin(std::sin(thetaI) / kIor);
        EXPECT_NEAR(FresnelDielectric(float(std::cos(thetaI)), kIor),
                    FresnelDielectric(-float(std::cos(thetaT)), kIor), 1e-5f)
            << deg;
    }
}

TEST(Refract, ObeysSnellsLawAndIsReversible) {
    Rng rng(3);
    const Vec3 n(0, 0, 1);
    for (int i = 0; i < 10000; ++i) {
        Vec3 wi = SampleUniformSphere(rng.Uniform2());
        if (wi.z == 0) continue;
        std::optional<Vec3> wt = Refract(wi, n, kIor);
        float etaI = wi.z > 0 ? 1 : kIor, etaT = wi.z > 0 ? kIor : 1;
        float sinI = std::hypot(wi.x, wi.y);
        if (etaI / etaT * sinI >= 1) {
            EXPECT_FALSE(wt) << wi;
            continue;
        }
        ASSERT_TRUE(wt) << wi;
        EXPECT_NEAR(Length(*wt), 1, 1e-5f);
        EXPECT_LT(wt->z * wi.z, 0) << "must cross the interface";
        EXPECT_NEAR(etaT * wt->x, -etaI * wi.x, 1e-5f) << wi;  // tangential, Snell
        EXPECT_NEAR(etaT * wt->y, -etaI * wi.y, 1e-5f) << wi;
        // Refraction is ill-conditioned at grazing angles: an error in the cosine on
        // one side grows like 1 / cos on the other. 1e-6 is a few float ulps.
        std::optional<Vec3> back = Refract(*wt, n, kIor);
        ASSERT_TRUE(back);
        float condition = 1 / std::min(std::abs(wi.z), std::abs(wt->z));
        ASSERT_NEAR(Distance(*back, wi), 0, 1e-6f * condition) << wi;
    }
    EXPECT_NEAR(Distance(*Refract(Vec3(0, 0, 1), n, kIor), Vec3(0, 0, -1)), 0, 1e-6f);
    EXPECT_FALSE(Refract(AtAngle(kPi - Radians(60)), n, kIor)) << "TIR from inside";
}

// False-alarm rate: 2e-6 (Sidak over 10 binomial z-tests with the known SE, critical
// 5.2 where the old bound was 4; under total internal reflection f = 1 exactly).
TEST(Dielectric, PicksReflectionWithTheFresnelProbability) {
    Dielectric glass(kIor);
    const int n = 100000;
    test::Family family(10);
    for (float deg : {0.f, 30.f, 60.f, 80.f, 89.f}) {
        for (float side : {1.f, -1.f}) {
            Vec3 wo = AtAngle(Radians(deg));
            wo.z *= side;
            double f = FresnelDielectric(wo.z, kIor);
            Rng rng(test::Seed(uint64_t(deg) * 2 + (side > 0)));
            int reflections = 0;
            for (int i = 0; i < n; ++i) {
                float uLobe = rng.Uniform();
                std::optional<BsdfSample> s =
                    glass.Sample(wo, uLobe, rng.Uniform2(), TransportMode::Radiance);
                ASSERT_TRUE(s);
                reflections += !s->transmission;
            }
            double sigma = std::sqrt(f * (1 - f) / n);
            double d = double(reflections) / n - f;
            EXPECT_NEAR(d, 0, family.Critical(HUGE_VAL) * sigma + 1e-12)
                << "theta " << deg << " side " << side << ": "
                << family.Describe({sigma > 0 ? d / sigma : 0, HUGE_VAL});
        }
    }
}

TEST(Dielectric, LobesCarryTheirWeights) {
    RGB tint(0.9f, 0.8f, 0.7f);
    Dielectric glass(kIor, tint);
    Vec3 wo = AtAngle(Radians(35));
    float f = FresnelDielectric(wo.z, kIor);
    auto r = glass.Sample(wo, 0.5f * f, {0.3f, 0.3f}, TransportMode::Radiance);
    ASSERT_TRUE(r);
    EXPECT_TRUE(r->singular);
    EXPECT_FALSE(r->transmission);
    EXPECT_NEAR(Distance(r->wi, Vec3(-wo.x, -wo.y, wo.z)), 0, 1e-6f);
    EXPECT_NEAR(r->pdf, f, 1e-6f);
    EXPECT_NEAR(r->f.g * r->wi.z / r->pdf, tint.g, 1e-5f);
    for (TransportMode mode : {TransportMode::Radiance, TransportMode::Importance}) {
        for (float side : {1.f, -1.f}) {
            Vec3 w = Vec3(wo.x, wo.y, side * wo.z);
            float fr = FresnelDielectric(w.z, kIor);
            auto t = glass.Sample(w, 0.5f * (1 + fr), {0.3f, 0.3f}, mode);
            ASSERT_TRUE(t);
            EXPECT_TRUE(t->transmission);
            EXPECT_NEAR(Distance(t->wi, *Refract(w, Vec3(0, 0, 1), kIor)), 0, 1e-6f);
            EXPECT_NEAR(t->pdf, 1 - fr, 1e-6f);
            float eta = side > 0 ? kIor : 1 / kIor;
            float scale = mode == TransportMode::Radiance ? 1 / Sqr(eta) : 1;
            EXPECT_NEAR(t->f.b * std::abs(t->wi.z) / t->pdf, tint.b * scale, 1e-5f);
        }
    }
    EXPECT_TRUE(glass.Eval(wo, -wo, TransportMode::Radiance).IsBlack());
    EXPECT_EQ(glass.Pdf(wo, -wo, TransportMode::Radiance), 0);
    EXPECT_TRUE(glass.IsSingular());
    EXPECT_FALSE(
        glass.Sample(Vec3(1, 0, 0), 0.5f, {0.5f, 0.5f}, TransportMode::Radiance));
}

TEST(Dielectric, ReflectsTotallyBeyondTheCriticalAngleFromInside) {
    Dielectric glass(kIor);
    Vec3 wo = AtAngle(kPi - Radians(50));
    for (float uLobe : {0.f, 0.5f, kOneMinusEpsilon}) {
        auto s = glass.Sample(wo, uLobe, {0.5f, 0.5f}, TransportMode::Radiance);
        ASSERT_TRUE(s);
        EXPECT_FALSE(s->transmission);
        EXPECT_NEAR(s->pdf, 1, 1e-6f);
        EXPECT_NEAR(s->wi.z, wo.z, 1e-6f);
    }
}

}  // namespace
}  // namespace mlt
