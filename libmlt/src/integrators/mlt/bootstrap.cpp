#include "mlt/integrators/mlt/bootstrap.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include "mlt/core/error.h"
#include "mlt/integrators/mlt/walk.h"
#include "mlt/path/connect.h"
#include "mlt/path/measurement.h"
#include "mlt/path/subpath.h"

namespace mlt {
namespace {

constexpr uint64_t kBootstrapTag = 0x6d6c742d626f6f74ULL;  // "mlt-boot"

/// A step through the n pixels of a round that visits each once (coprime to n) and
/// jumps about 0.618 n between consecutive samples, so that any prefix of a round is
/// spread evenly over the image.
uint64_t PixelStride(uint64_t n) {
    if (n <= 2) return 1;
    uint64_t stride = std::max<uint64_t>(1, uint64_t(std::llround(0.618 * double(n))));
    while (std::gcd(stride, n) != 1) ++stride;
    return stride % n;
}

/// Sample i's raster point: uniform in pixel (offset + (i mod n) * stride) mod n of the
/// n = width * height pixels, so that the pixels share the samples evenly
/// (stratification); over a whole number of rounds the points are uniform over the
/// image, the density the camera's DirectionPdf assumes. The offset comes from the
/// seed: a bootstrap cut short within its first round (a short time limit) then
/// still samples pixels spread over the image, each sample's pixel uniform over
/// the seeds, not the top rows only.
Vec2 StratifiedRaster(const Sampler& s, uint64_t seed, uint64_t sample) {
    if (!s.ctx.settings.stratifyBootstrap) return SampleRaster(s);
    const Camera& camera = s.ctx.scene.GetCamera();
    const uint64_t pixels = uint64_t(camera.Width()) * uint64_t(camera.Height());
    const uint64_t offset = HashSeed(seed, kBootstrapTag, pixels) % pixels;
    const uint64_t p = (offset + (sample % pixels) * PixelStride(pixels)) % pixels;
    Vec2 u = s.rng.Uniform2();
    return Vec2(float(p % uint64_t(camera.Width())) + u.x,
                float(p / uint64_t(camera.Width())) + u.y);
}

/// A sample's subpaths: bdpt's (path/subpath.h), in the cell model, with the camera
/// subpath's rays for equiangular sampling.
struct Subpaths {
    std::vector<Vertex> light, camera;
    std::vector<WalkRay> rays, lightRays;
};

void TraceSample(const Sampler& s, uint64_t seed, uint64_t sample, Subpaths* paths) {
    const int maxVertices = s.ctx.settings.maxVertices;
    const bool eq = s.ctx.equiangular.Any();
    CameraSubpath(Walker(s), StratifiedRaster(s, seed, sample), maxVertices,
                  &paths->camera, eq ? &paths->rays : nullptr);
    if (!eq) paths->rays.clear();
    LightSubpath(Walker(s), maxVertices - 1, &paths->light,
                 eq ? &paths->lightRays : nullptr);
    if (!eq) paths->lightRays.clear();
}

/// The context of the strategies that join a sample's subpaths.
WalkContext Joiner(const Sampler& s, const Subpaths& paths) {
    WalkContext ctx = Walker(s);
    if (s.ctx.equiangular.Any()) {
        ctx.equiangular = &s.ctx.equiangular;
        ctx.cameraRays = &paths.rays;
        ctx.lightRays = &paths.lightRays;
    }
    return ctx;
}

/// Visits the strategies (s, t) of the chains (two or more edges, at most max_depth
/// scattering events; an escaped camera vertex is one strategy per infinite light),
/// then the equiangular techniques on the camera rays and on the light rays (with each
/// camera vertex), those with a contribution,
/// in a fixed order, as visit(key, c), until it returns false. The strategies are
/// bdpt's (path/connect.h): s = 1 samples its light from the sample's stream, so a
/// replay visits the strategies before it again.
template <typename Visit>
void ForEachStrategy(const Sampler& sm, const Subpaths& paths, Visit&& visit) {
    const std::vector<int> none = {-1};
    const int maxVertices = sm.ctx.settings.maxVertices;
    const std::vector<Vertex>&light = paths.light, &camera = paths.camera;
    for (int t = 1; t <= int(camera.size()); ++t) {
        const bool escaped = camera[size_t(t - 1)].infinite;
        for (int s = 0; s <= int(light.size()); ++s) {
            if (s + t < 3 || s + t > maxVertices) continue;
            for (int inf : s == 0 && escaped ? sm.ctx.scene.InfiniteLights() : none) {
                std::optional<Contribution> c =
                    Connect(Joiner(sm, paths), light, s, camera, t, inf);
                if (!c || !(c->weight > 0) || c->L.IsBlack()) continue;
                if (!visit(StrategyResult{s, t, inf, false, c->L, c->weight}, *c)) return;
            }
        }
    }
    for (const WalkRay& ray : paths.rays) {
        const int t = ray.from + 2;
        if (!ray.equiangular || 1 + t > maxVertices) continue;
        std::optional<Contribution> c =
            ConnectEquiangular(Joiner(sm, paths), camera, ray);
        if (!c || !(c->weight > 0) || c->L.IsBlack()) continue;
        if (!visit(StrategyResult{1, t, -1, true, c->L, c->weight}, *c)) return;
    }
    for (const WalkRay& ray : paths.lightRays) {
        const int s = ray.from + 2;
        for (int t = 1; ray.equiangular && t <= int(camera.size()); ++t) {
            if (s + t > maxVertices) continue;
            std::optional<Contribution> c =
                ConnectEquiangularLight(Joiner(sm, paths), light, ray, camera, t);
            if (!c || !(c->weight > 0) || c->L.IsBlack()) continue;
            if (!visit(StrategyResult{s, t, -1, true, c->L, c->weight}, *c)) return;
        }
    }
}

/// The full path of strategy (s, t) with its edge transmittances: light[0 .. s-1],
/// then camera[t-1 .. 0], the connection's transmittance between them.
MltPath AssemblePath(const std::vector<Vertex>& light, int s,
                     const std::vector<Vertex>& camera, int t, const Contribution& c) {
    MltPath x;
    x.v = FullPath(light, s, camera, t, c);
    for (int i = 1; i < s; ++i)
        x.T.push_back(i == s - 1 && c.lightVertex ? c.lightVertex->T
                                                  : light[size_t(i)].T);
    if (s >= 1) x.T.push_back(c.Tconn);
    for (int j = t - 1; j >= 1; --j)
        x.T.push_back(j == t - 1 && c.cameraVertex ? c.cameraVertex->T
                                                   : camera[size_t(j)].T);
    x.v.front().delta = false;
    return x;
}

}  // namespace

std::vector<StrategyResult> BootstrapSample(const MltContext& ctx, uint64_t seed,
                                            uint64_t sample, uint64_t* rays) {
    Rng rng(HashSeed(seed, kBootstrapTag, sample));
    Sampler sm{ctx, rng, *rays};
    thread_local Subpaths paths;
    TraceSample(sm, seed, sample, &paths);
    std::vector<StrategyResult> out;
    ForEachStrategy(sm, paths, [&](const StrategyResult& r, const Contribution&) {
        out.push_back(r);
        return true;
    });
    return out;
}

std::optional<MltPath> ReplayStrategy(const MltContext& ctx, uint64_t seed,
                                      uint64_t sample, const StrategyResult& which,
                                      uint64_t* rays) {
    Rng rng(HashSeed(seed, kBootstrapTag, sample));
    Sampler sm{ctx, rng, *rays};
    Subpaths paths;
    TraceSample(sm, seed, sample, &paths);
    std::optional<MltPath> x;
    const int inf = which.s == 0 ? which.infiniteLight : -1;
    ForEachStrategy(sm, paths, [&](const StrategyResult& r, const Contribution& c) {
        if (r.s != which.s || r.t != which.t || r.infiniteLight != inf ||
            r.equiangular != which.equiangular)
            return true;
        x = AssemblePath(paths.light, r.s, paths.camera, r.t, c);
        return false;
    });
    if (!x) return std::nullopt;
    EvaluatePath(ctx.scene, &*x);
    if (!(x->luminance > 0)) return std::nullopt;
    return x;
}

double PoolWeight(const StrategyResult& r) {
    const double w = r.weight * double(r.L.Luminance());
    return w > 0 && std::isfinite(w) && r.L.IsFinite() ? w : 0.0;
}

Bootstrap RunBootstrap(const MltContext& ctx, uint64_t seed, uint64_t samples,
                       ThreadPool& pool, const Stop& stop, uint64_t minSamples,
                       const Stop* render) {
    constexpr uint64_t kBatch = 256;
    const int64_t batches = int64_t((samples + kBatch - 1) / kBatch);
    struct BatchResult {
        uint64_t samples = 0, rays = 0, bad = 0;
        std::vector<uint32_t> pool;
        std::vector<double> weights;
    };
    std::vector<BatchResult> results(static_cast<size_t>(batches));
    std::atomic<bool> stopped{false};
    pool.ParallelFor(batches, [&](int64_t bi) {
        // The required batches look at the render's condition only (not at `stopped`,
        // which a later batch run first may have set).
        const bool required = uint64_t(bi) * kBatch < minSamples;
        if (required ? render && (*render)() : stopped || stop()) {
            stopped = true;
            return;
        }
        BatchResult& r = results[size_t(bi)];
        const uint64_t end = std::min(samples, uint64_t(bi + 1) * kBatch);
        for (uint64_t i = uint64_t(bi) * kBatch; i < end; ++i, ++r.samples) {
            double weight = 0;
            for (const StrategyResult& sr : BootstrapSample(ctx, seed, i, &r.rays)) {
                const double w = sr.weight * double(sr.L.Luminance());
                if (!std::isfinite(w) || !sr.L.IsFinite()) ++r.bad;
                weight += PoolWeight(sr);
            }
            if (!(weight > 0)) continue;
            r.pool.push_back(uint32_t(i));
            r.weights.push_back(weight);
        }
    });
    // A stop leaves batches that never ran: keep samples 0 .. n-1 only, n the end of the
    // batches before the first gap, and with stratified samples whole rounds of the
    // image (a partial round would weight its pixels more) when there is one.
    uint64_t keep = 0;
    for (const BatchResult& r : results) {
        if (r.samples == 0) break;
        keep += r.samples;
    }
    const Camera& camera = ctx.scene.GetCamera();
    const uint64_t round = uint64_t(camera.Width()) * uint64_t(camera.Height());
    if (ctx.settings.stratifyBootstrap && keep < samples && keep >= round)
        keep -= keep % round;
    Bootstrap bs;
    double sum = 0, sumSq = 0;
    for (const BatchResult& r : results) {  // in sample order, whatever thread ran them
        bs.rays += r.rays;
        bs.bad += r.bad;
        for (size_t j = 0; j < r.pool.size() && r.pool[j] < keep; ++j) {
            bs.pool.push_back(r.pool[j]);
            bs.cdf.push_back(sum += r.weights[j]);
            sumSq += r.weights[j] * r.weights[j];
        }
    }
    bs.samples = keep;
    bs.b = keep ? sum / double(keep) : 0;
    // Var(b) = s^2 / n, s^2 = (sum W^2 - n b^2) / (n - 1) over all n samples.
    if (keep > 1)
        bs.bVariance =
            std::max(0.0, (sumSq - double(keep) * bs.b * bs.b) / double(keep - 1)) /
            double(keep);
    return bs;
}

std::optional<MltPath> StartPath(const MltContext& ctx, const Bootstrap& bs,
                                 uint64_t seed, double u1, double u2, uint64_t* rays) {
    if (bs.pool.empty()) return std::nullopt;
    const double target = u1 * bs.cdf.back();
    const size_t i = std::min(
        size_t(std::upper_bound(bs.cdf.begin(), bs.cdf.end(), target) - bs.cdf.begin()),
        bs.pool.size() - 1);
    const uint64_t sample = bs.pool[i];
    std::vector<StrategyResult> strategies = BootstrapSample(ctx, seed, sample, rays);
    double total = 0;
    for (const StrategyResult& r : strategies) total += PoolWeight(r);
    double acc = 0;
    const StrategyResult* chosen = nullptr;
    for (const StrategyResult& r : strategies) {
        if (!(PoolWeight(r) > 0)) continue;
        chosen = &r;
        acc += PoolWeight(r);
        if (u2 * total < acc) break;
    }
    if (!chosen) return std::nullopt;
    return ReplayStrategy(ctx, seed, sample, *chosen, rays);
}

}  // namespace mlt
