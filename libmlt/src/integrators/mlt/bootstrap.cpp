#include "mlt/integrators/mlt/bootstrap.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "mlt/core/error.h"
#include "mlt/geometry/ray_caster.h"
#include "mlt/integrators/mlt/walk.h"
#include "mlt/path/connect.h"
#include "mlt/path/measurement.h"

namespace mlt {
namespace {

constexpr uint64_t kBootstrapTag = 0x6d6c742d626f6f74ULL;  // "mlt-boot"

// ---- Subpaths ----------------------------------------------------------------------

/// Walks from the last vertex of `path` along `w` until `maxVertices`, absorption or
/// escape, with Russian roulette, filling beta, T and the densities of each vertex.
void RandomWalk(const Sampler& s, Vec3 w, RGB beta, TransportMode mode,
                size_t maxVertices, std::vector<Vertex>* path) {
    RGB throughput(1);
    for (int bounces = 0; path->size() < maxVertices; ++bounces) {
        // Camera subpaths that leave the scene end on the infinite lights.
        std::optional<Hop> hop =
            Propagate(s, path->back(), w, mode == TransportMode::Radiance);
        if (!hop) return;
        // The roulette's throughput takes the propagation factor too (T / pdf, about
        // 1 / sigma_t at a medium vertex), as bdpt's does. Without it a medium vertex
        // counted sigma_s f_p / p, a length^-1: in fog-room's thin fog (sigma_s 0.06)
        // from the fourth scattering event on each one in the fog ended the walk with
        // probability about 0.94 (and survivors weighed 17 times more).
        const RGB propagation = hop->T / float(hop->pdf);
        beta *= propagation;
        throughput *= propagation;
        if (beta.IsBlack() || !beta.IsFinite()) return;
        hop->v.beta = beta;
        hop->v.T = hop->T;
        path->push_back(hop->v);
        LinkDensities(s.ctx.scene, mode, path);
        if (path->size() >= maxVertices || hop->v.infinite) return;
        std::optional<ScatterSample> sc = ScatterAt(s, &path->back(), -w, mode);
        if (!sc) return;
        beta *= sc->weight;
        throughput *= sc->weight;
        w = sc->wi;
        if (beta.IsBlack() || !beta.IsFinite()) return;
        if (!SurvivesRoulette(bounces, &throughput, &beta, s.rng)) return;
    }
}

/// Sample i's raster point: uniform in pixel i mod (width * height), so that the pixels
/// share the samples evenly (stratification); over a whole number of rounds the points
/// are uniform over the image, the density the camera's DirectionPdf assumes.
Vec2 StratifiedRaster(const Sampler& s, uint64_t sample) {
    if (!s.ctx.settings.stratifyBootstrap) return SampleRaster(s);
    const Camera& camera = s.ctx.scene.GetCamera();
    const uint64_t pixels = uint64_t(camera.Width()) * uint64_t(camera.Height());
    const uint64_t p = sample % pixels;
    Vec2 u = s.rng.Uniform2();
    return Vec2(float(p % uint64_t(camera.Width())) + u.x,
                float(p / uint64_t(camera.Width())) + u.y);
}

void CameraWalk(const Sampler& s, uint64_t sample, std::vector<Vertex>* camera) {
    const Scene& scene = s.ctx.scene;
    camera->clear();
    camera->push_back(CameraVertex(scene.GetCamera()));
    Vec3 w = scene.GetCamera().GenerateRay(StratifiedRaster(s, sample)).d;
    if (!(scene.GetCamera().DirectionPdf(w) > 0)) return;
    RandomWalk(s, w, RGB(1), TransportMode::Radiance, size_t(s.ctx.settings.maxVertices),
               camera);
}

void LightWalk(const Sampler& s, std::vector<Vertex>* light) {
    light->clear();
    std::optional<LightStart> ls = SampleLightStart(s);
    if (!ls) return;
    ls->v.pdfFwd = ls->OriginDensity();
    ls->v.beta = ls->Le / float(ls->pdfPos);
    light->push_back(ls->v);
    RGB beta = ls->Le * (CosAt(ls->v, ls->w) / float(ls->pdfPos * ls->pdfDir));
    RandomWalk(s, ls->w, beta, TransportMode::Importance,
               size_t(s.ctx.settings.maxVertices - 1), light);
}

// ---- Strategies --------------------------------------------------------------------

/// f / p of strategy (s, t) and the transmittance of its connection (s >= 1).
struct Joined {
    RGB L;
    RGB Tc{1};
};

/// `pt` is camera[t-1], or for s = 0 its copy with the infinite light assigned; `qs`
/// is light[s-1], or for s = 1 the light vertex sampled from pt.
std::optional<Joined> Join(const Sampler& sm, const std::vector<Vertex>& light, int s,
                           const Vertex* qsp, const std::vector<Vertex>& camera, int t,
                           const Vertex& pt) {
    const Scene& scene = sm.ctx.scene;
    Joined j;
    if (s == 0) {
        if (!pt.light || (pt.type != VertexType::Surface && !pt.infinite))
            return std::nullopt;
        j.L = pt.beta * EmissionFactor(pt, camera[size_t(t - 2)]);
        return j;
    }
    const Vertex& qs = *qsp;
    if (qs.delta || pt.delta || pt.infinite) return std::nullopt;
    RGB fq = s == 1 ? EmissionFactor(qs, pt) * float(1 / qs.pdfFwd)
                    : ScatterFactor(scene, qs, light[size_t(s - 2)], pt) * qs.beta;
    RGB fp = t == 1 ? ImportanceFactor(scene, pt, qs)
                    : ScatterFactor(scene, pt, qs, camera[size_t(t - 2)]) * pt.beta;
    j.L = fq * EdgeFactor(qs, pt, RGB(1)) * fp;
    if (j.L.IsBlack()) return std::nullopt;
    j.Tc = VisibleEdgeT(sm, qs, pt);
    j.L *= j.Tc;
    if (j.L.IsBlack()) return std::nullopt;
    return j;
}

double StrategyWeight(const Scene& scene, const std::vector<Vertex>& light, int s,
                      const Vertex* qs, const std::vector<Vertex>& camera, int t,
                      const Vertex& pt, const RGB& Tc) {
    PathDensities d;
    ConnectionDensities(scene, light, s, qs, camera, t, pt, Tc, &d);
    return MisWeight(d, s);
}

constexpr uint64_t kNeeTag = 0x6d6c742d6e656500ULL;  // "mlt-nee", plus t

/// Strategy s = 1's light vertex for camera vertex pt = camera[t-1]: sampled afresh
/// from pt, as next-event estimation does (path/subpath.h: SampleLightVertex, whose
/// density is LightOriginDensity), from its own stream, so that replaying one strategy
/// needs no other. Several light samples per sample make b cheaper to estimate.
std::optional<Vertex> NeeVertex(const Sampler& sm, uint64_t seed, uint64_t sample, int t,
                                const Vertex& pt) {
    Rng rng(HashSeed(seed, kNeeTag + uint64_t(t), sample));
    const PdfTransmittance pdfT(sm.ctx.scene);  // SampleLightVertex does not read it
    WalkContext wc{sm.ctx.scene, pdfT, rng, sm.rays};
    std::optional<SampledLight> sl = SampleLightVertex(wc, pt);
    if (!sl) return std::nullopt;
    return sl->vertex;
}

/// The light-side end qs of strategy (s, t): light[s-1], or the NEE vertex for s = 1.
std::optional<Vertex> LightEnd(const Sampler& sm, uint64_t seed, uint64_t sample,
                               const std::vector<Vertex>& light, int s, int t,
                               const Vertex& pt) {
    if (s == 1 && t >= 2 && !pt.infinite && !pt.delta)
        return NeeVertex(sm, seed, sample, t, pt);
    if (s >= 1 && s <= int(light.size())) return light[size_t(s - 1)];
    return std::nullopt;
}

/// camera[t-1] for strategy (s, t), with infinite light `infinite` assigned when it is
/// an escaped vertex (s = 0); empty when that light does not apply.
std::optional<Vertex> EndVertex(const Scene& scene, const std::vector<Vertex>& camera,
                                int t, int infinite) {
    Vertex pt = camera[size_t(t - 1)];
    if (!pt.infinite) return infinite < 0 ? std::optional<Vertex>(pt) : std::nullopt;
    if (infinite < 0) return pt;
    pt.lightIndex = infinite;
    pt.light = scene.Lights()[size_t(infinite)].get();
    if (pt.light->IsDelta()) return std::nullopt;
    return pt;
}

/// Whether strategy (s, t) belongs to the chains: two or more edges, at most max_depth
/// scattering events, and a t = 1 connection that lands on the image.
bool ChainStrategy(const MltContext& ctx, const std::vector<Vertex>& light, int s,
                   const std::vector<Vertex>& camera, int t) {
    int n = s + t;
    if (n < 3 || n > ctx.settings.maxVertices) return false;
    if (t == 1) {
        if (s > int(light.size())) return false;
        const Vertex& qs = light[size_t(s - 1)];
        return bool(ctx.scene.GetCamera().RasterPosition(DirectionTo(camera[0], qs)));
    }
    return s <= int(light.size()) || (s == 1 && t >= 2);
}

void TraceSample(const Sampler& s, uint64_t sample, std::vector<Vertex>* light,
                 std::vector<Vertex>* camera) {
    CameraWalk(s, sample, camera);
    LightWalk(s, light);
}

/// Strategy (s, t) (with infinite light `inf` for an escaped camera vertex): its
/// contribution and weight, and, when `path` is given, its full path.
std::optional<StrategyResult> EvaluateStrategy(const Sampler& sm, uint64_t seed,
                                               uint64_t sample,
                                               const std::vector<Vertex>& light, int s,
                                               std::vector<Vertex>& camera, int t,
                                               int inf, MltPath* path);

}  // namespace

std::vector<StrategyResult> BootstrapSample(const MltContext& ctx, uint64_t seed,
                                            uint64_t sample, uint64_t* rays) {
    Rng rng(HashSeed(seed, kBootstrapTag, sample));
    Sampler sm{ctx, rng, *rays};
    thread_local std::vector<Vertex> light, camera;
    TraceSample(sm, sample, &light, &camera);
    std::vector<StrategyResult> out;
    std::vector<int> none = {-1};
    for (int t = 1; t <= int(camera.size()); ++t) {
        const bool escaped = camera[size_t(t - 1)].infinite;
        for (int s = 0; s <= std::max(1, int(light.size())); ++s) {
            if ((s == 0 && t < 2) || !ChainStrategy(ctx, light, s, camera, t)) continue;
            // An escaped camera vertex is one strategy per infinite light.
            for (int inf : s == 0 && escaped ? ctx.scene.InfiniteLights() : none) {
                std::optional<StrategyResult> r =
                    EvaluateStrategy(sm, seed, sample, light, s, camera, t, inf, nullptr);
                if (r) out.push_back(*r);
            }
        }
    }
    return out;
}

namespace {

/// The full path of strategy (s, t): light[0 .. s-1], then camera[t-1 .. 0].
MltPath AssemblePath(const std::vector<Vertex>& light, int s,
                     const std::vector<Vertex>& camera, int t, const RGB& Tc) {
    MltPath x;
    for (int i = 0; i < s; ++i) {
        x.v.push_back(light[size_t(i)]);
        if (i >= 1) x.T.push_back(light[size_t(i)].T);
    }
    if (s >= 1) x.T.push_back(Tc);
    for (int j = t - 1; j >= 0; --j) {
        x.v.push_back(camera[size_t(j)]);
        if (j >= 1) x.T.push_back(camera[size_t(j)].T);
    }
    x.v.front().delta = false;
    return x;
}

}  // namespace

namespace {

std::optional<StrategyResult> EvaluateStrategy(const Sampler& sm, uint64_t seed,
                                               uint64_t sample,
                                               const std::vector<Vertex>& light, int s,
                                               std::vector<Vertex>& camera, int t,
                                               int inf, MltPath* path) {
    const Scene& scene = sm.ctx.scene;
    std::optional<Vertex> pt = EndVertex(scene, camera, t, inf);
    if (!pt) return std::nullopt;
    std::optional<Vertex> qs;
    if (s >= 1) {
        qs = LightEnd(sm, seed, sample, light, s, t, *pt);
        if (!qs) return std::nullopt;
    }
    std::optional<Joined> j = Join(sm, light, s, qs ? &*qs : nullptr, camera, t, *pt);
    if (!j || j->L.IsBlack()) return std::nullopt;
    double w =
        StrategyWeight(scene, light, s, qs ? &*qs : nullptr, camera, t, *pt, j->Tc);
    if (!(w > 0)) return std::nullopt;
    if (path) {
        std::vector<Vertex> prefix(light.begin(),
                                   light.begin() + std::min<int>(s, int(light.size())));
        if (s >= 1) prefix.resize(size_t(s)), prefix[size_t(s - 1)] = *qs;
        Vertex saved = camera[size_t(t - 1)];
        camera[size_t(t - 1)] = *pt;
        *path = AssemblePath(prefix, s, camera, t, j->Tc);
        camera[size_t(t - 1)] = saved;
    }
    return StrategyResult{s, t, inf, j->L, w};
}

}  // namespace

std::optional<MltPath> ReplayStrategy(const MltContext& ctx, uint64_t seed,
                                      uint64_t sample, int s, int t, int infiniteLight,
                                      uint64_t* rays) {
    Rng rng(HashSeed(seed, kBootstrapTag, sample));
    Sampler sm{ctx, rng, *rays};
    std::vector<Vertex> light, camera;
    TraceSample(sm, sample, &light, &camera);
    if (t > int(camera.size()) || t < 1) return std::nullopt;
    if (!ChainStrategy(ctx, light, s, camera, t)) return std::nullopt;
    MltPath x;
    if (!EvaluateStrategy(sm, seed, sample, light, s, camera, t,
                          s == 0 ? infiniteLight : -1, &x))
        return std::nullopt;
    EvaluatePath(ctx.scene, &x);
    if (!(x.luminance > 0)) return std::nullopt;
    return x;
}

double PoolWeight(const StrategyResult& r) {
    const double w = r.weight * double(r.L.Luminance());
    return w > 0 && std::isfinite(w) && r.L.IsFinite() ? w : 0.0;
}

Bootstrap RunBootstrap(const MltContext& ctx, uint64_t seed, uint64_t samples,
                       ThreadPool& pool, const Stop& stop) {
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
        if (stopped || stop()) {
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
    double sum = 0;
    for (const BatchResult& r : results) {  // in sample order, whatever thread ran them
        bs.rays += r.rays;
        bs.bad += r.bad;
        for (size_t j = 0; j < r.pool.size() && r.pool[j] < keep; ++j) {
            bs.pool.push_back(r.pool[j]);
            bs.cdf.push_back(sum += r.weights[j]);
        }
    }
    bs.samples = keep;
    bs.b = keep ? sum / double(keep) : 0;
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
    return ReplayStrategy(ctx, seed, sample, chosen->s, chosen->t, chosen->infiniteLight,
                          rays);
}

}  // namespace mlt
