// Lights: sampled densities equal the pdf routines, and each light delivers the
// irradiance or power its units promise.
#include <gtest/gtest.h>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/lights/lights.h"

namespace mlt {
namespace {

struct MeanEstimate {
    double sum = 0, sum2 = 0;
    int n = 0;
    void Add(double v) { sum += v; sum2 += v * v; ++n; }
    double Mean() const { return sum / n; }
    double StdErr() const { return std::sqrt(std::max(0.0, sum2 / n - Mean() * Mean()) / n); }
};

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
TEST(AreaLight, IrradianceAgreesWithHemisphereSampling) {
    Shape quad(MakeQuad({0, 1, 0}, {0, -1, 0}, {1, 0, 0}, 1.0f, 1.0f));
    AreaLight light(&quad, RGB(1), false);
    Rng rng(2);
    MeanEstimate byLight, byHemisphere;
    const Vec3 ref(0, 0, 0);
    for (int i = 0; i < 200000; ++i) {
        auto s = light.SampleLi(ref, rng.Uniform2(), rng.Uniform());
        byLight.Add(s ? s->L.r * s->wi.y / s->pdf : 0);
        Vec3 w = SampleUniformHemisphere(rng.Uniform2());  // z up: map to y up
        Vec3 d(w.x, w.z, w.y);
        float t = 1 / d.y;
        Vec3 p = d * t;
        bool hit = std::abs(p.x) <= 0.5f && std::abs(p.z) <= 0.5f;
        byHemisphere.Add(hit ? d.y / UniformHemispherePdf() : 0);
    }
    double tol = 4 * std::hypot(byLight.StdErr(), byHemisphere.StdErr());
    EXPECT_NEAR(byLight.Mean(), byHemisphere.Mean(), tol);
}

TEST(SpotLight, PowerIsTheIntegralOfIntensity) {
    SpotLight spot({0, 0, 0}, {0, 0, 1}, RGB(2), 40, 20);
    Rng rng(3);
    MeanEstimate e;
    for (int i = 0; i < 400000; ++i) {
        Vec3 w = SampleUniformSphere(rng.Uniform2());
        e.Add(spot.Intensity(w).r / UniformSpherePdf());
    }
    EXPECT_NEAR(e.Mean(), spot.Power().r, 4 * e.StdErr());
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

TEST(SunLight, DiskDeliversItsIrradiance) {
    SunLight sun({0, -1, 0}, RGB(3), 2.0f);
    sun.Preprocess(AABB({-1, -1, -1}, {1, 1, 1}));
    Rng rng(4);
    MeanEstimate e;
    for (int i = 0; i < 100000; ++i) {
        auto s = sun.SampleLi({0, 0, 0}, rng.Uniform2(), rng.Uniform());
        ASSERT_TRUE(s);
        EXPECT_NEAR(s->pdf, sun.PdfLi({}, s->wi, {}, {}), 1e-3f * s->pdf);
        e.Add(s->L.r * s->wi.y / s->pdf);  // irradiance on the plane facing the sun
    }
    EXPECT_NEAR(e.Mean(), 3.0, std::max(4 * e.StdErr(), 1e-4));
    SunLight delta({0, -1, 0}, RGB(3), 0);
    EXPECT_TRUE(delta.IsDelta());
    EXPECT_EQ(delta.SampleLi({0, 0, 0}, {0.5f, 0.5f}, 0)->L, RGB(3));
}

TEST(EnvironmentLight, UniformSphereSampling) {
    EnvironmentLight env(RGB(0.5f));
    Rng rng(5);
    MeanEstimate e;
    for (int i = 0; i < 100000; ++i) {
        auto s = env.SampleLi({0, 0, 0}, rng.Uniform2(), rng.Uniform());
        ASSERT_TRUE(s);
        EXPECT_FLOAT_EQ(s->pdf, env.PdfLi({}, s->wi, {}, {}));
        e.Add(s->wi.y > 0 ? s->L.r * s->wi.y / s->pdf : 0);
    }
    // Irradiance on an upward plane under constant radiance L is pi L.
    EXPECT_NEAR(e.Mean(), kPi * 0.5, 4 * e.StdErr());
}

}  // namespace
}  // namespace mlt
