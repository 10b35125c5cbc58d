// Energy tests of the BSDFs: the directional albedo, the integral of f |cos wi| over
// wi, estimated by the BSDF's own sampling and independently by uniform hemisphere
// sampling, never exceeds 1 for energy-conserving parameters, and both estimates
// agree. Tolerances are the critical value of support/stat_rule.h times the standard
// error (t at 1e5 - 1 dof, Sidak over the case's comparisons: 5.43 for 36, 5.48 for
// 48, where the old bound was 4), widened for the skewness of the mean
// (support/skew_mean.h: uniform sampling of a sharp lobe at grazing angles has skewness
// 0.15 at 1e5 samples, c 5.43 -> 6.9), plus a floor for float rounding when an
// estimator has zero variance.
// Each case's rate is 2e-6, stated at the case. Also: reciprocity (exact).

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/materials/materials.h"
#include "support/skew_mean.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

constexpr int kSamples = 100000;
/// Per-sample weights carry float rounding of a few ulps (~1e-7 relative); 1e-5
/// bounds its effect on a mean of O(1) values when the standard error is zero.
constexpr double kRoundingFloor = 1e-5;

/// Sample mean, standard error and skewness of the mean, per channel.
struct Estimate {
    test::SkewedMean channel[3];
};

std::ostream& operator<<(std::ostream& os, const Estimate& e) {
    for (int k = 0; k < 3; ++k)
        os << (k ? ", " : "(") << e.channel[k].mean.mean << " +- "
           << e.channel[k].mean.stdErr;
    return os << ")";
}

class MeanAccumulator {
public:
    void Add(const RGB& v) {
        for (int k = 0; k < 3; ++k) values_[k].push_back(v[k]);
    }
    Estimate Get() const {
        Estimate e;
        for (int k = 0; k < 3; ++k) e.channel[k] = test::SkewedMeanOf(values_[k]);
        return e;
    }

private:
    std::vector<double> values_[3];
};

Vec3 Outgoing(float thetaDegrees) {
    float theta = Radians(thetaDegrees);
    return Vec3(std::sin(theta), 0, std::cos(theta));
}

/// Albedo by the BSDF's own sampling: the mean of f |cos wi| / pdf (0 when declined).
Estimate AlbedoBySampling(const Bsdf& bsdf, const Vec3& wo, TransportMode mode,
                          uint64_t seed) {
    Rng rng(seed);
    MeanAccumulator acc;
    for (int i = 0; i < kSamples; ++i) {
        float uLobe = rng.Uniform();
        std::optional<BsdfSample> s = bsdf.Sample(wo, uLobe, rng.Uniform2(), mode);
        acc.Add(s ? s->f * (std::abs(s->wi.z) / s->pdf) : RGB(0));
    }
    return acc.Get();
}

/// Albedo by uniform sampling of the hemisphere of wo (reflection only).
Estimate AlbedoByUniformSampling(const Bsdf& bsdf, const Vec3& wo, uint64_t seed) {
    Rng rng(seed);
    MeanAccumulator acc;
    for (int i = 0; i < kSamples; ++i) {
        Vec3 wi = SampleUniformHemisphere(rng.Uniform2());
        if (wo.z < 0) wi.z = -wi.z;
        RGB f = bsdf.Eval(wo, wi, TransportMode::Radiance);
        acc.Add(f * (std::abs(wi.z) / UniformHemispherePdf()));
    }
    return acc.Get();
}

/// One-sided (mean <= 1) at the two-sided critical value: half the level, conservative.
void ExpectAtMostOne(const test::Family& family, const Estimate& e,
                     const std::string& what) {
    for (int k = 0; k < 3; ++k) {
        const test::SkewedMean& m = e.channel[k];
        double c = test::SkewRobustCritical(family, m.mean.Dof(), m.skewOfMean);
        EXPECT_LE(m.mean.mean, 1 + c * m.mean.stdErr + kRoundingFloor)
            << what << " channel " << k << " " << e << ": "
            << family.Describe(test::Against(m.mean, 1)) << ", widened to " << c;
    }
}

void ExpectEqual(const test::Family& family, const Estimate& e, const RGB& expected,
                 const std::string& what) {
    for (int k = 0; k < 3; ++k) {
        std::string why;
        EXPECT_TRUE(test::WithinSkewRobustBound(family, e.channel[k], expected[k],
                                                kRoundingFloor, &why))
            << what << " channel " << k << " " << e << ": " << why;
    }
}

void ExpectAgree(const test::Family& family, const Estimate& a, const Estimate& b,
                 const std::string& what) {
    for (int k = 0; k < 3; ++k) {
        std::string why;
        EXPECT_TRUE(test::AgreeWithinSkewRobustBound(family, a.channel[k], b.channel[k],
                                                     kRoundingFloor, &why))
            << what << " channel " << k << ": sampled " << a << " uniform " << b << ": "
            << why;
    }
}

const float kAngles[] = {0, 30, 60, 85};

// False-alarm rate: 2e-6 (Sidak over 48 comparisons: 4 angles x 2 sides x 2
// estimators x 3 channels; by sampling the weight is exactly 1, zero variance).
TEST(LambertEnergy, WhiteAlbedoIsOne) {
    Lambert white(RGB(1));
    test::Family family(48);
    for (float theta : kAngles) {
        for (bool below : {false, true}) {
            Vec3 wo = Outgoing(theta);
            if (below) wo.z = -wo.z;
            std::ostringstream what;
            what << white.ToString() << " wo " << wo;
            Estimate sampled =
                AlbedoBySampling(white, wo, TransportMode::Radiance, test::Seed(1));
            Estimate uniform = AlbedoByUniformSampling(white, wo, test::Seed(2));
            ExpectEqual(family, sampled, RGB(1), what.str() + " by sampling");
            ExpectEqual(family, uniform, RGB(1), what.str() + " by uniform sampling");
        }
    }
}

struct WardEnergyCase {
    RGB diffuse, specular;
    float alpha;
};

class WardEnergyTest : public testing::TestWithParam<WardEnergyCase> {};

// False-alarm rate: 2e-6 (Sidak over 36 comparisons: 4 angles x 3 channels x (2
// one-sided bounds + 1 agreement)).
TEST_P(WardEnergyTest, AlbedoAtMostOne) {
    const WardEnergyCase& c = GetParam();
    Ward ward(c.diffuse, c.specular, c.alpha);
    test::Family family(36);
    for (float theta : kAngles) {
        Vec3 wo = Outgoing(theta);
        std::ostringstream what;
        what << ward.ToString() << " theta_o " << theta;
        Estimate sampled =
            AlbedoBySampling(ward, wo, TransportMode::Radiance, test::Seed(3));
        Estimate uniform = AlbedoByUniformSampling(ward, wo, test::Seed(4));
        ExpectAtMostOne(family, sampled, what.str() + " by sampling");
        ExpectAtMostOne(family, uniform, what.str() + " by uniform sampling");
        ExpectAgree(family, sampled, uniform, what.str());
        std::cout << "[albedo] " << what.str() << ": " << sampled << "\n";
    }
}

std::vector<WardEnergyCase> WardEnergyCases() {
    std::vector<WardEnergyCase> cases;
    for (float alpha : {0.05f, 0.1f, 0.3f, 0.6f}) {
        cases.push_back({RGB(0), RGB(1), alpha});
        cases.push_back({RGB(0.2f, 0.5f, 0.8f), RGB(0.8f, 0.5f, 0.2f), alpha});
    }
    return cases;
}

INSTANTIATE_TEST_SUITE_P(SumToOne, WardEnergyTest, testing::ValuesIn(WardEnergyCases()),
                         [](const auto& info) {
                             const WardEnergyCase& c = info.param;
                             return std::string(c.diffuse.IsBlack() ? "Specular"
                                                                    : "Mixed") +
                                    "Alpha" +
                                    std::to_string(int(std::lround(c.alpha * 100)));
                         });

// False-alarm rate: 0 in effect (the weight is exactly the reflectance, zero
// variance: only the rounding floor acts); Family over 12 comparisons.
TEST(MirrorEnergy, AlbedoIsTheReflectance) {
    RGB reflectance(0.9f, 0.5f, 0.1f);
    Mirror mirror(reflectance);
    test::Family family(12);
    for (float theta : kAngles) {
        Vec3 wo = Outgoing(theta);
        ExpectEqual(family,
                    AlbedoBySampling(mirror, wo, TransportMode::Radiance, test::Seed(5)),
                    reflectance, mirror.ToString());
        for (float side : {1.f, -1.f}) {
            Vec3 w(wo.x, wo.y, side * wo.z);
            auto s = mirror.Sample(w, 0.5f, {0.5f, 0.5f}, TransportMode::Radiance);
            ASSERT_TRUE(s);
            EXPECT_EQ(s->wi, Vec3(-w.x, -w.y, w.z));
            EXPECT_EQ(s->pdf, 1);
            EXPECT_TRUE(s->singular && !s->transmission);
            EXPECT_FLOAT_EQ(s->f.r, reflectance.r / std::abs(w.z));
        }
    }
    EXPECT_TRUE(
        mirror.Eval(Vec3(0, 0, 1), Vec3(0, 0, 1), TransportMode::Radiance).IsBlack());
    EXPECT_EQ(mirror.Pdf(Vec3(0, 0, 1), Vec3(0, 0, 1), TransportMode::Radiance), 0);
}

// False-alarm rate: 0 in effect (each lobe's weight is exactly 1 for importance,
// zero variance); Family over 36 comparisons (6 angles x 2 sides x 3 channels).
TEST(DielectricEnergy, ReflectionPlusTransmissionIsOneForImportance) {
    Dielectric glass(1.5f);
    test::Family family(36);
    for (float theta : {0.f, 30.f, 41.f, 42.f, 60.f, 85.f}) {
        for (bool inside : {false, true}) {
            Vec3 wo = Outgoing(theta);
            if (inside) wo.z = -wo.z;
            std::ostringstream what;
            what << glass.ToString() << " wo " << wo;
            ExpectEqual(
                family,
                AlbedoBySampling(glass, wo, TransportMode::Importance, test::Seed(6)),
                RGB(1), what.str());
        }
    }
}

TEST(Reciprocity, LambertAndWardAreSymmetric) {
    std::vector<BsdfPtr> bsdfs = {std::make_shared<Lambert>(RGB(0.3f, 0.6f, 0.9f))};
    for (float alpha : {0.05f, 0.1f, 0.3f, 0.6f})
        bsdfs.push_back(std::make_shared<Ward>(RGB(0.2f), RGB(0.7f, 0.6f, 0.5f), alpha));
    Rng rng(7);
    for (const BsdfPtr& bsdf : bsdfs) {
        for (int i = 0; i < 10000; ++i) {
            Vec3 wo = SampleUniformSphere(rng.Uniform2());
            Vec3 wi = SampleUniformSphere(rng.Uniform2());
            RGB forward = bsdf->Eval(wo, wi, TransportMode::Radiance);
            RGB backward = bsdf->Eval(wi, wo, TransportMode::Radiance);
            for (int k = 0; k < 3; ++k)
                ASSERT_FLOAT_EQ(forward[k], backward[k])
                    << bsdf->ToString() << " wo " << wo << " wi " << wi;
        }
    }
}

}  // namespace
}  // namespace mlt
