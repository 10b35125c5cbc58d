// The perturbations (integrators/mlt/{sensor,light,propagation}_perturbation.h):
// - each one's stated T(x -> y) is the density of its proposals, by chi-square in
//   configurations of one or two free dimensions: the moved vertex on a floor (sensor,
//   light), or on the sphere of the kept distance when it is in the fog (sensor, light:
//   tangent-plane coordinates of its direction), or its distance along the line from
//   x_k-2 (propagation: the density in r is T r^2, the r^2 of the volume measure).
//   Proposals that leave the window, fail, or land where f = 0 form the decline cell;
// - detailed balance on sampled pairs in the fog and VDB boxes with glass and a mirror
//   (singular chains before the eye, and after the light), with T evaluated afresh.
// False-alarm rate: 2e-6 per chi-square test (one per case, kCaseFalseAlarm); the
// detailed-balance cases are identities on sampled pairs (1e-9 relative), not tests.
#include <gtest/gtest.h>

#include <cmath>

#include "mlt/integrators/mlt/mutations.h"
#include "support/chi2.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

const char* kFloor = R"({
  "camera": { "eye": [0, 1.2, 1.8], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 50 },
  "film": { "width": 64, "height": 48 },
  "render": { "max_depth": 1, "dmin": 2, "dmax": 12 },
  "materials": { "floor": { "type": "ward", "diffuse": 0.4, "specular": 0.3, "roughness": 0.3 } },
  "shapes": [ { "type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0], "size": [4, 4],
                "material": "floor" } ],
  "lights": [ { "type": "point", "position": [0.4, 1.0, 0.3], "intensity": 1 } ],
  "media": [ { "type": "homogeneous", "sigma_a": 0.05, "sigma_s": [0.4, 0.3, 0.2],
               "phase": { "type": "hg", "g": 0.3 },
               "bounds": { "min": [-2, 0, -2], "max": [2, 2, 2] } } ]
})";

/// A bootstrap path light - x_1 - eye with x_1 on the floor (or in the fog).
MltPath ThreeVertexPath(const MltContext& ctx, bool medium) {
    for (const MltPath& x : test::BootstrapPaths(ctx, 400, test::Seed(5)))
        if (x.Vertices() == 3 && (x.v[1].type == VertexType::Medium) == medium) {
            // Away from the image border, so that most perturbations stay in the image.
            Vec2 p = x.pRaster;
            if (p.x > 16 && p.x < 48 && p.y > 12 && p.y < 36) return x;
        }
    ADD_FAILURE() << "no such path";
    return {};
}

void Check(const test::PointSampler& sample, const test::PointPdf& pdf, Vec2 lo, Vec2 hi,
           int res = 12) {
    test::RectChi2Options o;
    o.lo = lo;
    o.hi = hi;
    o.xRes = o.yRes = res;
    o.sampleCount = 200000;
    o.alpha = test::kCaseFalseAlarm;
    o.seed = test::Seed(o.seed);
    test::Chi2Result r = test::RectChi2Test(sample, pdf, o);
    EXPECT_TRUE(r.Passed()) << r.details;
    std::printf("%s\n", r.summary.c_str());
}

/// The moved vertex 1 on the floor: (x, z) in a window around x_1 of half-size h.
void CheckOnFloor(const test::MltFixture& fx, const Mutation& m, const MltPath& x,
                  float h) {
    uint64_t rays = 0;
    const Vec3 c = x.v[1].p;
    Vec2 lo(c.x - h, c.z - h), hi(c.x + h, c.z + h);
    test::PointSampler sample = [&](Rng& rng) -> std::optional<Vec2> {
        Sampler s{*fx.ctx, rng, rays};
        std::optional<Proposal> p = ProposeAndEvaluate(m, s, x);
        if (!p) return std::nullopt;
        Vec3 q = p->y.v[1].p;
        if (p->y.v[1].type != VertexType::Surface || q.x < lo.x || q.x >= hi.x ||
            q.z < lo.y || q.z >= hi.y)
            return std::nullopt;
        return Vec2(q.x, q.z);
    };
    test::PointPdf pdf = [&](double u, double v) {
        std::optional<Vertex> hit =
            test::SurfaceHit(*fx.ctx, Vec3(float(u), 1.9f, float(v)), Vec3(0, -1, 0));
        if (!hit) return 0.0;
        MltPath y = test::WithVertex(*fx.ctx, x, 1, *hit);
        EvaluatePath(fx.ctx->scene, &y);
        return y.luminance > 0 ? m.Transition(*fx.ctx, x, y) : 0.0;
    };
    Check(sample, pdf, lo, hi);
}

/// The moved medium vertex 1 at the kept distance d from `centre` (the eye or the light):
/// tangent-plane coordinates (a, b) of its direction about the old one, in [-h, h]^2.
/// The sphere's area element is d^2 dw = d^2 da db / (1 + a^2 + b^2)^(3/2).
void CheckOnSphere(const test::MltFixture& fx, const Mutation& m, const MltPath& x,
                   const Vec3& centre, float h) {
    uint64_t rays = 0;
    const float d = Distance(centre, x.v[1].p);
    const Frame frame = Frame::FromZ(Normalize(x.v[1].p - centre));
    test::PointSampler sample = [&](Rng& rng) -> std::optional<Vec2> {
        Sampler s{*fx.ctx, rng, rays};
        std::optional<Proposal> p = ProposeAndEvaluate(m, s, x);
        if (!p) return std::nullopt;
        Vec3 l = frame.ToLocal(Normalize(p->y.v[1].p - centre));
        if (l.z <= 0) return std::nullopt;
        Vec2 ab(l.x / l.z, l.y / l.z);
        if (std::abs(ab.x) >= h || std::abs(ab.y) >= h) return std::nullopt;
        return ab;
    };
    test::PointPdf pdf = [&](double a, double b) {
        Vec3 w = Normalize(frame.ToWorld(Vec3(float(a), float(b), 1)));
        Vec3 p = centre + w * d;
        MediumPoint mp = fx.ctx->media.At(p);
        MltPath y = test::WithVertex(*fx.ctx, x, 1, MediumVertex(p, mp, RGB(1)));
        EvaluatePath(fx.ctx->scene, &y);
        if (!(y.luminance > 0)) return 0.0;
        return m.Transition(*fx.ctx, x, y) * d * d / std::pow(1 + a * a + b * b, 1.5);
    };
    Check(sample, pdf, Vec2(-h, -h), Vec2(h, h));
}

/// The world length one pixel spans at p, seen from the eye.
float Footprint(const test::MltFixture& fx, const Vec3& p, const Vec3& from) {
    return fx.ctx->PixelAngle() * Distance(p, from);
}

TEST(MltSensorPerturbation, ProposalsHaveTheStatedDensityOnAFloor) {
    test::MltFixture fx = test::MakeMltFixture(kFloor);
    MltPath x = ThreeVertexPath(*fx.ctx, false);
    const Vec3 eye = x.Eye().p;
    float cosine = std::abs(Normalize(x.v[1].p - eye).y);
    CheckOnFloor(fx, SensorPerturbation(), x, 14 * Footprint(fx, x.v[1].p, eye) / cosine);
}

TEST(MltSensorPerturbation, ProposalsHaveTheStatedDensityInFog) {
    test::MltFixture fx = test::MakeMltFixture(kFloor);
    MltPath x = ThreeVertexPath(*fx.ctx, true);
    CheckOnSphere(fx, SensorPerturbation(), x, x.Eye().p, 14 * fx.ctx->PixelAngle());
}

TEST(MltLightPerturbation, ProposalsHaveTheStatedDensityOnAFloor) {
    test::MltFixture fx = test::MakeMltFixture(kFloor);
    MltPath x = ThreeVertexPath(*fx.ctx, false);
    const Vec3 light = x.v[0].p;
    float cosine = std::abs(Normalize(x.v[1].p - light).y);
    CheckOnFloor(fx, LightPerturbation(), x,
                 14 * Footprint(fx, x.v[1].p, light) / cosine);
}

TEST(MltLightPerturbation, ProposalsHaveTheStatedDensityInFog) {
    test::MltFixture fx = test::MakeMltFixture(kFloor);
    MltPath x = ThreeVertexPath(*fx.ctx, true);
    CheckOnSphere(fx, LightPerturbation(), x, x.v[0].p, 14 * fx.ctx->PixelAngle());
}

TEST(MltPropagationPerturbation, DistancesHaveTheStatedDensity) {
    test::MltFixture fx = test::MakeMltFixture(kFloor);
    MltPath x = ThreeVertexPath(*fx.ctx, true);
    PropagationPerturbation m;
    const Vec3 from = x.v[0].p, u = Normalize(x.v[1].p - from);
    const double r = Distance(from, x.v[1].p);
    const double reach = 1.05 * 12 * PropagationPerturbation::Scale(*fx.ctx, x);
    const double lo = std::max(0.0, r - reach), hi = r + reach;
    uint64_t rays = 0;
    // One free dimension: r, as the first coordinate; the second is a dummy in [0, 1).
    test::PointSampler sample = [&](Rng& rng) -> std::optional<Vec2> {
        Sampler s{*fx.ctx, rng, rays};
        std::optional<Proposal> p = ProposeAndEvaluate(m, s, x);
        if (!p) return std::nullopt;
        return Vec2(Distance(from, p->y.v[1].p), 0.5f);
    };
    test::PointPdf pdf = [&](double ry, double) {
        Vec3 p = from + u * float(ry);
        MltPath y =
            test::WithVertex(*fx.ctx, x, 1, MediumVertex(p, fx.ctx->media.At(p), RGB(1)));
        EvaluatePath(fx.ctx->scene, &y);
        if (!(y.luminance > 0)) return 0.0;
        return m.Transition(*fx.ctx, x, y) * ry *
               ry;  // T is relative to volume: dV = r^2 dr dw
    };
    test::RectChi2Options o;
    o.lo = Vec2(float(lo), 0);
    o.hi = Vec2(float(hi), 1);
    o.xRes = 60;
    o.yRes = 1;
    o.sampleCount = 200000;
    o.alpha = test::kCaseFalseAlarm;
    o.seed = test::Seed(o.seed);
    test::Chi2Result res = test::RectChi2Test(sample, pdf, o);
    EXPECT_TRUE(res.Passed()) << res.details;
    std::printf("%s\n", res.summary.c_str());
}

// ---- Through a planar mirror
// ------------------------------------------------------------ The retrace's Jacobian
// through a singular vertex (a lens/caustic perturbation through glass or a mirror): for
// a mirror point S between the perturbed end and the floor point D, T is stated with
// respect to the measure of the singular paths, (d2^2 / cos_D) dA_S (the delta at S
// integrated out, path/vertex.h), and both S and D follow one direction w from the eye
// (or light) at distance d1 and d1 + d2 (the unfolded path), so the density of D per
// floor area is
//   T * d1^2 d2^2 / (cos_S (d1 + d2)^2).

const char* kMirror = R"({
  "camera": { "eye": [0.2, 1.1, 1.2], "look_at": [0, 0.5, -1], "up": [0, 1, 0], "fov": 45 },
  "film": { "width": 64, "height": 48 },
  "render": { "max_depth": 2, "dmin": 2, "dmax": 12 },
  "materials": { "floor": { "type": "lambert", "albedo": 0.6 },
                 "mirror": { "type": "mirror", "reflectance": 0.9 } },
  "shapes": [
    { "type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0], "size": [4, 4], "material": "floor" },
    { "type": "quad", "center": [0, 1, -1], "normal": [0, 0, 1], "size": [4, 2], "material": "mirror" }
  ],
  "lights": [ { "type": "point", "position": [0.4, 1.3, 0.2], "intensity": 1 } ],
  "media": [ { "type": "homogeneous", "sigma_s": 0.2, "sigma_a": 0.02,
               "bounds": { "min": [-2, 0, -1], "max": [2, 2, 2] } } ]
})";

/// A path with a floor vertex and a mirror vertex (indices `floor`, `mirror`), from up
/// to 10000 bootstrap paths (3000 found none for one seed set in ten).
std::optional<MltPath> MirrorPath(const MltContext& ctx, int floor, int mirror) {
    for (const MltPath& x : test::BootstrapPaths(ctx, 10000, test::Seed(9)))
        if (x.Vertices() == 4 && x.v[size_t(floor)].ng.y > 0.5f &&
            x.v[size_t(mirror)].delta) {
            Vec2 p = x.pRaster;
            if (p.x > 16 && p.x < 48 && p.y > 12 && p.y < 36) return x;
        }
    return std::nullopt;
}

/// x with its floor vertex moved to D = (u, 0, v) and the mirror vertex where the path
/// from `end` (index of the eye or light) to D reflects; empty when off the mirror.
std::optional<MltPath> ViaMirror(const MltContext& ctx, const MltPath& x, int floor,
                                 int mirror, int end, double u, double v,
                                 double* density) {
    const Vec3 e = x.v[size_t(end)].p, D(float(u), 0, float(v));
    const Vec3 image(D.x, D.y, -2 - D.z);  // D reflected in the mirror's plane z = -1
    float t = (-1 - e.z) / (image.z - e.z);
    Vec3 S = e + (image - e) * t;
    std::optional<Vertex> m = test::SurfaceHit(ctx, e, S - e);
    std::optional<Vertex> f = test::SurfaceHit(ctx, Vec3(D.x, 1, D.z), Vec3(0, -1, 0));
    if (!m || !m->delta || !f || std::abs(m->p.z + 1) > 1e-3f) return std::nullopt;
    MltPath y = test::WithVertex(ctx, test::WithVertex(ctx, x, floor, *f), mirror, *m);
    // The mirror's lobe value for the new directions (radiance sense).
    Vertex& mv = y.v[size_t(mirror)];
    const Vertex& toEye = y.v[size_t(mirror + 1)];  // its neighbour on the eye's side
    std::optional<BsdfSample> bs =
        mv.bsdf->Sample(mv.frame.ToLocal(DirectionTo(mv, toEye)), 0, Vec2(0.5f, 0.5f),
                        TransportMode::Radiance);
    if (!bs) return std::nullopt;
    mv.fDelta = bs->f;
    mv.deltaPdf = bs->pdf;
    EvaluatePath(ctx.scene, &y);
    if (!(y.luminance > 0)) return std::nullopt;
    const double d1 = Distance(e, mv.p), d2 = Distance(mv.p, f->p);
    const double cosS = AbsDot(mv.ng, Normalize(mv.p - e));
    *density = d1 * d1 * d2 * d2 / (cosS * (d1 + d2) * (d1 + d2));
    return y;
}

void CheckViaMirror(const Mutation& m, int floor, int mirror, int end) {
    test::MltFixture fx = test::MakeMltFixture(kMirror);
    std::optional<MltPath> found = MirrorPath(*fx.ctx, floor, mirror);
    ASSERT_TRUE(found) << "no path with a floor and a mirror vertex";
    const MltPath& x = *found;
    const Vec3 c = x.v[size_t(floor)].p;
    const double d = Distance(x.v[size_t(end)].p, x.v[size_t(mirror)].p) +
                     Distance(x.v[size_t(mirror)].p, c);
    const float h = float(14 * fx.ctx->PixelAngle() * d /
                          std::abs(Normalize(c - x.v[size_t(mirror)].p).y));
    Vec2 lo(c.x - h, c.z - h), hi(c.x + h, c.z + h);
    uint64_t rays = 0;
    test::PointSampler sample = [&](Rng& rng) -> std::optional<Vec2> {
        Sampler s{*fx.ctx, rng, rays};
        std::optional<Proposal> p = ProposeAndEvaluate(m, s, x);
        if (!p) return std::nullopt;
        Vec3 q = p->y.v[size_t(floor)].p;
        if (q.x < lo.x || q.x >= hi.x || q.z < lo.y || q.z >= hi.y) return std::nullopt;
        return Vec2(q.x, q.z);
    };
    test::PointPdf pdf = [&](double u, double v) {
        double toArea = 0;
        std::optional<MltPath> y =
            ViaMirror(*fx.ctx, x, floor, mirror, end, u, v, &toArea);
        return y ? m.Transition(*fx.ctx, x, *y) * toArea : 0.0;
    };
    Check(sample, pdf, lo, hi);
}

TEST(MltSensorPerturbation, ProposalsHaveTheStatedDensityThroughAMirror) {
    // light - floor - mirror - eye: the image point moves, the floor point follows.
    CheckViaMirror(SensorPerturbation(), 1, 2, 3);
}

TEST(MltLightPerturbation, ProposalsHaveTheStatedDensityThroughAMirror) {
    // light - mirror - floor - eye: the emitted direction moves, the floor point follows.
    CheckViaMirror(LightPerturbation(), 2, 1, 0);
}

/// f(x) T(x->y) a(x->y) = f(y) T(y->x) a(y->x) on proposals from bootstrap paths.
void CheckDetailedBalance(const test::MltFixture& fx, const Mutation& m, int minPairs) {
    Rng rng(test::Seed(23));
    uint64_t rays = 0;
    Sampler s{*fx.ctx, rng, rays};
    int pairs = 0, accepted = 0;
    double worst = 0;
    for (const MltPath& x : test::BootstrapPaths(*fx.ctx, 600, test::Seed(13))) {
        for (int k = 0; k < 20; ++k) {
            std::optional<Proposal> p = ProposeAndEvaluate(m, s, x);
            if (!p) continue;
            double txy = m.Transition(*fx.ctx, x, p->y),
                   tyx = m.Transition(*fx.ctx, p->y, x);
            EXPECT_EQ(txy, p->transitionForward);
            EXPECT_EQ(tyx, p->transitionReverse);
            ASSERT_GT(txy, 0);
            Proposal back{x, tyx, txy};
            double axy = Acceptance(x, *p), ayx = Acceptance(p->y, back);
            double lhs = x.luminance * txy * axy, rhs = p->y.luminance * tyx * ayx;
            worst = std::max(worst, std::abs(lhs - rhs) / std::max(lhs, rhs));
            accepted += axy > 0;
            ++pairs;
        }
    }
    EXPECT_GT(pairs, minPairs);
    EXPECT_GT(accepted, pairs / 2);  // the reverse move exists
    EXPECT_LT(worst, 1e-9);
    std::printf("%s: %d pairs, %d with a > 0, worst balance error %.2g\n",
                ToString(m.Type()), pairs, accepted, worst);
}

TEST(MltPerturbations, DetailedBalanceFogBox) {
    test::MltFixture fx =
        test::MakeMltFixture(test::Sized(test::FogBoxScene(), 48, 32, ""));
    CheckDetailedBalance(fx, SensorPerturbation(), 2000);
    CheckDetailedBalance(fx, LightPerturbation(), 1000);
    CheckDetailedBalance(fx, PropagationPerturbation(), 500);
}

TEST(MltPerturbations, DetailedBalanceVdbBox) {
    std::string dir = test::TempDir("mlt-perturb-vdb");
    test::MltFixture fx =
        test::MakeMltFixture(test::Sized(test::VdbBoxScene(dir), 48, 32, ""), dir);
    CheckDetailedBalance(fx, SensorPerturbation(), 2000);
    CheckDetailedBalance(fx, LightPerturbation(), 1000);
    CheckDetailedBalance(fx, PropagationPerturbation(), 200);
}

TEST(MltPerturbations, DetailedBalanceSky) {
    test::MltFixture fx =
        test::MakeMltFixtureFromFile("scenes/glass-in-fog.json", 48, 32, 6);
    CheckDetailedBalance(fx, SensorPerturbation(), 2000);
    CheckDetailedBalance(fx, LightPerturbation(), 500);
    CheckDetailedBalance(fx, PropagationPerturbation(), 200);
}

}  // namespace
}  // namespace mlt
