// Metropolis moves through refractions (issue 9): f(x) is one density, in one measure,
// whichever end of the path a walk built, and the light perturbation's and the
// bidirectional mutation's T are in that measure (docs/mlt.md, "Refraction").
//
// The scene: the camera under the flat surface of a pool of ior 2.4 glass, looking down
// at its Lambert floor; the light, a small quad, inside a sphere of the same glass above
// the pool and off to the side. Light reaches the floor by leaving the sphere and
// entering the pool (two refractions, obliquely: J = dw_L / dw_E varies by a factor of
// about two over the image), and the eye sees the floor directly.
//
// - Detailed balance with an independent f: for paths light - S - S - floor - eye,
//   built from the light end (light tracing) and from the eye end (s = 0), and their
//   proposals, the code's a-ratio f(y) T(y->x) / (f(x) T(x->y)) equals one written from
//   the measurement equation alone, in the measure of the non-singular vertices (areas
//   of x0 and x3), where the specular chain's dw / dA cancels (see RatioLight and
//   RatioFresh). A numerical identity, not a statistical test: float rounding only.
// - Agreement of mlt (light perturbation dominant) with bdpt on the share of the image
//   in its bright half, from independent runs (Welch t under support/stat_rule.h), with
//   the resolution to see a 1% difference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mlt/integrators/mlt/bootstrap.h"
#include "mlt/integrators/mlt/mutations.h"
#include "mlt/scene/scene_parser.h"
#include "support/block_stats.h"
#include "support/mlt_scenes.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

constexpr double kIor = 2.4;
constexpr double kEmission = 4;
constexpr double kEmitterSize = 0.2;
constexpr double kAlbedo = 0.6;

const char* kPool = R"({
  "camera": { "eye": [0, -0.4, 0], "look_at": [0, -0.98, 0], "up": [0, 0, 1], "fov": 80 },
  "film": { "width": {W}, "height": {H} },
  "render": { "max_depth": 3 {RENDER} },
  "materials": {
    "glass": { "type": "dielectric", "ior": 2.4 },
    "floor": { "type": "lambert", "albedo": 0.6 },
    "black": { "type": "lambert", "albedo": 0 }
  },
  "shapes": [
    { "type": "box", "min": [-3, -1, -3], "max": [3, 0, 3], "material": "glass" },
    { "type": "quad", "center": [0, -0.98, 0], "normal": [0, 1, 0], "size": [6, 6],
      "material": "floor" },
    { "type": "sphere", "center": [-1.2, 0.45, 0], "radius": 0.25, "material": "glass" },
    { "type": "quad", "center": [-1.2, 0.45, 0], "normal": [0.643, -0.766, 0],
      "u": [0, 0, 1], "size": [0.2, 0.2], "material": "black", "emission": 4 }
  ]
})";

// ---- The measurement equation, written out for light - S - S - floor - eye ----------

/// Fresnel transmittance of unpolarised light crossing from index etaI to etaT at the
/// incidence cosine cosI.
double FresnelT(double cosI, double etaI, double etaT) {
    double sinT = etaI / etaT * std::sqrt(std::max(0.0, 1 - cosI * cosI));
    if (sinT >= 1) return 0;
    double cosT = std::sqrt(1 - sinT * sinT);
    double rs = (etaI * cosI - etaT * cosT) / (etaI * cosI + etaT * cosT);
    double rp = (etaT * cosI - etaI * cosT) / (etaT * cosI + etaI * cosT);
    return 1 - (rs * rs + rp * rp) / 2;
}

Vec3 Dir(const Vec3& a, const Vec3& b) { return Normalize(b - a); }

/// Whether x is light - refraction - refraction - floor - eye.
bool TwoRefractions(const MltPath& x) {
    if (x.Vertices() != 5 || !x.v[0].light || x.v[0].infinite || x.v[3].delta ||
        x.v[3].type != VertexType::Surface)
        return false;
    for (int i : {1, 2}) {
        const Vertex& v = x.v[size_t(i)];
        if (!v.delta || Dot(v.ng, x.v[size_t(i - 1)].p - v.p) *
                                Dot(v.ng, x.v[size_t(i + 1)].p - v.p) >=
                            0)
            return false;
    }
    return true;
}

/// The two Fresnel transmittances of the chain.
double Fresnel(const MltPath& x) {
    double F = 1;
    for (int i : {1, 2}) {
        const Vertex& v = x.v[size_t(i)];
        Vec3 wL = Dir(v.p, x.v[size_t(i - 1)].p);
        bool lightOutside = Dot(v.ng, wL) > 0;
        F *= FresnelT(std::abs(double(Dot(v.ng, wL))), lightOutside ? 1 : kIor,
                      lightOutside ? kIor : 1);
    }
    return F;
}

/// The path's factors other than the specular chain's geometry: Le cos at x0, the two
/// Fresnel transmittances, the floor's BSDF, G(x3, eye) and We. The reduced f (density
/// over the areas of x0 and x3) is this times dw0 / dA3 through the chain.
double Factors(const Scene& scene, const MltPath& x) {
    double cos0 = Dot(x.v[0].ng, Dir(x.v[0].p, x.v[1].p));
    if (cos0 <= 0) return 0;
    const Camera& camera = scene.GetCamera();
    const Vec3 eye = x.v[4].p, p3 = x.v[3].p, toEye = Dir(p3, eye);
    double G = std::abs(double(Dot(x.v[3].ng, toEye))) *
               std::abs(double(Dot(camera.Forward(), toEye))) /
               double(DistanceSquared(p3, eye));
    return kEmission * cos0 * Fresnel(x) * kAlbedo / M_PI * G * camera.We(-toEye);
}

/// The light perturbation keeps x0 and rotates w0 (a symmetric density in w0); the
/// chain maps w0 to x3. With the reduced f = Factors dw0/dA3 and T = p(w0) dw0/dA3, the
/// ratio f(y) T(y->x) / (f(x) T(x->y)) is Factors(y) / Factors(x): no J, no eta.
double RatioLight(const Scene& scene, const MltPath& x, const MltPath& y) {
    return Factors(scene, y) / Factors(scene, x);
}

/// A proposal that regrows every vertex but the eye (deletion l = -1, m = 4; the same
/// discrete choices both ways) reaches y by light tracing (x0 of density 1 / A, w0 of
/// density cos0 / pi, the lobe probabilities: the Fresnel transmittances F) or from
/// the eye (x3 of the camera's area density pc, w3 of density cos3 / pi, F). By the
/// conservation of etendue through the refractions (eta^2 cos dA dw along the beam,
/// eta 2.4 at both ends) dw3 / dA0 = (cos0 / cos3) dw0 / dA3, so
///   T(x -> y) = c F(y) dw0/dA3(y) cos0(y) / pi (1 / A + pc(y)),
/// and the ratio is Factors(y) / (F(y) cos0(y) (1/A + pc(y))) over the same for x.
double Fresh(const Scene& scene, const MltPath& x) {
    const Camera& camera = scene.GetCamera();
    const Vec3 toEye = Dir(x.v[3].p, x.v[4].p);
    double cos0 = Dot(x.v[0].ng, Dir(x.v[0].p, x.v[1].p));
    double pc = camera.DirectionPdf(-toEye) * std::abs(double(Dot(x.v[3].ng, toEye))) /
                double(DistanceSquared(x.v[3].p, x.v[4].p));
    double area = kEmitterSize * kEmitterSize;  // one light: pmf 1
    return Factors(scene, x) / (Fresnel(x) * cos0 * (1 / area + pc));
}

double RatioFresh(const Scene& scene, const MltPath& x, const MltPath& y) {
    return Fresh(scene, y) / Fresh(scene, x);
}

// ---- Detailed balance --------------------------------------------------------------

/// Paths light - S - S - floor - eye from the bootstrap's strategies: `fromLight` light
/// tracing (t = 1), else s = 0 (the eye subpath reaches the light).
std::vector<MltPath> Paths(const MltContext& ctx, bool fromLight, int count,
                           uint64_t seed) {
    std::vector<MltPath> paths;
    uint64_t rays = 0;
    for (uint64_t i = 0; int(paths.size()) < count && i < 400000; ++i)
        for (const StrategyResult& r : BootstrapSample(ctx, seed, i, &rays)) {
            if ((fromLight ? r.t != 1 : r.s != 0) || int(paths.size()) >= count) continue;
            std::optional<MltPath> x = ReplayStrategy(ctx, seed, i, r, &rays);
            if (x && TwoRefractions(*x)) paths.push_back(std::move(*x));
        }
    return paths;
}

bool SharesOnlyTheEye(const MltPath& x, const MltPath& y) {
    for (int i = 0; i < 4; ++i)
        if (SameVertex(x.v[size_t(i)], y.v[size_t(i)])) return false;
    return true;
}

struct Balance {
    int pairs = 0;
    double worst = 0;  ///< max |code ratio / independent ratio - 1|
};

/// The code's ratio against the independent one on proposals of `m` from `paths`.
Balance Check(const test::MltFixture& fx, const Mutation& m,
              const std::vector<MltPath>& paths, bool fresh, uint64_t seed) {
    Rng rng(seed);
    uint64_t rays = 0;
    Sampler s{*fx.ctx, rng, rays};
    Balance b;
    const Scene& scene = fx.ctx->scene;
    for (const MltPath& x : paths)
        for (int k = 0; k < (fresh ? 2000 : 10); ++k) {
            std::optional<Proposal> p = ProposeAndEvaluate(m, s, x);
            if (!p || !TwoRefractions(p->y)) continue;
            if (fresh && !SharesOnlyTheEye(x, p->y)) continue;
            double code = p->y.luminance * m.Transition(*fx.ctx, p->y, x) /
                          (x.luminance * m.Transition(*fx.ctx, x, p->y));
            double indep =
                fresh ? RatioFresh(scene, x, p->y) : RatioLight(scene, x, p->y);
            b.worst = std::max(b.worst, std::abs(code / indep - 1));
            ++b.pairs;
        }
    return b;
}

TEST(MltRefraction, DetailedBalanceWithAnIndependentF) {
    test::MltFixture fx = test::MakeMltFixture(test::Sized(kPool, 32, 32, ""));
    const uint64_t seed = test::Seed(91);
    for (bool fromLight : {true, false}) {
        std::vector<MltPath> paths = Paths(*fx.ctx, fromLight, 150, seed + fromLight);
        ASSERT_GE(paths.size(), 100u) << (fromLight ? "light end" : "eye end");
        Balance light = Check(fx, LightPerturbation(), paths, false, seed + 7);
        Balance bidir = Check(fx, BidirectionalMutation(), paths, true, seed + 8);
        const char* end = fromLight ? "light end" : "eye end";
        std::printf(
            "%s: light perturbation %d pairs, worst |ratio / independent - 1| %.2g; "
            "bidirectional (fresh paths) %d pairs, worst %.2g\n",
            end, light.pairs, light.worst, bidir.pairs, bidir.worst);
        // Float rounding of directions from positions (Fresnel, cosines) only; a wrong
        // measure at a refraction (J = 1.2 to 3 here) or a stray J is far beyond (0.48
        // to 1.5 with MLT_TEST_FAULT=refraction-jacobian). Over ten fresh seed sets the
        // worst pair reached 6.8e-3 (grazing rays into ior 2.4): the bound is 2e-2, the
        // 2e-3 first set here held only for the committed seed.
        EXPECT_GT(light.pairs, 500) << end;
        EXPECT_GT(bidir.pairs, 30) << end;
        EXPECT_LT(light.worst, 2e-2) << end;
        EXPECT_LT(bidir.worst, 2e-2) << end;
    }
}

// ---- Agreement with bdpt --------------------------------------------------------------

constexpr int kSize = 16;

/// The share of the image's luminance in its bright half (the columns nearer the light).
double BrightShare(const Image& img) {
    return test::LuminanceShare(img, [&](int x, int) { return x >= img.width / 2; });
}

double RenderShare(const std::string& integrator, uint64_t seed,
                   const std::string& keys) {
    std::string render = ", \"integrator\": \"" + integrator +
                         "\", \"seed\": " + std::to_string(seed) + ", \"threads\": 0" +
                         keys;
    SceneDesc desc =
        ParseSceneString(test::Sized(kPool, kSize, kSize, render), "pool", ".");
    RenderResult r = test::RenderDescription(desc, 0);
    EXPECT_EQ(r.stats.badSamples, 0u) << integrator;
    return BrightShare(r.image);
}

TEST(MltRefraction, AgreesWithBdptOnTheBrightShare) {
    // Independent runs; mlt's are cheaper per unit of variance, so it gets more.
    constexpr int kMltRuns = 80, kBdptRuns = 60;
    std::vector<double> mlt, bdpt;
    for (int r = 0; r < kMltRuns; ++r)
        mlt.push_back(RenderShare(
            "mlt", test::Seed(700 + r),
            ", \"mutations_per_pixel\": 512, \"bootstrap_samples\": 4096, \"chains\": 8, "
            "\"mutation_weights\": {\"bidirectional\": 0.25, \"sensor\": 0, "
            "\"light\": 1, \"propagation\": 0}"));
    for (int r = 0; r < kBdptRuns; ++r)
        bdpt.push_back(RenderShare("bdpt", test::Seed(800 + r), ", \"spp\": 512"));
    test::SampleMean m = test::MeanOf(mlt), b = test::MeanOf(bdpt);
    test::TStat t = test::Welch(m, b);
    // One comparison at the case's false-alarm rate (kCaseFalseAlarm, 2e-6).
    test::Family family(1);
    const double halfWidth = family.Critical(t.dof) * std::hypot(m.stdErr, b.stdErr);
    std::printf(
        "bright share: mlt %.5f +- %.5f, bdpt %.5f +- %.5f, diff %+.2f%%, %s; "
        "resolution %.2f%%\n",
        m.mean, m.stdErr, b.mean, b.stdErr, 100 * (m.mean / b.mean - 1),
        family.Describe(t).c_str(), 100 * halfWidth / b.mean);
    EXPECT_TRUE(family.Check(t)) << family.Describe(t);
    // The budget resolves 1%: the half-width is about 0.8% of the share (0.98% at 56 and
    // 36 runs), so a 1% bias stands beyond the critical value. The bound is 1.2%: the
    // estimated standard error itself spreads by ~8% at these run counts, and a budget
    // check at the half-width's own value would fail by chance.
    EXPECT_LT(halfWidth, 0.012 * b.mean);
}

}  // namespace
}  // namespace mlt
