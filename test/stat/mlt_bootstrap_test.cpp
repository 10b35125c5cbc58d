// The start-up of Metropolis light transport (integrators/mlt/bootstrap.h) and the path
// state it produces (integrators/mlt/path_state.h), on small scenes with a chromatic
// fog or a VDB blob, a glass sphere, a mirror, an area and a point light:
// - FullPathDensities of a replayed bootstrap path reproduce the strategy's MIS weight
//   (power heuristic over every strategy's density), so they agree with BDPT's
//   connection densities (path/connect.h) vertex by vertex;
// - f(x) / p_s(x) of a replayed path (path/measurement.h with the cell model) equals the
//   strategy's unweighted contribution on paths too short for Russian roulette; for
//   the equiangular techniques (after the glass and the mirror: s = 1's towards the
//   lights, the connection's towards the camera vertex) the weight is the strategy's
//   times the share and p the technique's own density, both found again from the
//   singular vertex's ray;
// - replaying a sample reproduces the same path value;
// - b plus the directly seen emitters equals the image mean of bdpt (Welch t over 80
//   rounds of b and 24 bdpt runs), a budget that resolves 2%;
// - b's per-sample variance equals bdpt's per-sample variance of the image mean (Welch
//   t over 32 batch variances each: robust to the heavy tail of per-sample values).
// False-alarm rate: 2e-6 per statistical test (one comparison each); the other cases
// are identities, not tests. The cell model itself: test/stat/cell_media_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "mlt/integrators/bdpt.h"
#include "mlt/integrators/mlt/bootstrap.h"
#include "mlt/integrators/mlt/direct.h"
#include "mlt/integrators/mlt/walk.h"
#include "support/chi2.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/render.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

double RelDiff(double a, double b) {
    double m = std::max(std::abs(a), std::abs(b));
    return m == 0 ? 0 : std::abs(a - b) / m;
}

double StrategyDensity(const PathDensities& d, int s) {
    double p = 1;
    for (int i = 0; i < d.Size(); ++i) p *= i < s ? d.pL[size_t(i)] : d.pE[size_t(i)];
    return p;
}

/// The vertex x1 of strategy s that a ray from a singular vertex reached (s = 1: the
/// camera side's v[1], joined to the light v[0]; s >= 2: the light side's v[s-1],
/// joined to v[s]): the shares of free flight and of the equiangular technique in it,
/// and the latter's density over the former's, found again from the singular vertex's
/// ray through x1 (the same line within rounding) as the strategies found them. Empty
/// where no equiangular technique competes (WalkRay::equiangular).
struct Shares {
    double freeFlight = 1, equiangular = 0, densityRatio = 1;
};
std::optional<Shares> SharesOf(const MltContext& ctx, const MltPath& x, int s) {
    const bool camera = s == 1;
    const Vertex& x1 = x.v[size_t(camera ? 1 : s - 1)];
    const Vertex& from = x.v[size_t(camera ? 2 : s - 2)];
    const Vertex& target = x.v[size_t(camera ? 0 : s)];
    if (x1.type != VertexType::Medium || !from.delta || !ctx.equiangular.Any())
        return std::nullopt;
    const int lightIndex = camera ? target.lightIndex : -1;
    // The spawned origin is off the vertex: the direction from there.
    Ray ray = SpawnFrom(from, DirectionTo(from, x1));
    ray.d = Normalize(x1.p - ray.o);
    std::optional<SurfaceInteraction> si = ctx.scene.Intersect(ray);
    ray.tMax = si ? si->t : kInfinity;
    const MediaSegment seg(ctx.scene, ctx.equiangular, ray, ray.tMax);
    const float t = Dot(x1.p - ray.o, ray.d);
    const std::optional<Equiangular> es = seg.Towards(lightIndex, target.p);
    if (!es) return Shares{};
    const MediaSegment::Shares sh = seg.SharesAt(lightIndex, target.p, t);
    return Shares{sh.freeFlight, sh.equiangular, es->Pdf(t) / seg.FreeFlightDensity(t)};
}

/// `minEquiangular`: how many of the strategies must be equiangular techniques.
void CheckReplayedStrategies(const test::MltFixture& fx, int minEquiangular = 0) {
    const MltContext& ctx = *fx.ctx;
    uint64_t rays = 0;
    int checked = 0, ratioChecked = 0, equiangular = 0;
    double worstWeight = 0, worstRatio = 0;
    for (uint64_t i = 0; i < 3000; ++i) {
        for (const StrategyResult& r : BootstrapSample(ctx, 5, i, &rays)) {
            std::optional<MltPath> x = ReplayStrategy(ctx, 5, i, r, &rays);
            ASSERT_TRUE(x) << "sample " << i << " s=" << r.s << " t=" << r.t;
            PathDensities d = FullPathDensities(*fx.scene, *x);
            // A vertex after a singular one: the strategy's share of the weight, and
            // for the equiangular technique its own density. (Found again from a
            // medium vertex within 1e-2 of the singular one, the ray loses digits to
            // float positions: those are left out.)
            double share = 1, ratio = 1;
            if (const std::optional<Shares> sh = SharesOf(ctx, *x, r.s)) {
                const int i = r.s == 1 ? 1 : r.s - 1, j = r.s == 1 ? 2 : r.s - 2;
                if (Distance(x->v[size_t(i)].p, x->v[size_t(j)].p) < 1e-2f) continue;
                share = r.equiangular ? sh->equiangular : sh->freeFlight;
                ratio = r.equiangular ? sh->densityRatio : 1;
            }
            if (r.equiangular) {
                ASSERT_GT(share, 0) << *x;
                ++equiangular;
            }
            double w = MisWeight(d, r.s) * share;
            worstWeight = std::max(worstWeight, RelDiff(w, r.weight));
            EXPECT_LT(RelDiff(w, r.weight), 1e-3)
                << *x << " s=" << r.s << " t=" << r.t << " eq=" << r.equiangular
                << " share=" << share << " w1=" << MisWeight(d, r.s)
                << " weight=" << r.weight;
            ++checked;
            // Russian roulette starts at the fourth scattering event of a subpath.
            if (r.s > 4 || r.t > 5) continue;
            double fp = x->luminance / (StrategyDensity(d, r.s) * ratio);
            worstRatio = std::max(worstRatio, RelDiff(fp, r.L.Luminance()));
            // Float arithmetic; paths into corners (vertices 1e-3 apart) lose digits.
            EXPECT_LT(RelDiff(fp, r.L.Luminance()), 1e-2) << *x << " s=" << r.s;
            ++ratioChecked;
        }
    }
    EXPECT_GT(checked, 2000);
    EXPECT_GE(equiangular, minEquiangular);
    std::printf(
        "%d strategies (%d equiangular): worst MIS weight rel. error %.2g; %d f/p "
        "checks: worst %.2g\n",
        checked, equiangular, worstWeight, ratioChecked, worstRatio);
}

TEST(MltBootstrap, ReplayedPathsHaveBdptDensitiesFog) {
    CheckReplayedStrategies(
        test::MakeMltFixture(test::Sized(test::FogBoxScene(), 32, 24, "")), 100);
}

TEST(MltBootstrap, ReplayedPathsHaveBdptDensitiesVdb) {
    std::string dir = test::TempDir("mlt-bootstrap-vdb");
    CheckReplayedStrategies(
        test::MakeMltFixture(test::Sized(test::VdbBoxScene(dir), 32, 24, ""), dir));
}

// Sun (with a disk) and sky, a VDB cloud, glass and a mirror: paths to infinity.
TEST(MltBootstrap, ReplayedPathsHaveBdptDensitiesSky) {
    CheckReplayedStrategies(
        test::MakeMltFixtureFromFile("scenes/glass-in-fog.json", 32, 24, 6));
}

TEST(MltBootstrap, ReplayReproducesThePathValue) {
    test::MltFixture fx =
        test::MakeMltFixture(test::Sized(test::FogBoxScene(), 32, 24, ""));
    uint64_t rays = 0;
    for (uint64_t i = 0; i < 200; ++i) {
        for (const StrategyResult& r : BootstrapSample(*fx.ctx, 9, i, &rays)) {
            std::optional<MltPath> a = ReplayStrategy(*fx.ctx, 9, i, r, &rays);
            std::optional<MltPath> b = ReplayStrategy(*fx.ctx, 9, i, r, &rays);
            ASSERT_TRUE(a && b);
            EXPECT_EQ(a->luminance, b->luminance);
            EXPECT_EQ(a->color, b->color);
            EXPECT_EQ(a->pRaster.x, b->pRaster.x);
            EXPECT_EQ(a->Vertices(), b->Vertices());
        }
    }
}

// A bootstrap whose share of the time limit is over at once still takes its first whole
// round of the image (so that b stays unbiased) and stops there; when the render itself
// stops, it takes nothing. Identities, not statistics.
TEST(MltBootstrap, AStoppedBootstrapKeepsItsFirstWholeRound) {
    test::MltFixture fx =
        test::MakeMltFixture(test::Sized(test::FogBoxScene(false), 32, 24, ""));
    fx.ctx->settings.stratifyBootstrap = true;
    ThreadPool pool(2);
    RenderControl over;
    over.timeLimit = 1e-9;
    const Stop stopped(over), never;
    while (!stopped()) {
    }
    const uint64_t round = 32 * 24, seed = test::Seed(5);
    const Bootstrap first = RunBootstrap(*fx.ctx, seed, round, pool, never);
    const Bootstrap cut =
        RunBootstrap(*fx.ctx, seed, 4 * round, pool, stopped, round, &never);
    EXPECT_EQ(cut.samples, round);
    EXPECT_EQ(cut.b, first.b);
    EXPECT_EQ(cut.pool, first.pool);
    EXPECT_EQ(
        RunBootstrap(*fx.ctx, seed, 4 * round, pool, stopped, round, &stopped).samples,
        0u);
}

TEST(MltBootstrap, PowerPlusDirectMatchesBdptImageMean) {
    const std::string scene = test::FogBoxScene(false);
    test::MltFixture fx = test::MakeMltFixture(test::Sized(scene, 32, 24, ""));
    fx.ctx->settings.stratifyBootstrap = true;
    // b and its standard error from the per-sample sums (whole rounds of the 768 pixels;
    // the error of the sum over a round, as the pixels are strata).
    const uint64_t n = 768 * 80, seed = test::Seed(21);
    std::vector<double> rounds(n / 768, 0.0);
    uint64_t rays = 0;
    for (uint64_t i = 0; i < n; ++i)
        for (const StrategyResult& r : BootstrapSample(*fx.ctx, seed, i, &rays))
            rounds[i / 768] += r.weight * r.L.Luminance() / 768;
    test::SampleMean bm = test::MeanOf(rounds);
    double b = bm.mean, bErr = bm.stdErr;
    ThreadPool pool(0);
    Bootstrap bs = RunBootstrap(*fx.ctx, seed, n, pool, Stop());
    EXPECT_NEAR(bs.b, b, 1e-12 * b);  // the parallel run sums the same samples
    Image direct = RenderDirect(*fx.ctx, seed, 1024, pool, Stop()).image;
    // The direct part (1024 spp of the directly seen emitters) is taken as exact: the
    // spread of its pixels is the image's content, not its error.
    double mlt = b + test::MeanOverPixels(direct).mean;
    test::SampleMean mltMean{mlt, bErr, bm.n};
    // bdpt's image mean and its standard error over independent renders (the spread of
    // pixel values over the image says nothing about the error of its mean).
    std::vector<double> means;
    // 24 runs at 8 spp (12 at 16 before: the same work, t at more dof).
    for (int run = 0; run < 24; ++run) {
        std::string render = R"(, "integrator": "bdpt", "spp": 8, "seed": )" +
                             std::to_string(test::Seed(100 + uint64_t(run)));
        means.push_back(
            test::MeanOverPixels(
                test::RenderSceneJson(test::Sized(scene, 32, 24, render)).image)
                .mean);
    }
    test::SampleMean m = test::MeanOf(means);
    test::Family family(1);
    test::TStat t = test::Welch(mltMean, m);
    std::printf("b = %.5f +- %.5f, direct %.5f, bdpt mean %.5f +- %.5f\n", b, bErr,
                mlt - b, m.mean, m.stdErr);
    EXPECT_TRUE(family.Check(t)) << family.Describe(t);
    const double se = std::hypot(mltMean.stdErr, m.stdErr);
    EXPECT_LT(family.Critical(t.dof) * se, 0.02 * m.mean);  // the check has teeth
}

/// The variances of `batches` consecutive batches of x (each an unbiased estimate).
std::vector<double> BatchVariances(const std::vector<double>& x, int batches) {
    std::vector<double> v;
    const size_t size = x.size() / size_t(batches);
    for (int k = 0; k < batches; ++k) {
        std::vector<double> batch(x.begin() + long(k * size),
                                  x.begin() + long((k + 1) * size));
        test::SampleMean m = test::MeanOf(batch);
        v.push_back(m.stdErr * m.stdErr * double(m.n));
    }
    return v;
}

/// One bdpt camera sample's share of the image mean, times the sample count: what goes
/// to its pixel plus its light-tracing splats (which the film scales by pixels over
/// samples).
double BdptSampleValue(const Scene& scene, const Propagation& pdfT,
                       const EquiangularTargets& equiangular, int x, int y, Rng& rng) {
    SampleCounters counters;
    const Vec2 u = rng.Uniform2();
    const Vec2 p(float(x) + u.x, float(y) + u.y);
    double v = Bdpt::SamplePixel(scene, pdfT, p, PixelSampler::Independent(rng), counters,
                                 &equiangular)
                   .Luminance();
    for (const Splat& sp : counters.splats) v += sp.value.Luminance();
    return std::isfinite(v) ? v : 0.0;
}

// Both estimators evaluate the same strategies with the same weights on subpaths sampled
// alike, so their per-sample spreads must agree (fog-room shows no emitter: bdpt's image
// mean is b's integral). With Russian roulette played on the scattering weights alone,
// walks in its thin fog were cut early and each survival weighed up to 17 times: b's
// variance was 1.5 times bdpt's over 65k samples and 9 times over these 131k (a heavy
// tail, which fails the second check).
TEST(MltBootstrap, PerSampleVarianceMatchesBdpt) {
    test::MltFixture fx = test::MakeMltFixtureFromFile("scenes/fog-room.json", 32, 32, 6);
    fx.ctx->settings.stratifyBootstrap = true;
    const int width = 32, pixels = 32 * 32;
    const uint64_t n = 128 * uint64_t(pixels);
    std::vector<double> boot, bdpt;
    uint64_t rays = 0;
    const MarcherPropagation pdfT(fx.scene->Media());
    for (uint64_t i = 0; i < n; ++i) {
        double w = 0;
        for (const StrategyResult& r : BootstrapSample(*fx.ctx, test::Seed(3), i, &rays))
            w += PoolWeight(r);
        boot.push_back(w);
        // The same pixel as bootstrap sample i (stratified), an independent stream.
        Rng rng(HashSeed(test::Seed(4), 0x62647074, i));
        const int p = int(i % uint64_t(pixels));
        bdpt.push_back(BdptSampleValue(*fx.scene, pdfT, fx.ctx->equiangular, p % width,
                                       p / width, rng));
    }
    // 32 batches of 4096 samples: whole rounds of the stratified pixels each.
    const test::SampleMean b = test::MeanOf(BatchVariances(boot, 32));
    const test::SampleMean d = test::MeanOf(BatchVariances(bdpt, 32));
    test::Family family(1);
    const test::TStat t = test::Welch(b, d);
    const double err = std::hypot(b.stdErr, d.stdErr);
    std::printf(
        "per-sample variance: bootstrap %.5f +- %.5f, bdpt %.5f +- %.5f: ratio %.3f\n",
        b.mean, b.stdErr, d.mean, d.stdErr, b.mean / d.mean);
    EXPECT_TRUE(family.Check(t)) << family.Describe(t);
    EXPECT_LT(family.Critical(t.dof) * err,
              0.25 * d.mean);  // resolves a difference of 25%
}

}  // namespace
}  // namespace mlt
