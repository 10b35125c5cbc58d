// Sampling tests of the non-singular BSDFs: Sample draws wi with the density Pdf
// claims (chi-square over the sphere), returns that density and Eval's value, and
// never returns a non-finite number, whatever the directions.
//
// False alarms (support/stat_rule.h): each chi-square case runs one test at 2e-6; the
// pdf/value, robustness and lobe-choice checks are deterministic.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "mlt/core/frame.h"
#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/materials/materials.h"
#include "support/chi2.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

struct SamplingCase {
    std::string name;
    BsdfPtr bsdf;
    Vec3 wo;
    bool glossy;  ///< bin about the mirror direction, finely, to resolve the lobe
};

Vec3 Outgoing(float thetaDegrees) {
    float theta = Radians(thetaDegrees);
    return Vec3(std::sin(theta), 0, std::cos(theta));
}

std::string CaseName(const std::string& bsdf, float thetaDegrees, bool below) {
    std::ostringstream os;
    os << bsdf << "_theta" << int(thetaDegrees) << (below ? "_below" : "");
    return os.str();
}

std::string AlphaName(float alpha) {
    return std::to_string(int(std::lround(alpha * 100)));
}

std::vector<SamplingCase> Cases() {
    std::vector<SamplingCase> cases;
    const float angles[] = {0, 30, 60, 85};
    auto lambert = std::make_shared<Lambert>(RGB(0.8f, 0.5f, 0.2f));
    auto wardDiffuse = std::make_shared<Ward>(RGB(0.7f), RGB(0), 0.1f);
    for (float theta : angles) {
        cases.push_back(
            {CaseName("Lambert", theta, false), lambert, Outgoing(theta), false});
        cases.push_back(
            {CaseName("WardDiffuse", theta, false), wardDiffuse, Outgoing(theta), false});
    }
    for (float alpha : {0.05f, 0.1f, 0.3f, 0.6f}) {
        auto specular = std::make_shared<Ward>(RGB(0), RGB(0.9f), alpha);
        auto mixed =
            std::make_shared<Ward>(RGB(0.4f, 0.3f, 0.2f), RGB(0.3f, 0.5f, 0.6f), alpha);
        for (float theta : angles) {
            std::string a = AlphaName(alpha);
            cases.push_back({CaseName("WardSpecular" + a, theta, false), specular,
                             Outgoing(theta), true});
            cases.push_back(
                {CaseName("WardMixed" + a, theta, false), mixed, Outgoing(theta), true});
        }
    }
    // Two-sidedness: wo below the surface.
    Vec3 below = Outgoing(40);
    below.z = -below.z;
    cases.push_back({CaseName("Lambert", 40, true), lambert, below, false});
    cases.push_back({CaseName("WardMixed30", 40, true),
                     std::make_shared<Ward>(RGB(0.3f), RGB(0.6f), 0.3f), below, true});
    return cases;
}

const std::vector<SamplingCase>& AllCases() {
    static const std::vector<SamplingCase> cases = Cases();
    return cases;
}

class BsdfSamplingTest : public testing::TestWithParam<SamplingCase> {};

/// Relative difference, safe at zero.
float RelativeError(float a, float b) {
    return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-20f});
}

// False-alarm rate: 2e-6 (one chi-square test per case).
TEST_P(BsdfSamplingTest, ChiSquareAgainstPdf) {
    const SamplingCase& c = GetParam();
    const Bsdf& bsdf = *c.bsdf;
    const TransportMode mode = TransportMode::Radiance;
    float worstPdf = 0, worstF = 0;
    auto sample = [&](Rng& rng) -> std::optional<Vec3> {
        float uLobe = rng.Uniform();
        std::optional<BsdfSample> s = bsdf.Sample(c.wo, uLobe, rng.Uniform2(), mode);
        if (!s) return std::nullopt;
        worstPdf = std::max(worstPdf, RelativeError(s->pdf, bsdf.Pdf(c.wo, s->wi, mode)));
        RGB f = bsdf.Eval(c.wo, s->wi, mode);
        for (int k = 0; k < 3; ++k)
            worstF = std::max(worstF, RelativeError(s->f[k], f[k]));
        return s->wi;
    };
    auto pdf = [&](const Vec3& wi) { return double(bsdf.Pdf(c.wo, wi, mode)); };
    test::SphereChi2Options options;
    options.sampleCount = 100000;
    options.seed = test::Seed(HashSeed(std::hash<std::string>()(c.name)));
    if (c.glossy) {
        options.frame = Frame::FromZ(Reflect(c.wo, Vec3(0, 0, 1)));
        options.thetaRes = 24;
        options.phiRes = 24;
    }
    test::Chi2Result r = test::SphereChi2Test(sample, pdf, options);
    EXPECT_TRUE(r.Passed()) << bsdf.ToString() << " wo " << c.wo << ": " << r.details;
    std::cout << "[chi2] " << c.name << ": " << r.summary << "\n";
    EXPECT_LT(worstPdf, 1e-5f) << "Sample's pdf differs from Pdf";
    EXPECT_LT(worstF, 1e-5f) << "Sample's f differs from Eval";
}

// Power, not a false alarm: must fail at the case level 2e-6.
TEST(BsdfSamplingPower, RejectsASlightlyWrongRoughness) {
    // The test has power: Ward sampling at alpha = 0.1 against the density at 0.11.
    Ward sampled(RGB(0), RGB(1), 0.1f), claimed(RGB(0), RGB(1), 0.11f);
    Vec3 wo = Outgoing(30);
    auto sample = [&](Rng& rng) -> std::optional<Vec3> {
        float uLobe = rng.Uniform();
        auto s = sampled.Sample(wo, uLobe, rng.Uniform2(), TransportMode::Radiance);
        return s ? std::optional<Vec3>(s->wi) : std::nullopt;
    };
    auto pdf = [&](const Vec3& wi) {
        return double(claimed.Pdf(wo, wi, TransportMode::Radiance));
    };
    test::SphereChi2Options options;
    options.sampleCount = 100000;
    options.seed = test::Seed(1);
    options.frame = Frame::FromZ(Reflect(wo, Vec3(0, 0, 1)));
    options.thetaRes = options.phiRes = 24;
    test::Chi2Result r = test::SphereChi2Test(sample, pdf, options);
    EXPECT_FALSE(r.Passed()) << r.details;
    std::cout << "[chi2] wrong roughness: " << r.summary << "\n";
}

INSTANTIATE_TEST_SUITE_P(Cases, BsdfSamplingTest, testing::ValuesIn(AllCases()),
                         [](const auto& info) { return info.param.name; });

/// A direction that stresses the guards: random, grazing, exactly in the plane, or
/// along the normal, on either side.
Vec3 NastyDirection(Rng& rng) {
    Vec3 w = SampleUniformSphere(rng.Uniform2());
    uint32_t kind = rng.UniformInt(5);
    if (kind == 0) w.z = 0;
    if (kind == 1) w.z = std::copysign(1e-7f, w.z);
    if (kind == 2) w = Vec3(0, 0, std::copysign(1.0f, w.z));
    return LengthSquared(w) > 0 ? Normalize(w) : Vec3(1, 0, 0);
}

TEST(BsdfRobustness, NeverReturnsNonFiniteValues) {
    std::vector<BsdfPtr> bsdfs = {std::make_shared<Lambert>(RGB(1)),
                                  std::make_shared<Ward>(RGB(0.5f), RGB(0.5f), 1e-3f),
                                  std::make_shared<Ward>(RGB(0), RGB(1), 1.0f),
                                  std::make_shared<Ward>(RGB(0), RGB(0), 0.2f),
                                  std::make_shared<Mirror>(RGB(1)),
                                  std::make_shared<Dielectric>(1.5f),
                                  std::make_shared<Dielectric>(1.0f)};
    Rng rng(99);
    for (const BsdfPtr& bsdf : bsdfs) {
        for (int i = 0; i < 100000; ++i) {
            Vec3 wo = NastyDirection(rng), wi = NastyDirection(rng);
            TransportMode mode =
                rng.UniformInt(2) ? TransportMode::Radiance : TransportMode::Importance;
            RGB f = bsdf->Eval(wo, wi, mode);
            float pdf = bsdf->Pdf(wo, wi, mode);
            ASSERT_TRUE(f.IsFinite() && !f.HasNegative()) << bsdf->ToString() << wo << wi;
            ASSERT_TRUE(std::isfinite(pdf) && pdf >= 0) << bsdf->ToString() << wo << wi;
            float uLobe = rng.Uniform();
            std::optional<BsdfSample> s = bsdf->Sample(wo, uLobe, rng.Uniform2(), mode);
            if (!s) continue;
            ASSERT_TRUE(s->f.IsFinite() && !s->f.HasNegative()) << bsdf->ToString() << wo;
            ASSERT_TRUE(std::isfinite(s->pdf) && s->pdf > 0) << bsdf->ToString() << wo;
            ASSERT_NEAR(Length(s->wi), 1, 1e-4) << bsdf->ToString() << wo;
            ASSERT_EQ(s->singular, bsdf->IsSingular());
        }
    }
}

TEST(BsdfToString, PrintsParameters) {
    EXPECT_EQ(Lambert(RGB(0.5f)).ToString(), "Lambert{albedo=RGB(0.5, 0.5, 0.5)}");
    EXPECT_EQ(
        Ward(RGB(0.25f), RGB(0.5f), 0.1f).ToString(),
        "Ward{diffuse=RGB(0.25, 0.25, 0.25) specular=RGB(0.5, 0.5, 0.5) alpha=0.1}");
    EXPECT_EQ(Mirror(RGB(1)).ToString(), "Mirror{reflectance=RGB(1, 1, 1)}");
    EXPECT_EQ(Dielectric(1.5f).ToString(), "Dielectric{ior=1.5 tint=RGB(1, 1, 1)}");
}

TEST(WardLobeChoice, FollowsLuminanceRatio) {
    EXPECT_FLOAT_EQ(Ward(RGB(0.5f), RGB(0.5f), 0.1f).SpecularProbability(), 0.5f);
    EXPECT_FLOAT_EQ(Ward(RGB(0), RGB(0.2f), 0.1f).SpecularProbability(), 1);
    EXPECT_FLOAT_EQ(Ward(RGB(0.2f), RGB(0), 0.1f).SpecularProbability(), 0);
    EXPECT_FLOAT_EQ(Ward(RGB(0), RGB(0), 0.1f).SpecularProbability(), 0.5f);
    RGB d(0.1f, 0.6f, 0.3f), s(0.7f, 0.2f, 0.1f);
    EXPECT_FLOAT_EQ(Ward(d, s, 0.1f).SpecularProbability(),
                    s.Luminance() / (d.Luminance() + s.Luminance()));
}

}  // namespace
}  // namespace mlt
