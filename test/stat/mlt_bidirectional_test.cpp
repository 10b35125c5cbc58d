// The bidirectional mutation (integrators/mlt/bidirectional_mutation.h):
// - its stated T(x -> y) is the density of its proposals: chi-square of the regrown
//   vertex on a plane, (a) for a path light-floor-eye in a thin fog (the vertex grown
//   from the eye, or from the light, or a regenerated point light that lands where it
//   was: three ways summed), (b) for the third vertex of light-floor-wall-eye (grown
//   from the kept floor vertex or from the eye: the two splits summed). Proposals that
//   land elsewhere (in the fog, other surfaces, other lengths) or fail form the
//   decline cell, so a density that claims too much or too little mass fails too;
// - detailed balance on sampled pairs in the fog and VDB boxes with glass and a mirror:
//   f(x) T(x->y) a(x->y) = f(y) T(y->x) a(y->x), the proposal's T equal to Transition
//   evaluated afresh, and a reverse move that exists (T(y->x) > 0) for nearly every
//   accepted-able proposal.
// False-alarm rate: 2e-6 per chi-square test (one per case, kCaseFalseAlarm); the
// detailed-balance cases are identities on sampled pairs (1e-9 relative), not tests.
#include <gtest/gtest.h>

#include "mlt/integrators/mlt/bidirectional_mutation.h"
#include "support/chi2.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

const char* kPlane = R"({
  "camera": { "eye": [0, 1.6, 2.2], "look_at": [0, 0.2, 0], "up": [0, 1, 0], "fov": 60 },
  "film": { "width": 32, "height": 24 },
  "render": { "max_depth": {DEPTH} },
  "materials": { "floor": { "type": "lambert", "albedo": 0.6 },
                 "wall": { "type": "ward", "diffuse": 0.3, "specular": 0.3, "roughness": 0.3 } },
  "shapes": [
    { "type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0], "size": [2, 2], "material": "floor" },
    { "type": "quad", "center": [0, 1, -1], "normal": [0, 0, 1], "size": [2, 2], "material": "wall" }
  ],
  "lights": [ { "type": "point", "position": [0.3, 1.2, 0.2], "intensity": 1 } ],
  "media": [ { "type": "homogeneous", "sigma_a": 0.05, "sigma_s": [0.25, 0.2, 0.15],
               "phase": { "type": "hg", "g": 0.4 },
               "bounds": { "min": [-1, 0, -1], "max": [1, 2, 1] } } ]
})";

/// The path `x` with vertex `i` moved to the floor (or wall) point at (u, v).
std::optional<MltPath> WithVertexAt(const MltContext& ctx, const MltPath& x, int i,
                                    bool floor, double u, double v) {
    std::optional<Vertex> hit =
        floor ? test::SurfaceHit(ctx, Vec3(float(u), 1.9f, float(v)), Vec3(0, -1, 0))
              : test::SurfaceHit(ctx, Vec3(float(u), float(v), 0.9f), Vec3(0, 0, -1));
    if (!hit) return std::nullopt;
    return test::WithVertex(ctx, x, i, *hit);
}

/// Chi-square of the regrown vertex i of proposals from x, on the floor or the wall.
void CheckRegrowthHistogram(const test::MltFixture& fx, const MltPath& x, int i,
                            bool floor) {
    BidirectionalMutation mutation;
    uint64_t rays = 0;
    test::PointSampler sample = [&](Rng& rng) -> std::optional<Vec2> {
        Sampler s{*fx.ctx, rng, rays};
        std::optional<Proposal> p = ProposeAndEvaluate(mutation, s, x);
        if (!p || p->y.Vertices() != x.Vertices() || SamePath(x, p->y))
            return std::nullopt;
        for (int j = 0; j < x.Vertices(); ++j)
            if ((j == i) == SameVertex(x.v[size_t(j)], p->y.v[size_t(j)]))
                return std::nullopt;
        const Vertex& v = p->y.v[size_t(i)];
        bool onPlane = floor ? (v.ng.y > 0.5f && v.p.y < 1e-4f) : (v.ng.z > 0.5f);
        if (!onPlane) return std::nullopt;
        return floor ? Vec2(v.p.x, v.p.z) : Vec2(v.p.x, v.p.y);
    };
    // Propose returns only paths with f > 0 (the others are rejections, declined here).
    test::PointPdf pdf = [&](double u, double v) {
        std::optional<MltPath> y = WithVertexAt(*fx.ctx, x, i, floor, u, v);
        if (!y) return 0.0;
        EvaluatePath(fx.ctx->scene, &*y);
        return y->luminance > 0 ? mutation.Transition(*fx.ctx, x, *y) : 0.0;
    };
    test::RectChi2Options o;
    o.lo = floor ? Vec2(-1, -1) : Vec2(-1, 0);
    o.hi = floor ? Vec2(1, 1) : Vec2(1, 2);
    o.xRes = o.yRes = 12;
    o.sampleCount = 300000;  // 3M gives p-values of 0.3 to 0.9 too
    o.alpha = test::kCaseFalseAlarm;
    o.seed = test::Seed(o.seed);
    test::Chi2Result r = test::RectChi2Test(sample, pdf, o);
    EXPECT_TRUE(r.Passed()) << r.details;
    std::printf("%s\n", r.summary.c_str());
}

TEST(MltBidirectional, ProposalsHaveTheStatedDensityLightFloorEye) {
    test::MltFixture fx = test::MakeMltFixture(test::Fill(kPlane, "DEPTH", "1"));
    for (const MltPath& x : test::BootstrapPaths(*fx.ctx, 40, test::Seed(3))) {
        if (x.Vertices() != 3 || !(x.v[1].ng.y > 0.5f)) continue;
        CheckRegrowthHistogram(fx, x, 1, true);
        return;
    }
    FAIL() << "no light-floor-eye path";
}

TEST(MltBidirectional, ProposalsHaveTheStatedDensityLightFloorWallEye) {
    test::MltFixture fx = test::MakeMltFixture(test::Fill(kPlane, "DEPTH", "2"));
    for (const MltPath& x : test::BootstrapPaths(*fx.ctx, 200, test::Seed(3))) {
        if (x.Vertices() != 4 || !(x.v[1].ng.y > 0.5f) || !(x.v[2].ng.z > 0.5f)) continue;
        CheckRegrowthHistogram(fx, x, 2, false);
        return;
    }
    FAIL() << "no light-floor-wall-eye path";
}

void CheckDetailedBalance(const test::MltFixture& fx) {
    BidirectionalMutation mutation;
    Rng rng(test::Seed(11));
    uint64_t rays = 0;
    Sampler s{*fx.ctx, rng, rays};
    int pairs = 0, noReverse = 0;
    double worst = 0;
    for (const MltPath& x : test::BootstrapPaths(*fx.ctx, 300, test::Seed(7))) {
        for (int k = 0; k < 40; ++k) {
            std::optional<Proposal> p = ProposeAndEvaluate(mutation, s, x);
            if (!p || SamePath(x, p->y)) continue;
            double txy = mutation.Transition(*fx.ctx, x, p->y);
            double tyx = mutation.Transition(*fx.ctx, p->y, x);
            EXPECT_EQ(txy, p->transitionForward);
            EXPECT_EQ(tyx, p->transitionReverse);
            ASSERT_GT(txy, 0) << x << p->y;
            Proposal back{x, tyx, txy};
            double lhs = x.luminance * txy * Acceptance(x, *p);
            double rhs = p->y.luminance * tyx * Acceptance(p->y, back);
            if (tyx == 0) ++noReverse;
            double m = std::max(lhs, rhs);
            if (m > 0) worst = std::max(worst, std::abs(lhs - rhs) / m);
            ++pairs;
        }
    }
    EXPECT_GT(pairs, 2000);
    EXPECT_LT(worst, 1e-9);
    // A reverse move is missing only when y's light vertex is a kept x_m and x grew
    // vertices before it (a prepend, which the mutation never proposes).
    EXPECT_LT(noReverse, pairs / 20);
    std::printf("%d pairs, %d without a reverse move, worst balance error %.2g\n", pairs,
                noReverse, worst);
}

TEST(MltBidirectional, DetailedBalanceFogBox) {
    CheckDetailedBalance(
        test::MakeMltFixture(test::Sized(test::FogBoxScene(), 32, 24, "")));
}

TEST(MltBidirectional, DetailedBalanceVdbBox) {
    std::string dir = test::TempDir("mlt-bidir-vdb");
    CheckDetailedBalance(
        test::MakeMltFixture(test::Sized(test::VdbBoxScene(dir), 32, 24, ""), dir));
}

const char* kSky = R"({
  "camera": { "eye": [0, 1.6, 2.2], "look_at": [0, 0.2, 0], "up": [0, 1, 0], "fov": 60 },
  "film": { "width": 32, "height": 24 },
  "render": { "max_depth": 1 },
  "materials": { "floor": { "type": "lambert", "albedo": 0.6 } },
  "shapes": [ { "type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0], "size": [4, 4],
                "material": "floor" } ],
  "lights": [ { "type": "environment", "radiance": [0.4, 0.5, 0.7] },
              { "type": "sun", "direction": [-0.3, -1, -0.2], "irradiance": 2,
                "angular_radius": 5 } ],
  "media": [ { "type": "homogeneous", "sigma_s": 0.3, "sigma_a": 0.05,
               "bounds": { "min": [-2, 0, -2], "max": [2, 0.8, 2] } } ]
})";

// The light vertex at infinity regrown, the floor vertex kept: from the eye side (the
// escaped ray picks the sky with probability 1/2) or from the sky's emission (a
// direction and a disk point, joined to the floor vertex along the direction). Binned
// over the sphere of directions towards the light.
TEST(MltBidirectional, ProposalsHaveTheStatedDensityForASkyVertex) {
    test::MltFixture fx = test::MakeMltFixture(kSky);
    const std::vector<int>& infinite = fx.scene->InfiniteLights();
    ASSERT_EQ(infinite.size(), 2u);
    const int sky = infinite[0];
    std::optional<MltPath> start;
    for (const MltPath& x : test::BootstrapPaths(*fx.ctx, 400, test::Seed(3)))
        if (x.Vertices() == 3 && x.v[0].infinite && x.v[0].lightIndex == sky &&
            x.v[1].ng.y > 0.5f) {
            start = x;
            break;
        }
    ASSERT_TRUE(start);
    const MltPath& x = *start;
    BidirectionalMutation mutation;
    uint64_t rays = 0;
    test::DirectionSampler sample = [&](Rng& rng) -> std::optional<Vec3> {
        Sampler s{*fx.ctx, rng, rays};
        std::optional<Proposal> p = ProposeAndEvaluate(mutation, s, x);
        if (!p || p->y.Vertices() != 3 || !SameVertex(p->y.v[1], x.v[1]))
            return std::nullopt;
        const Vertex& y0 = p->y.v[0];
        if (!y0.infinite || y0.lightIndex != sky || SameVertex(y0, x.v[0]))
            return std::nullopt;
        return -y0.wInf;
    };
    test::DirectionPdf pdf = [&](const Vec3& w) {
        MltPath y = x;
        y.v[0].wInf = -w;
        y.T[0] = EdgeT(fx.ctx->media, y.v[0], y.v[1]);
        uint64_t r = 0;
        Rng unused;
        Sampler s{*fx.ctx, unused, r};
        if (VisibleEdgeT(s, y.v[0], y.v[1]).IsBlack()) return 0.0;
        EvaluatePath(fx.ctx->scene, &y);
        return y.luminance > 0 ? mutation.Transition(*fx.ctx, x, y) : 0.0;
    };
    test::SphereChi2Options o;
    o.sampleCount = 300000;
    o.alpha = test::kCaseFalseAlarm;
    o.seed = test::Seed(o.seed);
    test::Chi2Result r = test::SphereChi2Test(sample, pdf, o);
    EXPECT_TRUE(r.Passed()) << r.details;
    std::printf("%s\n", r.summary.c_str());
}

// Sun and sky: escaped eye sides that pick an infinite light, light starts on the
// emission disk.
TEST(MltBidirectional, DetailedBalanceSky) {
    CheckDetailedBalance(
        test::MakeMltFixtureFromFile("scenes/glass-in-fog.json", 32, 24, 6));
}

}  // namespace
}  // namespace mlt
