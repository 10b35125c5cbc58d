// Tests of the phase functions: normalisation and mean cosine by deterministic
// quadrature, a chi-square test of Sample against Pdf binned finely about both poles,
// Sample's p and pdf against Eval and Pdf, reciprocity, the sign convention (g > 0
// scatters forward), sample means of cos theta within 4 standard errors, robustness
// at extreme parameters, SchlickKFromG and ToString.
//
// False alarms (support/stat_rule.h): each statistical case has the rate 2e-6, Sidak
// over the comparisons it makes, stated at each; the quadrature, reciprocity and
// robustness checks are deterministic.
//
// Convention (phase_function.h): cos theta = -dot(wo, wi). A photon travelling along
// v arrives with wi = -v and leaves along wo; forward scattering keeps wo close to v.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "mlt/core/frame.h"
#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/media/phase_functions.h"
#include "support/chi2.h"
#include "support/skew_mean.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

/// Peak widths in 1 - cos theta (forward) and 1 + cos theta (backward), for binning.
struct PeakWidths {
    double forward = 1, backward = 1;
};

struct PhaseCase {
    std::string name;
    PhasePtr phase;
    PeakWidths widths;
    /// The mean cosine known independently of MeanCosine() (g for HG), if any.
    std::optional<double> knownMeanCosine;
};

/// Henyey-Greenstein's denominator (1 - g)^2 + 2 g (1 - cos): width (1 - g)^2 / 2g.
PeakWidths HgWidths(double g) {
    PeakWidths w;
    if (g > 0) w.forward = std::min(1.0, Sqr(1 - g) / (2 * g));
    if (g < 0) w.backward = std::min(1.0, Sqr(1 + g) / (-2 * g));
    return w;
}

/// Schlick's denominator (1 - k) + k (1 - cos): width (1 - k) / k.
PeakWidths SchlickWidths(double k) {
    PeakWidths w;
    if (k > 0) w.forward = std::min(1.0, (1 - k) / k);
    if (k < 0) w.backward = std::min(1.0, (1 + k) / -k);
    return w;
}

PeakWidths MixWidths(const std::vector<SchlickLobe>& lobes) {
    PeakWidths w;
    for (const SchlickLobe& lobe : lobes) {
        PeakWidths l = SchlickWidths(lobe.k);
        w.forward = std::min(w.forward, l.forward);
        w.backward = std::min(w.backward, l.backward);
    }
    return w;
}

/// "Schlick_neg0_3" for ("Schlick_", -0.3): a test name may hold no '-' or '.'.
std::string ParameterName(const std::string& prefix, float g) {
    std::ostringstream os;
    os << prefix << (g < 0 ? "neg" : "") << std::abs(g);
    std::string name = os.str();
    std::replace(name.begin(), name.end(), '.', '_');
    return name;
}

std::vector<PhaseCase> Cases() {
    std::vector<PhaseCase> cases;
    cases.push_back({"Isotropic", std::make_shared<IsotropicPhase>(), {}, 0.0});
    for (float g : {-0.999f, -0.9f, -0.3f, 0.0f, 0.3f, 0.9f, 0.99f, 0.999f}) {
        cases.push_back({ParameterName("HenyeyGreenstein_", g),
                         std::make_shared<HenyeyGreenstein>(g), HgWidths(g), double(g)});
        cases.push_back({ParameterName("Schlick_", g), std::make_shared<SchlickPhase>(g),
                         SchlickWidths(g), std::nullopt});
    }
    std::vector<SchlickLobe> two = {{0.7f, 0.8f}, {-0.3f, 0.2f}};
    std::vector<SchlickLobe> three = {{0.9f, 5}, {-0.6f, 3}, {0.2f, 2}};
    cases.push_back({"SchlickMix_2", std::make_shared<SchlickMix>(two), MixWidths(two),
                     std::nullopt});
    cases.push_back({"SchlickMix_3", std::make_shared<SchlickMix>(three),
                     MixWidths(three), std::nullopt});
    return cases;
}

const std::vector<PhaseCase>& AllCases() {
    static const std::vector<PhaseCase> cases = Cases();
    return cases;
}

/// 1 - cos theta and 1 + cos theta, cos theta measured from the forward axis.
struct Cosines {
    double oneMinus, onePlus;
};

/// A map of y in [0, 1] onto cos theta that resolves both poles: on [1/2, 1] the
/// forward half, uniform in log(1 + (1 - cos) / wf), on [0, 1/2] the backward half,
/// uniform in log(1 + (1 + cos) / wb). Bins uniform in y are then narrow where a
/// lobe of width wf or wb peaks and wide elsewhere.
class PoleMap {
public:
    explicit PoleMap(PeakWidths w)
        : wf_(w.forward),
          wb_(w.backward),
          lf_(std::log1p(1 / wf_)),
          lb_(std::log1p(1 / wb_)) {}

    double YOf(Cosines c) const {
        if (c.oneMinus <= 1) return 1 - 0.5 * std::log1p(c.oneMinus / wf_) / lf_;
        return 0.5 * std::log1p(c.onePlus / wb_) / lb_;
    }
    Cosines CosinesAt(double y) const {
        if (y >= 0.5) {
            double oneMinus = std::min(1.0, wf_ * std::expm1(2 * (1 - y) * lf_));
            return {oneMinus, 2 - oneMinus};
        }
        double onePlus = std::min(1.0, wb_ * std::expm1(2 * y * lb_));
        return {2 - onePlus, onePlus};
    }
    /// |d cos theta / dy| at y.
    double Jacobian(double y) const {
        Cosines c = CosinesAt(y);
        return y >= 0.5 ? 2 * lf_ * (c.oneMinus + wf_) : 2 * lb_ * (c.onePlus + wb_);
    }

private:
    double wf_, wb_, lf_, lb_;
};

/// The wi at the cosines `c` and azimuth 2 pi phiN about -wo (the forward axis).
Vec3 DirectionAt(const Frame& frame, Cosines c, double phiN) {
    double cosTheta = c.oneMinus < 1 ? 1 - c.oneMinus : c.onePlus - 1;
    double sinTheta = std::sqrt(std::max(0.0, c.oneMinus * c.onePlus));
    double phi = 2 * M_PI * phiN;
    Vec3 local(float(sinTheta * std::cos(phi)), float(sinTheta * std::sin(phi)),
               float(cosTheta));
    return frame.ToWorld(local);
}

/// Cosines of the scattering angle of (wo, wi), in double from the float directions.
Cosines CosinesOf(const Vec3& wo, const Vec3& wi) {
    double sx = double(wo.x) + wi.x, sy = double(wo.y) + wi.y, sz = double(wo.z) + wi.z;
    double dx = double(wo.x) - wi.x, dy = double(wo.y) - wi.y, dz = double(wo.z) - wi.z;
    return {0.5 * (sx * sx + sy * sy + sz * sz), 0.5 * (dx * dx + dy * dy + dz * dz)};
}

/// The density of `f` (Eval or Pdf, per steradian) carried to (y, phiN) in [0, 1]^2.
std::function<double(double, double)> MappedDensity(
    const PoleMap& map, const Vec3& wo,
    std::function<double(const Vec3& wo, const Vec3& wi)> f) {
    Frame frame = Frame::FromZ(-wo);
    return [=](double y, double phiN) {
        Vec3 wi = DirectionAt(frame, map.CosinesAt(y), phiN);
        return f(wo, wi) * map.Jacobian(y) * 2 * M_PI;
    };
}

const Vec3 kWo = Normalize(Vec3(0.3f, -0.5f, 0.8f));

float RelativeError(float a, float b) {
    return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-20f});
}

class PhaseTest : public testing::TestWithParam<PhaseCase> {};

TEST_P(PhaseTest, NormalisedOverTheSphere) {
    const PhaseCase& c = GetParam();
    PoleMap map(c.widths);
    auto eval = [&](const Vec3& wo, const Vec3& wi) { return c.phase->Eval(wo, wi); };
    for (Vec3 wo : {kWo, Vec3(0, 0, 1), Vec3(0, 0, -1)}) {
        double integral =
            test::IntegrateRect(MappedDensity(map, wo, eval), 0, 1, 0, 1, 1e-7);
        EXPECT_NEAR(integral, 1, 1e-5) << c.phase->ToString() << " wo " << wo;
        if (wo == kWo)
            std::cout << "[norm] " << c.name << ": integral - 1 = " << integral - 1
                      << "\n";
    }
}

TEST_P(PhaseTest, MeanCosineMatchesQuadrature) {
    const PhaseCase& c = GetParam();
    PoleMap map(c.widths);
    auto eval = [&](const Vec3& wo, const Vec3& wi) { return c.phase->Eval(wo, wi); };
    auto density = MappedDensity(map, kWo, eval);
    auto weighted = [&](double y, double phiN) {
        Cosines cs = map.CosinesAt(y);
        return (cs.onePlus - cs.oneMinus) / 2 * density(y, phiN);
    };
    double mean = test::IntegrateRect(weighted, 0, 1, 0, 1, 1e-8);
    std::cout << "[mean] " << c.name << ": quadrature " << mean << ", MeanCosine "
              << c.phase->MeanCosine() << "\n";
    EXPECT_NEAR(mean, c.phase->MeanCosine(), 2e-5) << c.phase->ToString();
    if (c.knownMeanCosine) {
        EXPECT_NEAR(c.phase->MeanCosine(), *c.knownMeanCosine, 1e-7);
    }
}

// False-alarm rate: 2e-6 (one chi-square test per case; the pdf and value checks are
// deterministic).
TEST_P(PhaseTest, ChiSquareAgainstPdf) {
    const PhaseCase& c = GetParam();
    const PhaseFunction& phase = *c.phase;
    PoleMap map(c.widths);
    Frame frame = Frame::FromZ(-kWo);
    float worstPdf = 0, worstP = 0, worstLength = 0;
    auto sample = [&](Rng& rng) -> std::optional<Vec2> {
        std::optional<PhaseSample> s = phase.Sample(kWo, rng.Uniform2());
        if (!s) return std::nullopt;
        worstPdf = std::max(worstPdf, RelativeError(s->pdf, phase.Pdf(kWo, s->wi)));
        worstP = std::max(worstP, RelativeError(s->p, phase.Eval(kWo, s->wi)));
        worstLength = std::max(worstLength, std::abs(Length(s->wi) - 1));
        Vec3 local = frame.ToLocal(s->wi);
        double phi = std::atan2(double(local.y), double(local.x));
        if (phi < 0) phi += 2 * M_PI;
        return Vec2(float(map.YOf(CosinesOf(kWo, s->wi))), float(phi / (2 * M_PI)));
    };
    auto pdf = [&](const Vec3& wo, const Vec3& wi) { return phase.Pdf(wo, wi); };
    test::RectChi2Options options;
    options.xRes = 40;
    options.yRes = 8;
    options.sampleCount = 200000;
    options.seed = test::Seed(HashSeed(std::hash<std::string>()(c.name)));
    test::Chi2Result r =
        test::RectChi2Test(sample, MappedDensity(map, kWo, pdf), options);
    EXPECT_TRUE(r.Passed()) << phase.ToString() << ": " << r.details;
    std::cout << "[chi2] " << c.name << ": " << r.summary << "\n";
    EXPECT_LT(worstPdf, 1e-6f) << "Sample's pdf differs from Pdf";
    EXPECT_LT(worstP, 1e-6f) << "Sample's p differs from Eval";
    EXPECT_LT(worstLength, 1e-5f) << "Sample's wi is not unit";
}

TEST_P(PhaseTest, SampledPdfEqualsValue) {
    const PhaseCase& c = GetParam();
    Rng rng(7);
    for (int i = 0; i < 10000; ++i) {
        Vec3 wo = SampleUniformSphere(rng.Uniform2());
        std::optional<PhaseSample> s = c.phase->Sample(wo, rng.Uniform2());
        ASSERT_TRUE(s) << c.phase->ToString();
        ASSERT_EQ(s->pdf, s->p) << c.phase->ToString() << " wo " << wo;
        ASSERT_GT(s->pdf, 0) << c.phase->ToString() << " wo " << wo;
    }
}

/// A pair of unit directions: independent, or wi within ~1e-3 of -wo or of wo.
std::pair<Vec3, Vec3> DirectionPair(Rng& rng) {
    Vec3 wo = SampleUniformSphere(rng.Uniform2());
    uint32_t kind = rng.UniformInt(3);
    if (kind == 0) return {wo, SampleUniformSphere(rng.Uniform2())};
    Vec3 near = Normalize(wo + 1e-3f * SampleUniformSphere(rng.Uniform2()));
    return {wo, kind == 1 ? -near : near};
}

TEST_P(PhaseTest, Reciprocal) {
    const PhaseCase& c = GetParam();
    Rng rng(11);
    for (int i = 0; i < 20000; ++i) {
        auto [wo, wi] = DirectionPair(rng);
        ASSERT_EQ(c.phase->Eval(wo, wi), c.phase->Eval(wi, wo)) << wo << " " << wi;
        ASSERT_EQ(c.phase->Pdf(wo, wi), c.phase->Pdf(wi, wo)) << wo << " " << wi;
    }
}

/// Mean and standard error of cos theta = -dot(wo, wi) = dot(wo, v), v = -wi the
/// direction the photon travelled in, over `n` samples.
test::SkewedMean MeanCosineOfSamples(const PhaseFunction& phase, const Vec3& wo, int n,
                                     uint64_t seed) {
    Rng rng(seed);
    std::vector<double> cosines;
    for (int i = 0; i < n; ++i) {
        std::optional<PhaseSample> s = phase.Sample(wo, rng.Uniform2());
        cosines.push_back(s ? Dot(wo, -s->wi) : 0);
    }
    return test::SkewedMeanOf(cosines);
}

// False-alarm rate: 2e-6 (Sidak over 4 directions; t at 1e5 - 1 dof, critical ~5.03
// where the old bound was 4 SE, widened for skewness by support/skew_mean.h: the rare
// backward samples of g = 0.999 give the mean a skewness of 0.16, critical 6.4).
// The 1e-6 allowance is float rounding of cos theta.
// The sign checks sit >= 30 SE from the mean (|g| > 0.1, SE < 3e-3): no extra rate.
TEST_P(PhaseTest, SampleMeanCosine) {
    const PhaseCase& c = GetParam();
    const Vec3 directions[] = {kWo, Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 0, 0)};
    double expected = c.knownMeanCosine.value_or(c.phase->MeanCosine());
    test::Family family(4);
    for (int d = 0; d < 4; ++d) {
        test::SkewedMean m = MeanCosineOfSamples(
            *c.phase, directions[d], 100000,
            test::Seed(HashSeed(std::hash<std::string>()(c.name), d)));
        std::string why;
        EXPECT_TRUE(test::WithinSkewRobustBound(family, m, expected, 1e-6, &why))
            << c.phase->ToString() << " wo " << directions[d] << ": " << why;
        if (d == 0)
            std::cout << "[mean] " << c.name << ": " << m.mean.mean << " +- "
                      << m.mean.stdErr << ", expected " << expected << ", skewness "
                      << m.skewOfMean << "\n";
        // Forward scattering for g > 0: the photon keeps going roughly along v.
        if (expected > 0.1) {
            EXPECT_GT(m.mean.mean, 0);
        }
        if (expected < -0.1) {
            EXPECT_LT(m.mean.mean, 0);
        }
    }
}

TEST_P(PhaseTest, ForwardValueExceedsBackwardWhenMeanCosineIsPositive) {
    const PhaseCase& c = GetParam();
    // wi = -wo: the photon arrives travelling along wo and leaves along wo (theta = 0).
    float forward = c.phase->Eval(kWo, -kWo), backward = c.phase->Eval(kWo, kWo);
    float g = c.phase->MeanCosine();
    if (g > 0) {
        EXPECT_GT(forward, backward) << c.phase->ToString();
    }
    if (g < 0) {
        EXPECT_LT(forward, backward) << c.phase->ToString();
    }
    if (g == 0) {
        EXPECT_FLOAT_EQ(forward, backward) << c.phase->ToString();
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, PhaseTest, testing::ValuesIn(AllCases()),
                         [](const auto& info) { return info.param.name; });

/// A chi-square test of `sampled`'s samples (mapped by `warp`) against `claimed`'s Pdf.
test::Chi2Result MismatchTest(const PhaseFunction& sampled, const PhaseFunction& claimed,
                              PeakWidths widths, std::function<Vec3(Vec3)> warp) {
    PoleMap map(widths);
    auto sample = [&](Rng& rng) -> std::optional<Vec2> {
        Vec3 wi = warp(sampled.Sample(kWo, rng.Uniform2())->wi);
        return Vec2(float(map.YOf(CosinesOf(kWo, wi))), 0.5f);
    };
    auto pdf = [&](const Vec3& wo, const Vec3& wi) { return claimed.Pdf(wo, wi); };
    test::RectChi2Options options;
    options.xRes = 40;
    options.yRes = 1;
    options.sampleCount = 200000;  // Schlick 0.7 against 0.68: chi2 ~300 on 39 dof
    options.seed = test::Seed(1);
    return test::RectChi2Test(sample, MappedDensity(map, kWo, pdf), options);
}

// Power, not a false alarm: each mismatch must fail at the case level 2e-6.
TEST(PhaseChi2Power, RejectsSlightlyWrongParametersAndTheWrongSign) {
    auto same = [](Vec3 w) { return w; };
    HenyeyGreenstein hg99(0.99f), hg985(0.985f), hg3(0.3f);
    SchlickPhase k70(0.7f), k68(0.68f);
    test::Chi2Result r = MismatchTest(hg99, hg985, HgWidths(0.99), same);
    EXPECT_FALSE(r.Passed()) << r.details;
    std::cout << "[chi2] HG 0.99 against 0.985: " << r.summary << "\n";
    r = MismatchTest(k70, k68, SchlickWidths(0.7), same);
    EXPECT_FALSE(r.Passed()) << r.details;
    std::cout << "[chi2] Schlick 0.7 against 0.68: " << r.summary << "\n";
    r = MismatchTest(hg3, hg3, HgWidths(0.3), [](Vec3 w) { return -w; });
    EXPECT_FALSE(r.Passed()) << r.details;
    std::cout << "[chi2] HG 0.3 with wi negated: " << r.summary << "\n";
}

TEST(PhaseRobustness, FiniteAtExtremeParametersAndSamples) {
    std::vector<PhasePtr> phases;
    for (float g : {-0.999f, -0.5f, -1e-6f, 0.0f, -0.0f, 1e-6f, 0.5f, 0.999f}) {
        phases.push_back(std::make_shared<HenyeyGreenstein>(g));
        phases.push_back(std::make_shared<SchlickPhase>(g));
    }
    phases.push_back(std::make_shared<SchlickMix>(
        std::vector<SchlickLobe>{{0.999f, 1}, {-0.999f, 1}, {0.0f, 0}}));
    const float edges[] = {0, 1e-7f, 0.5f, 1 - 1e-7f, kOneMinusEpsilon};
    const Vec3 axes[] = {Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 0, 0), Vec3(0, -1, 0)};
    Rng rng(5);
    for (const PhasePtr& phase : phases) {
        for (int i = 0; i < 4000; ++i) {
            Vec3 wo = i < 4 ? axes[i] : SampleUniformSphere(rng.Uniform2());
            Vec2 u = i % 2 ? Vec2(edges[i / 2 % 5], edges[i / 10 % 5]) : rng.Uniform2();
            std::optional<PhaseSample> s = phase->Sample(wo, u);
            ASSERT_TRUE(s) << phase->ToString();
            ASSERT_TRUE(IsFinite(s->wi) && std::abs(Length(s->wi) - 1) < 1e-5f)
                << phase->ToString() << " wo " << wo << " u " << u << " wi " << s->wi;
            ASSERT_TRUE(std::isfinite(s->p) && s->p > 0)
                << phase->ToString() << " u " << u;
            for (Vec3 wi : {wo, -wo}) {
                float p = phase->Eval(wo, wi);
                ASSERT_TRUE(std::isfinite(p) && p > 0)
                    << phase->ToString() << " wo " << wo;
            }
        }
    }
}

TEST(PhaseRobustness, ContinuousAtZeroAsymmetry) {
    HenyeyGreenstein hg0(0), hgTiny(1e-6f);
    SchlickPhase k0(0), kTiny(-1e-6f);
    Rng rng(3);
    for (int i = 0; i < 1000; ++i) {
        Vec3 wo = SampleUniformSphere(rng.Uniform2());
        Vec2 u = rng.Uniform2();
        EXPECT_NEAR(hgTiny.Eval(wo, hgTiny.Sample(wo, u)->wi), kInv4Pi,
                    1e-6f * kInv4Pi * 4);
        EXPECT_NEAR(Dot(hgTiny.Sample(wo, u)->wi, hg0.Sample(wo, u)->wi), 1, 1e-5f);
        EXPECT_NEAR(Dot(kTiny.Sample(wo, u)->wi, k0.Sample(wo, u)->wi), 1, 1e-5f);
    }
    EXPECT_FLOAT_EQ(hg0.Eval(kWo, kWo), kInv4Pi);
    EXPECT_FLOAT_EQ(k0.Eval(kWo, -kWo), kInv4Pi);
    EXPECT_EQ(k0.MeanCosine(), 0);
    EXPECT_NEAR(kTiny.MeanCosine(), -2e-6f / 3, 1e-12f);
}

TEST(SchlickKFromG, KnownValues) {
    EXPECT_FLOAT_EQ(SchlickPhase::SchlickKFromG(0), 0);
    EXPECT_FLOAT_EQ(SchlickPhase::SchlickKFromG(1), 1);
    EXPECT_FLOAT_EQ(SchlickPhase::SchlickKFromG(-1), -1);
    EXPECT_FLOAT_EQ(SchlickPhase::SchlickKFromG(0.5f), 0.70625f);
    EXPECT_FLOAT_EQ(SchlickPhase::SchlickKFromG(0.3f), 0.45015f);
    EXPECT_FLOAT_EQ(SchlickPhase::SchlickKFromG(-0.3f), -0.45015f);
    for (float g = -0.93f; g <= 0.93f; g += 0.01f) {
        float k = SchlickPhase::SchlickKFromG(g);
        EXPECT_TRUE(k > -1 && k < 1 && k * g >= 0) << g;
    }
}

TEST(SchlickMeanCosine, ClosedFormValues) {
    // 1/k - (1 - k^2) atanh(k) / k^2, evaluated independently in double.
    for (double k : {-0.99, -0.5, -0.06, -0.04, 0.01, 0.3, 0.7, 0.9}) {
        double expected = 1 / k - (1 - k * k) * std::atanh(k) / (k * k);
        EXPECT_NEAR(SchlickPhase(float(k)).MeanCosine(), expected, 2e-7) << k;
    }
    EXPECT_NEAR(SchlickPhase(0.5f).MeanCosine(), 0.352082, 1e-6);
}

TEST(SchlickMixLobes, WeightsNormalisedAndMixtureConsistent) {
    SchlickMix mix({{0.7f, 4}, {-0.3f, 1}, {0.1f, 0}});
    ASSERT_EQ(mix.Lobes().size(), 2u);
    EXPECT_FLOAT_EQ(mix.Lobes()[0].weight, 0.8f);
    EXPECT_FLOAT_EQ(mix.Lobes()[1].weight, 0.2f);
    SchlickPhase a(0.7f), b(-0.3f);
    EXPECT_NEAR(mix.MeanCosine(), 0.8f * a.MeanCosine() + 0.2f * b.MeanCosine(), 1e-6f);
    Rng rng(13);
    for (int i = 0; i < 1000; ++i) {
        auto [wo, wi] = DirectionPair(rng);
        float expected = 0.8f * a.Eval(wo, wi) + 0.2f * b.Eval(wo, wi);
        EXPECT_NEAR(mix.Eval(wo, wi), expected, 1e-5f * expected);
    }
    EXPECT_THROW(SchlickMix({}), std::logic_error);
    EXPECT_THROW(SchlickMix({{0.5f, 0}}), std::logic_error);
    EXPECT_THROW(SchlickMix({{1.0f, 1}}), std::logic_error);
    EXPECT_THROW(SchlickMix({{0.5f, -1}}), std::logic_error);
}

TEST(SchlickMixLobes, OneLobeSamplesLikeThatLobe) {
    SchlickMix mix({{0.6f, 2.5f}});
    SchlickPhase lobe(0.6f);
    Rng rng(17);
    for (int i = 0; i < 1000; ++i) {
        Vec3 wo = SampleUniformSphere(rng.Uniform2());
        Vec2 u = rng.Uniform2();
        EXPECT_EQ(mix.Sample(wo, u)->wi, lobe.Sample(wo, u)->wi);
    }
}

TEST(PhaseConstruction, RejectsParametersOutsideTheOpenInterval) {
    for (float g : {-1.0f, 1.0f, 1.5f, std::nanf("")}) {
        EXPECT_THROW(HenyeyGreenstein{g}, std::logic_error) << g;
        EXPECT_THROW(SchlickPhase{g}, std::logic_error) << g;
    }
}

TEST(PhaseToString, PrintsParameters) {
    EXPECT_EQ(IsotropicPhase().ToString(), "IsotropicPhase{}");
    EXPECT_EQ(HenyeyGreenstein(0.3f).ToString(), "HenyeyGreenstein{g=0.3}");
    EXPECT_EQ(SchlickPhase(-0.5f).ToString(), "SchlickPhase{k=-0.5}");
    EXPECT_EQ(SchlickMix({{0.7f, 0.8f}, {-0.3f, 0.2f}}).ToString(),
              "SchlickMix{{k=0.7 w=0.8}, {k=-0.3 w=0.2}}");
}

}  // namespace
}  // namespace mlt
