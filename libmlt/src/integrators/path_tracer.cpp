#include "mlt/integrators/path_tracer.h"

#include "mlt/core/math.h"
#include "mlt/geometry/ray_caster.h"

namespace mlt {
namespace {

/// How the previous vertex chose the current direction, for MIS on emitters hit.
struct PrevVertex {
    Vec3 p;
    float pdf = 0;       // solid-angle density of the BSDF sample
    bool singular = true; // camera ray or a delta lobe: no light sampling competed
};

float LightPdf(const Scene& scene, int lightIndex, const PrevVertex& prev, const Vec3& wi,
               const Vec3& pLight, const Vec3& nLight) {
    const Light& light = *scene.Lights()[lightIndex];
    return scene.GetLightSampler().Pmf(lightIndex) * light.PdfLi(prev.p, wi, pLight, nLight);
}

/// Emission reached by a BSDF-sampled ray, MIS-weighted against light sampling.
RGB WeightedEmission(const Scene& scene, const RGB& Le, int lightIndex, const PrevVertex& prev,
                     const Vec3& wi, const Vec3& pLight, const Vec3& nLight) {
    if (Le.IsBlack()) return RGB(0);
    if (prev.singular) return Le;
    float pdfLight = LightPdf(scene, lightIndex, prev, wi, pLight, nLight);
    return Le * PowerHeuristic(1, prev.pdf, 1, pdfLight);
}

RGB EscapedRadiance(const Scene& scene, const Ray& ray, const PrevVertex& prev) {
    RGB L(0);
    for (int i : scene.InfiniteLights()) {
        RGB Le = scene.Lights()[i]->Le(ray.d);
        L += WeightedEmission(scene, Le, i, prev, ray.d, Vec3(0), Vec3(0));
    }
    return L;
}

/// Next-event estimation: one light chosen by power, one point or direction on it,
/// MIS-weighted against BSDF sampling unless the light is a delta.
RGB SampleDirect(const Scene& scene, const SurfaceInteraction& si, const Vec3& woLocal,
                 Rng& rng, SampleCounters& counters) {
    LightSampler::Choice choice = scene.GetLightSampler().Sample(rng.Uniform());
    Vec2 u = rng.Uniform2();
    float uc = rng.Uniform();
    if (choice.index < 0 || choice.pmf == 0) return RGB(0);
    const Light& light = *scene.Lights()[choice.index];
    std::optional<LightLiSample> ls = light.SampleLi(si.p, u, uc);
    if (!ls || ls->pdf == 0 || ls->L.IsBlack()) return RGB(0);
    Vec3 wiLocal = si.frame.ToLocal(ls->wi);
    RGB f = si.bsdf->Eval(woLocal, wiLocal, TransportMode::Radiance) * std::abs(wiLocal.z);
    if (f.IsBlack()) return RGB(0);
    ++counters.rays;
    bool visible = std::isinf(ls->distance)
                       ? !scene.Occluded(SpawnRay(si.p, si.ng, ls->wi))
                       : scene.Unoccluded(si.p, si.ng, ls->pLight, ls->nLight);
    if (!visible) return RGB(0);
    float pdfLight = choice.pmf * ls->pdf;
    float w = light.IsDelta()
                  ? 1.0f
                  : PowerHeuristic(1, pdfLight, 1,
                                   si.bsdf->Pdf(woLocal, wiLocal, TransportMode::Radiance));
    return f * ls->L * (w / pdfLight);
}

}  // namespace

RGB PathTracer::Li(const Scene& scene, Ray ray, Rng& rng, SampleCounters& counters) {
    const int maxDepth = scene.Render().maxDepth;
    RGB L(0), beta(1);
    PrevVertex prev{ray.o, 0, true};
    for (int depth = 0;; ++depth) {
        ++counters.rays;
        std::optional<SurfaceInteraction> si = scene.Intersect(ray);
        if (!si) {
            L += beta * EscapedRadiance(scene, ray, prev);
            break;
        }
        Vec3 wo = -ray.d;
        if (si->light)
            L += beta * WeightedEmission(scene, si->light->L(si->ng, wo), si->lightIndex, prev,
                                         ray.d, si->p, si->ng);
        if (depth >= maxDepth) break;

        Vec3 woLocal = si->frame.ToLocal(wo);
        if (!si->bsdf->IsSingular()) L += beta * SampleDirect(scene, *si, woLocal, rng, counters);

        float uLobe = rng.Uniform();
        std::optional<BsdfSample> bs =
            si->bsdf->Sample(woLocal, uLobe, rng.Uniform2(), TransportMode::Radiance);
        if (!bs || bs->pdf == 0) break;
        beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
        if (beta.IsBlack() || !beta.IsFinite()) break;
        prev = PrevVertex{si->p, bs->pdf, bs->singular};

        // Russian roulette after three bounces, on the throughput's largest channel.
        if (depth >= 3) {
            float q = std::max(0.05f, 1 - beta.MaxComponent());
            if (rng.Uniform() < q) break;
            beta *= 1 / (1 - q);
        }
        ray = SpawnRay(si->p, si->ng, si->frame.ToWorld(bs->wi));
        ray.d = Normalize(ray.d);
    }
    return L;
}

RenderResult PathTracer::Render(const Scene& scene, ThreadPool& pool,
                                const RenderControl& control) {
    const Camera& camera = scene.GetCamera();
    return RenderPixels(scene, pool, control,
                        [&](int x, int y, Rng& rng, SampleCounters& counters) {
                            Vec2 jitter = rng.Uniform2();
                            Ray ray = camera.GenerateRay(Vec2(x + jitter.x, y + jitter.y));
                            return Li(scene, ray, rng, counters);
                        });
}

}  // namespace mlt
