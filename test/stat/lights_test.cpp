// Lights: sampled densities equal the pdf routines, and each light delivers the
// irradiance or power its units promise.
//
// False alarms (support/stat_rule.h): each Monte Carlo case makes one comparison at the
// case rate 2e-6 (t at n - 1 dof, n >= 1e5: critical ~4.75 where the old bound was 4
// SE, widened for skewness by support/skew_mean.h); the pdf checks and closed
// forms are deterministic.
#include "mlt/lights/lights.h"

#include <gtest/gtest.h>

#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "support/skew_mean.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

TEST(AreaLight, SampledPdfMatchesPdfLi) {
    Shape quad(MakeQuad({0, 2, 0}, {0, -1, 0}, {1, 0, 0}, 1.0f, 0.5f));
    AreaLight light(&quad, RGB(3), false);
    Rng rng(1);
    Vec3 ref(0.2f, 0.1f, -0.3f);
    for (int i = 0; i < 1000; ++i) {
        auto s = light.SampleLi(ref, rng.Uniform2(), rng.Uniform());
        ASSERT_TRUE(s);
        float pdf = light.PdfLi(ref, s->wi, s->pLight, s->nLight);
        EXPECT_NEAR(s->pdf, pdf, 1e-4f * pdf);
        EXPECT_EQ(s->L, RGB(3));
    }
    // From above, the one-sided light shows its back: nothing arrives.
    EXPECT_FALSE(light.SampleLi({0, 3, 0}, {0.5f, 0.5f}, 0.5f));
}

// Irradiance under a small square light, estimated by light sampling and by uniform
// hemisphere sampling (which hits the quad analytically), must agree.
// False-alarm rate: 2e-6 (one Welch comparison).
TEST(AreaLight, IrradianceAgreesWithHemisphereSampling) {
    Shape quad(MakeQuad({0, 1, 0}, {0, -1, 0}, {1, 0, 0}, 1.0f, 1.0f));
    AreaLight light(&quad, RGB(1), false);
    Rng rng(test::Seed(2));
    std::vector<double> byLight, byHemisphere;
    const Vec3 ref(0, 0, 0);
    for (int i = 0; i < 200000; ++i) {
        auto s = light.SampleLi(ref, rng.Uniform2(), rng.Uniform());
        byLight.push_back(s ? s->L.r * s->wi.y / s->pdf : 0);
        Vec3 w = SampleUniformHemisphere(rng.Uniform2());  // z up: map to y up
        Vec3 d(w.x, w.z, w.y);
        float t = 1 / d.y;
        Vec3 p = d * t;
        bool hit = std::abs(p.x) <= 0.5f && std::abs(p.z) <= 0.5f;
        byHemisphere.push_back(hit ? d.y / UniformHemispherePdf() : 0);
    }
    test::Family family(1);
    std::string why;
    EXPECT_TRUE(test::AgreeWithinSkewRobustBound(
        family, test::SkewedMeanOf(byLight), test::SkewedMeanOf(byHemisphere), 0, &why))
        << why;
}

// False-alarm rate: 2e-6 (one comparison).
TEST(SpotLight, PowerIsTheIntegralOfIntensity) {
    SpotLight spot({0, 0, 0}, {0, 0, 1}, RGB(2), 40, 20);
    Rng rng(test::Seed(3));
    std::vector<double> values;
    for (int i = 0; i < 400000; ++i) {
        Vec3 w = SampleUniformSphere(rng.Uniform2());
        values.push_back(spot.Intensity(w).r / UniformSpherePdf());
    }
    test::Family family(1);
    std::string why;
    EXPECT_TRUE(test::WithinSkewRobustBound(family, test::SkewedMeanOf(values),
                                            spot.Power().r, 0, &why))
        << why;
    EXPECT_EQ(spot.Intensity({0, 0, 1}), RGB(2));
    EXPECT_EQ(spot.Intensity(Normalize(Vec3(1, 0, 1))), RGB(0));  // 45 deg: outside
}

TEST(PointLight, InverseSquare) {
    PointLight p({0, 0, 0}, RGB(8));
    auto s = p.SampleLi({0, 2, 0}, {0, 0}, 0);
    ASSERT_TRUE(s);
    EXPECT_FLOAT_EQ(s->L.r, 2.0f);
    EXPECT_FLOAT_EQ(s->distance, 2.0f);
    EXPECT_NEAR(p.Power().r, 4 * kPi * 8, 1e-4);
}

// False-alarm rate: 2e-6 (one comparison; the 1e-4 floor is float rounding when the
// weights are nearly constant).
TEST(SunLight, DiskDeliversItsIrradiance) {
    SunLight sun({0, -1, 0}, RGB(3), 2.0f);
    sun.Preprocess(AABB({-1, -1, -1}, {1, 1, 1}));
    Rng rng(test::Seed(4));
    std::vector<double> values;
    for (int i = 0; i < 100000; ++i) {
        auto s = sun.SampleLi({0, 0, 0}, rng.Uniform2(), rng.Uniform());
        ASSERT_TRUE(s);
        EXPECT_NEAR(s->pdf, sun.PdfLi({}, s->wi, {}, {}), 1e-3f * s->pdf);
        values.push_back(s->L.r * s->wi.y / s->pdf);  // irradiance facing the sun
    }
    test::Family family(1);
    std::string why;
    EXPECT_TRUE(
        test::WithinSkewRobustBound(family, test::SkewedMeanOf(values), 3.0, 1e-4, &why))
        << why;
    SunLight delta({0, -1, 0}, RGB(3), 0);
    EXPECT_TRUE(delta.IsDelta());
    EXPECT_EQ(delta.SampleLi({0, 0, 0}, {0.5f, 0.5f}, 0)->L, RGB(3));
}

// False-alarm rate: 2e-6 (one comparison).
TEST(EnvironmentLight, UniformSphereSampling) {
    EnvironmentLight env(RGB(0.5f));
    Rng rng(test::Seed(5));
    std::vector<double> values;
    for (int i = 0; i < 100000; ++i) {
        auto s = env.SampleLi({0, 0, 0}, rng.Uniform2(), rng.Uniform());
        ASSERT_TRUE(s);
        EXPECT_FLOAT_EQ(s->pdf, env.PdfLi({}, s->wi, {}, {}));
        values.push_back(s->wi.y > 0 ? s->L.r * s->wi.y / s->pdf : 0);
    }
    // Irradiance on an upward plane under constant radiance L is pi L.
    test::Family family(1);
    std::string why;
    EXPECT_TRUE(test::WithinSkewRobustBound(family, test::SkewedMeanOf(values), kPi * 0.5,
                                            0, &why))
        << why;
}

}  // namespace
}  // namespace mlt
