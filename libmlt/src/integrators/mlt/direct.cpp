#include "mlt/integrators/mlt/direct.h"

#include <algorithm>
#include <cmath>

#include "mlt/geometry/ray_caster.h"
#include "mlt/integrators/pixel_loop.h"

namespace mlt {
namespace {

constexpr uint64_t kDirectTag = 0x6d6c742d64697263ULL;  // "mlt-dirc"

/// The light of the emitter (or the infinite lights) the camera ray through p sees.
RGB DirectSample(const MltContext& ctx, Vec2 p, uint64_t& rays) {
    const Ray ray = ctx.scene.GetCamera().GenerateRay(p);
    ++rays;
    std::optional<SurfaceInteraction> si = ctx.scene.Intersect(ray);
    if (!si) {
        RGB Le(0);
        for (int i : ctx.scene.InfiniteLights())
            Le += ctx.scene.Lights()[size_t(i)]->Le(ray.d);
        if (Le.IsBlack()) return Le;
        return Le * ctx.media.TransmittanceToInfinity(ray.o, ray.d);
    }
    if (!si->light) return RGB(0);
    return si->light->L(si->ng, -ray.d) * ctx.media.Transmittance(ray.o, si->p);
}

}  // namespace

int DirectSpp(const Scene& scene) {
    const int spp = std::clamp(int(scene.Render().mutationsPerPixel / 8), 16, 256);
    const int strata = int(std::ceil(std::sqrt(double(spp))));
    return strata * strata;
}

RenderResult RenderDirect(const MltContext& ctx, uint64_t seed, int spp, ThreadPool& pool,
                          const Stop& stop) {
    PixelLoopOptions options;
    options.spp = spp;
    options.seed = HashSeed(seed, kDirectTag);
    options.stratify = true;
    options.probeCells = true;  // a function of the raster point alone
    options.minSpp = 2;         // every pixel an estimate with a variance
    return RenderPixels(
        ctx.scene, pool, stop,
        [&](Vec2 p, const PixelSampler&, SampleCounters& counters) {
            return DirectSample(ctx, p, counters.rays);
        },
        options);
}

}  // namespace mlt
