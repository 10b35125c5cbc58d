#include "mlt/integrators/path_tracer.h"

#include "mlt/core/fault.h"
#include "mlt/core/math.h"
#include "mlt/geometry/ray_caster.h"

namespace mlt {
namespace {

/// How the previous vertex chose the current direction, for MIS on emitters hit.
struct PrevVertex {
    Vec3 p;
    float pdf = 0;         // solid-angle density of the BSDF or phase sample
    bool singular = true;  // camera ray or a delta lobe: no light sampling competed
};

/// A scattering vertex for next-event estimation: on a surface (si) or in a medium (mp).
struct ScatterVertex {
    Vec3 p, ng;  // ng is zero in a medium
    Vec3 wo;     // world, unit, towards the previous vertex
    const SurfaceInteraction* si = nullptr;
    const MediumPoint* mp = nullptr;

    RGB F(const Scene& scene, const Vec3& wi) const {
        if (mp) return scene.Media().ScatterEval(*mp, wo, wi);
        Vec3 wiLocal = si->frame.ToLocal(wi);
        return si->bsdf->Eval(si->frame.ToLocal(wo), wiLocal, TransportMode::Radiance) *
               std::abs(wiLocal.z);
    }
    float Pdf(const Scene& scene, const Vec3& wi) const {
        if (mp) return scene.Media().ScatterPdf(*mp, wo, wi);
        return si->bsdf->Pdf(si->frame.ToLocal(wo), si->frame.ToLocal(wi),
                             TransportMode::Radiance);
    }
};

/// Emission reached by a sampled direction, MIS-weighted against light sampling.
RGB WeightedEmission(const Scene& scene, const RGB& Le, int lightIndex,
                     const PrevVertex& prev, const Vec3& wi, const Vec3& pLight,
                     const Vec3& nLight) {
    if (Le.IsBlack()) return RGB(0);
    if (prev.singular) return Le;
    const Light& light = *scene.Lights()[lightIndex];
    float pdfLight =
        scene.GetLightSampler().Pmf(lightIndex) * light.PdfLi(prev.p, wi, pLight, nLight);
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

/// Visibility times transmittance from the vertex to the light sample.
RGB ShadowTransmittance(const Scene& scene, const ScatterVertex& v,
                        const LightLiSample& ls, Rng& rng, SampleCounters& counters) {
    ++counters.rays;
    bool infinite = std::isinf(ls.distance);
    bool visible = infinite ? !scene.Occluded(SpawnRay(v.p, v.ng, ls.wi))
                            : scene.Unoccluded(v.p, v.ng, ls.pLight, ls.nLight);
    if (!visible) return RGB(0);
    if (!scene.HasMedia() || FaultActive(Fault::PtTransmittance)) return RGB(1);
    return scene.Media().Transmittance(Ray(v.p, ls.wi), ls.distance, rng);
}

/// Next-event estimation: one light chosen by power, one point or direction on it,
/// MIS-weighted against BSDF or phase sampling unless the light is a delta.
RGB SampleDirect(const Scene& scene, const ScatterVertex& v, Rng& rng,
                 SampleCounters& counters) {
    LightSampler::Choice choice = scene.GetLightSampler().Sample(rng.Uniform());
    Vec2 u = rng.Uniform2();
    float uc = rng.Uniform();
    if (choice.index < 0 || choice.pmf == 0) return RGB(0);
    const Light& light = *scene.Lights()[choice.index];
    std::optional<LightLiSample> ls = light.SampleLi(v.p, u, uc);
    if (!ls || ls->pdf == 0 || ls->L.IsBlack()) return RGB(0);
    RGB f = v.F(scene, ls->wi);
    if (f.IsBlack()) return RGB(0);
    RGB Tr = ShadowTransmittance(scene, v, *ls, rng, counters);
    if (Tr.IsBlack()) return RGB(0);
    float pdfLight = choice.pmf * ls->pdf;
    float w =
        light.IsDelta() ? 1.0f : PowerHeuristic(1, pdfLight, 1, v.Pdf(scene, ls->wi));
    return f * Tr * ls->L * (w / pdfLight);
}

/// Russian roulette after three scattering events, on the throughput's largest channel.
/// A path that still carries full throughput (albedo-1 media, white walls) is never
/// killed: a fixed minimum kill rate would weight the survivors of long random walks
/// in dense media by 1/0.95^n.
bool SurvivesRoulette(int depth, RGB* beta, Rng& rng) {
    if (depth < 3) return true;
    float q = std::max(0.0f, 1 - beta->MaxComponent());
    if (q == 0) return true;
    if (rng.Uniform() < q) return false;
    *beta *= 1 / (1 - q);
    return true;
}

}  // namespace

RGB PathTracer::Li(const Scene& scene, Ray ray, Rng& rng, SampleCounters& counters) {
    const int maxDepth = scene.Render().maxDepth;
    const MediaSet& media = scene.Media();
    RGB L(0), beta(1);
    PrevVertex prev{ray.o, 0, true};
    for (int depth = 0;; ++depth) {
        ++counters.rays;
        std::optional<SurfaceInteraction> si = scene.Intersect(ray);
        Vec3 wo = -ray.d;

        // Propagation: a medium interaction before the surface, or passing through.
        if (scene.HasMedia()) {
            FreeFlight ff = media.SampleFreeFlight(ray, si ? si->t : kInfinity, rng);
            beta *= ff.weight;
            if (beta.IsBlack() || !beta.IsFinite()) break;
            if (ff.scattered) {
                Vec3 p = ray(ff.t);
                L += beta * ff.point.Le;
                if (depth >= maxDepth) break;
                ScatterVertex v{p, Vec3(0), wo, nullptr, &ff.point};
                L += beta * SampleDirect(scene, v, rng, counters);
                float uc = rng.Uniform();
                std::optional<MediumScatter> ms =
                    media.SampleScatter(ff.point, wo, uc, rng.Uniform2());
                if (!ms) break;
                beta *= ms->f / ms->pdf;
                prev = PrevVertex{p, ms->pdf, false};
                if (!SurvivesRoulette(depth, &beta, rng)) break;
                ray = Ray(p, ms->wi);
                continue;
            }
        }
        if (!si) {
            L += beta * EscapedRadiance(scene, ray, prev);
            break;
        }
        if (si->light)
            L += beta * WeightedEmission(scene, si->light->L(si->ng, wo), si->lightIndex,
                                         prev, ray.d, si->p, si->ng);
        if (depth >= maxDepth) break;

        Vec3 woLocal = si->frame.ToLocal(wo);
        if (!si->bsdf->IsSingular()) {
            ScatterVertex v{si->p, si->ng, wo, &*si, nullptr};
            L += beta * SampleDirect(scene, v, rng, counters);
        }
        float uLobe = rng.Uniform();
        std::optional<BsdfSample> bs =
            si->bsdf->Sample(woLocal, uLobe, rng.Uniform2(), TransportMode::Radiance);
        if (!bs || bs->pdf == 0) break;
        beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
        if (beta.IsBlack() || !beta.IsFinite()) break;
        prev = PrevVertex{si->p, bs->pdf, bs->singular};
        if (!SurvivesRoulette(depth, &beta, rng)) break;
        ray = SpawnRay(si->p, si->ng, Normalize(si->frame.ToWorld(bs->wi)));
    }
    return L;
}

RenderResult PathTracer::Render(const Scene& scene, ThreadPool& pool,
                                const RenderControl& control) {
    const Camera& camera = scene.GetCamera();
    PixelLoopOptions options;
    options.progress = control.progress;
    return RenderPixels(
        scene, pool, Stop(control),
        [&](Vec2 p, Rng& rng, SampleCounters& counters) {
            return Li(scene, camera.GenerateRay(p), rng, counters);
        },
        options);
}

}  // namespace mlt
