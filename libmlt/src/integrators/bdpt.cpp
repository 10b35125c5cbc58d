#include "mlt/integrators/bdpt.h"

#include <algorithm>
#include <vector>

#include "mlt/path/connect.h"

namespace mlt {
namespace {

/// Adds a weighted contribution to the pixel sum or, for t = 1, to the splats.
void Deposit(const Contribution& c, RGB* L, SampleCounters& counters) {
    RGB v = c.L * float(c.weight);
    if (v.IsBlack()) return;
    if (!c.splat) {
        *L += v;
        return;
    }
    if (!v.IsFinite() || v.HasNegative()) {
        ++counters.bad;
        return;
    }
    counters.splats.push_back({c.pRaster, v});
}

/// Every strategy (s, t) of one pair of subpaths with at most maxDepth scattering
/// events, and the equiangular techniques on the rays that leave singular vertices.
RGB AllStrategies(const WalkContext& ctx, const std::vector<Vertex>& light,
                  const std::vector<Vertex>& camera, SampleCounters& counters) {
    const int maxDepth = ctx.scene.Render().maxDepth;
    RGB L(0);
    for (int t = 1; t <= int(camera.size()); ++t) {
        for (int s = 0; s <= int(light.size()); ++s) {
            int depth = s + t - 2;
            if (depth < 0 || depth > maxDepth) continue;
            if (s == 0 && camera[size_t(t - 1)].infinite) {
                for (int i : ctx.scene.InfiniteLights())
                    if (auto c = Connect(ctx, light, 0, camera, t, i))
                        Deposit(*c, &L, counters);
                continue;
            }
            if (auto c = Connect(ctx, light, s, camera, t)) Deposit(*c, &L, counters);
        }
    }
    if (ctx.cameraRays)
        for (const WalkRay& ray : *ctx.cameraRays)
            if (ray.equiangular && ray.from + 1 <= maxDepth)
                if (auto c = ConnectEquiangular(ctx, camera, ray))
                    Deposit(*c, &L, counters);
    if (ctx.lightRays)
        for (const WalkRay& ray : *ctx.lightRays)
            for (int t = 1; ray.equiangular && t <= int(camera.size()); ++t)
                if (ray.from + t <= maxDepth)
                    if (auto c = ConnectEquiangularLight(ctx, light, ray, camera, t))
                        Deposit(*c, &L, counters);
    return L;
}

}  // namespace

RGB Bdpt::SamplePixel(const Scene& scene, const Propagation& media, Vec2 p,
                      const PixelSampler& sampler, SampleCounters& counters,
                      const EquiangularTargets* equiangular) {
    thread_local std::vector<Vertex> camera, light;
    thread_local std::vector<WalkRay> rays, lightRays;
    const int maxDepth = scene.Render().maxDepth;
    WalkContext ctx{scene, media, sampler, counters.rays};
    const bool eq = equiangular && equiangular->Any();
    CameraSubpath(ctx, p, maxDepth + 2, &camera, eq ? &rays : nullptr);
    if (eq) {
        ctx.equiangular = equiangular;
        ctx.cameraRays = &rays;
        ctx.lightRays = &lightRays;
    }
    LightSubpath(ctx, maxDepth + 1, &light, eq ? &lightRays : nullptr);
    RGB L(0);
    // Emission of media where the camera subpath scattered: no other strategy has it.
    for (size_t j = 1; j < camera.size(); ++j)
        if (camera[j].type == VertexType::Medium) L += camera[j].beta * camera[j].mp.Le;
    return L + AllStrategies(ctx, light, camera, counters);
}

RenderResult Bdpt::Render(const Scene& scene, ThreadPool& pool,
                          const RenderControl& control) {
    const MarcherPropagation media(scene.Media());
    std::optional<EquiangularTargets> targets;
    if (equiangular_) targets.emplace(scene);
    PixelLoopOptions options = ImageOptions(scene, control);
    options.tilesPerBatch = std::max(16, 4 * pool.Threads());
    return RenderPixels(
        scene, pool, Stop(control),
        [&](Vec2 p, const PixelSampler& sampler, SampleCounters& counters) {
            return SamplePixel(scene, media, p, sampler, counters,
                               targets ? &*targets : nullptr);
        },
        options);
}

}  // namespace mlt
