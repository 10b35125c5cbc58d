// Emission sampling of every light type (Light::SampleLe / PdfLe, the light subpaths of
// BDPT): the sampled densities equal PdfLe, the directions follow pdfDir (chi-square),
// the power estimated from the samples equals Power(), and the emission disk of the
// infinite lights covers the scene and nothing behind it.
//
// False alarms (support/stat_rule.h): the power and chi-square cases have the rate 2e-6
// each, Sidak over the lights they check; the density and disk checks are
// deterministic.
#include <gtest/gtest.h>

#include <iostream>
#include <memory>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/lights/lights.h"
#include "support/chi2.h"
#include "support/skew_mean.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

const AABB kBounds({-1, -0.5f, -2}, {2, 1.5f, 1});

struct Case {
    std::string name;
    std::unique_ptr<Light> light;
    Vec3 axis;  // the chi-square cells are laid out about it
};

// The shapes of the area lights must outlive them.
const Shape& Quad() {
    static Shape s(MakeQuad({0, 1, 0}, {0, -1, 0}, {1, 0, 0}, 1.0f, 0.5f));
    return s;
}
const Shape& Ball() {
    static Shape s(Sphere{{0.5f, 0.2f, -0.3f}, 0.4f, false});
    return s;
}

std::vector<Case> Cases() {
    std::vector<Case> c;
    c.push_back({"AreaQuadOneSided",
                 std::make_unique<AreaLight>(&Quad(), RGB(2, 3, 4), false),
                 {0, -1, 0}});
    c.push_back({"AreaQuadTwoSided",
                 std::make_unique<AreaLight>(&Quad(), RGB(1), true),
                 {0, -1, 0}});
    c.push_back({"AreaSphere",
                 std::make_unique<AreaLight>(&Ball(), RGB(0.5f), false),
                 {0, 0, 1}});
    c.push_back({"Point",
                 std::make_unique<PointLight>(Vec3(0.1f, 0.2f, 0.3f), RGB(5)),
                 {0, 0, 1}});
    c.push_back({"Spot",
                 std::make_unique<SpotLight>(Vec3(0, 1, 0), Vec3(0.2f, -1, 0.1f), RGB(7),
                                             35.0f, 20.0f),
                 Normalize(Vec3(0.2f, -1, 0.1f))});
    c.push_back({"SunDelta",
                 std::make_unique<SunLight>(Vec3(0.3f, -1, 0.2f), RGB(3), 0.0f),
                 Normalize(Vec3(0.3f, -1, 0.2f))});
    c.push_back({"SunDisk",
                 std::make_unique<SunLight>(Vec3(0.3f, -1, 0.2f), RGB(3), 8.0f),
                 Normalize(Vec3(0.3f, -1, 0.2f))});
    c.push_back(
        {"Environment", std::make_unique<EnvironmentLight>(RGB(0.25f)), {0, 0, 1}});
    for (Case& k : c) k.light->Preprocess(kBounds);
    return c;
}

// Deterministic in effect: SampleLe declines only on measure-zero edges (a direction
// in the surface's plane), so `got > 1900` of 2000 is no statistical bound.
TEST(LightEmission, SampledDensitiesEqualPdfLe) {
    for (const Case& c : Cases()) {
        Rng rng(11);
        int got = 0;
        for (int i = 0; i < 2000; ++i) {
            Vec2 u1 = rng.Uniform2(), u2 = rng.Uniform2();
            auto s = c.light->SampleLe(u1, u2, rng.Uniform());
            if (!s) continue;
            ++got;
            ASSERT_GT(s->pdfPos, 0) << c.name;
            ASSERT_GT(s->pdfDir, 0) << c.name;
            EXPECT_NEAR(Length(s->ray.d), 1, 1e-5) << c.name;
            LightLePdf p = c.light->PdfLe(s->ray, s->n);
            EXPECT_NEAR(p.pdfPos, s->pdfPos, 1e-4f * s->pdfPos) << c.name;
            EXPECT_NEAR(p.pdfDir, s->pdfDir, 1e-4f * s->pdfDir) << c.name;
            // Infinite lights: the same densities from any later point of the ray.
            if (c.light->IsInfinite()) {
                Ray later(s->ray(1.3f), s->ray.d);
                EXPECT_EQ(c.light->PdfLe(later, s->n).pdfPos, p.pdfPos) << c.name;
            }
        }
        EXPECT_GT(got, 1900) << c.name;
    }
}

// E[L |cos| / (pdfPos pdfDir)] is the emitted power (into the bounding sphere for the
// infinite lights). False-alarm rate: 2e-6 (Sidak over the 8 lights; t at 2e5 - 1 dof,
// critical ~5.1 where the old bound was 4 SE, widened for skewness by
// support/skew_mean.h; 1e-5 relative allowance for rounding).
TEST(LightEmission, PowerFromSamplesEqualsPower) {
    std::vector<Case> cases = Cases();
    test::Family family(int(cases.size()));
    for (size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        Rng rng(test::Seed(HashSeed(12, k)));
        std::vector<double> values;
        for (int i = 0; i < 200000; ++i) {
            Vec2 u1 = rng.Uniform2(), u2 = rng.Uniform2();
            auto s = c.light->SampleLe(u1, u2, rng.Uniform());
            if (!s) {
                values.push_back(0);
                continue;
            }
            float cosTheta = LengthSquared(s->n) > 0 ? AbsDot(s->n, s->ray.d) : 1.0f;
            values.push_back(s->L.g * cosTheta / (s->pdfPos * s->pdfDir));
        }
        test::SkewedMean e = test::SkewedMeanOf(values);
        double power = c.light->Power().g;
        std::cout << "[power] " << c.name << " " << e.mean.mean << " +- " << e.mean.stdErr
                  << " vs " << power << "\n";
        std::string why;
        EXPECT_TRUE(test::WithinSkewRobustBound(family, e, power, 1e-5 * power, &why))
            << c.name << ": " << why;
    }
}

// False-alarm rate: 2e-6 (Sidak over 6 chi-square tests: all lights but SunDelta and
// AreaSphere).
TEST(LightEmission, DirectionsFollowPdfDir) {
    std::vector<Case> cases = Cases();
    for (size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        if (c.name == "SunDelta") continue;  // one direction
        test::SphereChi2Options options;
        options.numTests = int(cases.size()) - 2;
        options.seed = test::Seed(HashSeed(1, k));
        options.sampleCount = 100000;
        options.frame = Frame::FromZ(c.axis);
        if (c.name == "SunDisk") options.thetaRes = 80;  // 8 degrees in 2.25-degree cells
        const Light& light = *c.light;
        auto sample = [&](Rng& rng) -> std::optional<Vec3> {
            Vec2 u1 = rng.Uniform2(), u2 = rng.Uniform2();
            auto s = light.SampleLe(u1, u2, rng.Uniform());
            if (!s) return std::nullopt;
            return s->ray.d;
        };
        // The marginal density of directions: for area lights the average of pdfDir over
        // the surface, which the test integrates only for the flat quad (one normal).
        if (c.name == "AreaSphere") continue;
        Vec3 n = c.axis;
        auto pdf = [&](const Vec3& w) -> double {
            return light.PdfLe(Ray(Vec3(0), w), n).pdfDir;
        };
        test::Chi2Result r = test::SphereChi2Test(sample, pdf, options);
        std::cout << "[chi2] " << c.name << " " << r.summary << "\n";
        EXPECT_TRUE(r.Passed()) << c.name << "\n" << r.details;
    }
}

// Sun and environment: the direction densities of SampleLe are those of SampleLi (NEE
// and light paths then sample the same light vertex), and the emission disk reaches
// every point of the bounding sphere but nothing behind it or beside it.
TEST(LightEmission, InfiniteLightsDiskAndDirections) {
    for (const Case& c : Cases()) {
        if (!c.light->IsInfinite()) continue;
        Rng rng(13);
        for (int i = 0; i < 500; ++i) {
            auto li =
                c.light->SampleLi(Vec3(0.2f, 0.1f, 0), rng.Uniform2(), rng.Uniform());
            ASSERT_TRUE(li);
            LightLePdf le = c.light->PdfLe(Ray(Vec3(0.2f, 0.1f, 0), -li->wi), -li->wi);
            if (!c.light->IsDelta()) {
                EXPECT_NEAR(le.pdfDir, li->pdf, 1e-4f * li->pdf) << c.name;
            }
            EXPECT_GT(le.pdfPos, 0) << c.name;
        }
        Vec3 center = kBounds.Center();
        float r = Length(kBounds.Extent()) * 0.5f;
        Vec3 d = Normalize(Vec3(0.3f, -1, 0.2f));
        Frame f = Frame::FromZ(d);
        for (int i = 0; i < 500; ++i) {
            Vec3 inside = center + SampleUniformSphere(rng.Uniform2()) * (0.999f * r);
            EXPECT_GT(c.light->PdfLe(Ray(inside, d), d).pdfPos, 0) << c.name;
        }
        EXPECT_EQ(c.light->PdfLe(Ray(center - d * (1.01f * r), d), d).pdfPos, 0)
            << c.name;
        EXPECT_EQ(c.light->PdfLe(Ray(center + f.s * (1.01f * r), d), d).pdfPos, 0)
            << c.name;
    }
}

TEST(LightEmission, OneSidedAreaLightEmitsFromItsFrontOnly) {
    AreaLight light(&Quad(), RGB(1), false);
    Rng rng(14);
    for (int i = 0; i < 1000; ++i) {
        Vec2 u1 = rng.Uniform2(), u2 = rng.Uniform2();
        auto s = light.SampleLe(u1, u2, rng.Uniform());
        ASSERT_TRUE(s);
        EXPECT_GT(Dot(s->ray.d, s->n), 0);
        EXPECT_NEAR(s->ray.o.y, 1, 1e-6);
    }
    EXPECT_EQ(light.PdfLe(Ray(Vec3(0, 1, 0), Vec3(0, 1, 0)), Vec3(0, -1, 0)).pdfDir, 0);
}

}  // namespace
}  // namespace mlt
