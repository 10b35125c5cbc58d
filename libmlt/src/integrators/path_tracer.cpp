#include "mlt/integrators/path_tracer.h"

#include "mlt/core/fault.h"
#include "mlt/core/math.h"
#include "mlt/core/roulette.h"
#include "mlt/geometry/ray_caster.h"
#include "mlt/integrators/equiangular.h"
#include "mlt/media/cell_media.h"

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

/// A point or spot light: a position, the 1/r^2 singularity equiangular sampling
/// removes.
bool IsDeltaPosition(const Light& light) {
    return light.IsDelta() && !light.IsInfinite();
}

/// The part of a camera ray inside the media, for MIS between free-flight and
/// equiangular distance sampling of the light scattered towards the camera along it.
struct MediaSegment {
    Ray ray;
    float a = 0, b = 0;  ///< the media's extent along the ray, before the surface
    const CellMedia* cells = nullptr;
};

/// The media's extent along `ray` before tMax; empty outside every medium.
std::optional<MediaSegment> MakeSegment(const Scene& scene, const CellMedia& cells,
                                        const Ray& ray, float tMax) {
    thread_local std::vector<MediaSet::Span> spans;
    scene.Media().CollectSpans(ray, tMax, &spans);
    if (spans.empty()) return std::nullopt;
    return MediaSegment{ray, spans.front().t0, spans.back().t1, &cells};
}

/// The weights' stand-in for the free-flight density at t: avg(sigma_t T) in the cell
/// model of the media (exact for homogeneous media). Any positive function serves, if
/// both strategies' weights use the same one: they then sum to one.
double FreeFlightWeightDensity(const MediaSegment& seg, float t) {
    const RGB T = Exp(seg.cells->OpticalDepth(seg.ray, t) * -1.0f);
    return double((seg.cells->At(seg.ray(t)).sigma_t * T).Average());
}

/// Power-heuristic weight of free-flight sampling at distance t against equiangular
/// sampling towards `light`.
float FreeFlightWeight(const MediaSegment& seg, float t, const Vec3& light) {
    const double pe = EquiangularPdf({seg.ray, seg.a, seg.b, light}, t);
    return PowerHeuristic(1, float(FreeFlightWeightDensity(seg, t)), 1, float(pe));
}

/// Next-event estimation: one light chosen by power, one point or direction on it,
/// MIS-weighted against BSDF or phase sampling unless the light is a delta; at a medium
/// vertex sampled at distance `t` along `seg`, a point or spot light's share is
/// weighted against equiangular sampling (EquiangularDirect). The numbers are those of
/// bounce `depth`.
RGB SampleDirect(const Scene& scene, const ScatterVertex& v, const PixelSampler& sampler,
                 int depth, SampleCounters& counters, const MediaSegment* seg = nullptr,
                 float t = 0) {
    LightSampler::Choice choice = scene.GetLightSampler().Sample(
        sampler.Get1D(SampleDim(depth, SampleUse::LightChoice)));
    Vec2 u = sampler.Get2D(SampleDim(depth, SampleUse::LightPoint));
    float uc = sampler.Get1D(SampleDim(depth, SampleUse::LightSub));
    if (choice.index < 0 || choice.pmf == 0) return RGB(0);
    const Light& light = *scene.Lights()[choice.index];
    std::optional<LightLiSample> ls = light.SampleLi(v.p, u, uc);
    if (!ls || ls->pdf == 0 || ls->L.IsBlack()) return RGB(0);
    RGB f = v.F(scene, ls->wi);
    if (f.IsBlack()) return RGB(0);
    RGB Tr = ShadowTransmittance(scene, v, *ls, sampler.Stream(), counters);
    if (Tr.IsBlack()) return RGB(0);
    float pdfLight = choice.pmf * ls->pdf;
    float w =
        light.IsDelta() ? 1.0f : PowerHeuristic(1, pdfLight, 1, v.Pdf(scene, ls->wi));
    if (seg && IsDeltaPosition(light))
        w = FreeFlightWeight(*seg, t, *light.DeltaPosition());
    return f * Tr * ls->L * (w / pdfLight);
}

/// The light of a point or spot light scattered once towards the camera somewhere on
/// `seg`, at a distance sampled equiangularly towards the light (Kulla and Fajardo
/// 2012), MIS-weighted against the free-flight vertex's next-event estimation: beta
/// times T(0, t) sigma_s f_p Le T(t, light) / (pmf pdf(t)). Other lights: 0. The
/// numbers are those of bounce `depth`.
RGB EquiangularDirect(const Scene& scene, const MediaSegment& seg,
                      const PixelSampler& sampler, int depth, SampleCounters& counters) {
    LightSampler::Choice choice = scene.GetLightSampler().Sample(
        sampler.Get1D(SampleDim(depth, SampleUse::EquiangularChoice)));
    Vec2 u = sampler.Get2D(SampleDim(depth, SampleUse::EquiangularPoint));
    float uc = sampler.Get1D(SampleDim(depth, SampleUse::EquiangularSub)),
          ut = sampler.Get1D(SampleDim(depth, SampleUse::EquiangularDistance));
    Rng& rng = sampler.Stream();
    if (choice.index < 0 || choice.pmf == 0) return RGB(0);
    const Light& light = *scene.Lights()[choice.index];
    const std::optional<Vec3> position = light.DeltaPosition();
    if (!position) return RGB(0);
    const EquiangularSegment es{seg.ray, seg.a, seg.b, *position};
    std::optional<float> t = SampleEquiangular(es, ut);
    if (!t) return RGB(0);
    const Vec3 x = seg.ray(*t);
    const MediumPoint mp = scene.Media().At(x);
    std::optional<LightLiSample> ls = light.SampleLi(x, u, uc);
    if (mp.count == 0 || !ls || ls->L.IsBlack()) return RGB(0);
    const ScatterVertex v{x, Vec3(0), -seg.ray.d, nullptr, &mp};
    const RGB f = v.F(scene, ls->wi);
    if (f.IsBlack()) return RGB(0);
    const RGB T0 = scene.Media().Transmittance(seg.ray, *t, rng);
    if (T0.IsBlack()) return RGB(0);
    const RGB Tr = ShadowTransmittance(scene, v, *ls, rng, counters);
    if (Tr.IsBlack()) return RGB(0);
    const double pdf = EquiangularPdf(es, *t);
    const float w =
        PowerHeuristic(1, float(pdf), 1, float(FreeFlightWeightDensity(seg, *t)));
    return T0 * f * Tr * ls->L * float(w / (double(choice.pmf) * ls->pdf * pdf));
}

/// Russian roulette (core/roulette.h) on beta, the walk's throughput.
bool Roulette(int depth, RGB* beta, const PixelSampler& sampler) {
    const float factor =
        RouletteFactor(depth, *beta, sampler, SampleDim(depth, SampleUse::Roulette));
    *beta *= factor;
    return factor > 0;
}

/// What every sample of a render shares: whether equiangular sampling can pay (media
/// and a point or spot light), and the cell model its MIS weights use.
struct PtSetup {
    explicit PtSetup(const Scene& scene)
        : cells(scene.Media(), scene.Render().marcher.step) {
        for (const auto& l : scene.Lights())
            equiangular = equiangular || (scene.HasMedia() && IsDeltaPosition(*l));
    }
    bool equiangular = false;
    CellMedia cells;
};

/// Radiance arriving at the origin of `ray` (unit direction), one sample.
RGB Li(const Scene& scene, const PtSetup& setup, Ray ray, const PixelSampler& sampler,
       SampleCounters& counters) {
    Rng& rng = sampler.Stream();  // free flights
    const int maxDepth = scene.Render().maxDepth;
    const MediaSet& media = scene.Media();
    const bool equiangular = setup.equiangular;
    const CellMedia& cells = setup.cells;
    RGB L(0), beta(1);
    PrevVertex prev{ray.o, 0, true};
    for (int depth = 0;; ++depth) {
        ++counters.rays;
        std::optional<SurfaceInteraction> si = scene.Intersect(ray);
        Vec3 wo = -ray.d;

        // Propagation: a medium interaction before the surface, or passing through.
        if (scene.HasMedia()) {
            std::optional<MediaSegment> seg;
            if (equiangular && depth < maxDepth) {
                seg = MakeSegment(scene, cells, ray, si ? si->t : kInfinity);
                if (seg)
                    L += beta * EquiangularDirect(scene, *seg, sampler, depth, counters);
            }
            FreeFlight ff = media.SampleFreeFlight(ray, si ? si->t : kInfinity, rng);
            beta *= ff.weight;
            if (beta.IsBlack() || !beta.IsFinite()) break;
            if (ff.scattered) {
                Vec3 p = ray(ff.t);
                L += beta * ff.point.Le;
                if (depth >= maxDepth) break;
                ScatterVertex v{p, Vec3(0), wo, nullptr, &ff.point};
                L += beta * SampleDirect(scene, v, sampler, depth, counters,
                                         seg ? &*seg : nullptr, ff.t);
                float uc = sampler.Get1D(SampleDim(depth, SampleUse::Lobe));
                std::optional<MediumScatter> ms = media.SampleScatter(
                    ff.point, wo, uc,
                    sampler.Get2D(SampleDim(depth, SampleUse::Direction)));
                if (!ms) break;
                beta *= ms->f / ms->pdf;
                prev = PrevVertex{p, ms->pdf, false};
                if (!Roulette(depth, &beta, sampler)) break;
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
            L += beta * SampleDirect(scene, v, sampler, depth, counters);
        }
        float uLobe = sampler.Get1D(SampleDim(depth, SampleUse::Lobe));
        std::optional<BsdfSample> bs = si->bsdf->Sample(
            woLocal, uLobe, sampler.Get2D(SampleDim(depth, SampleUse::Direction)),
            TransportMode::Radiance);
        if (!bs || bs->pdf == 0) break;
        beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
        if (beta.IsBlack() || !beta.IsFinite()) break;
        prev = PrevVertex{si->p, bs->pdf, bs->singular};
        if (!Roulette(depth, &beta, sampler)) break;
        ray = SpawnRay(si->p, si->ng, Normalize(si->frame.ToWorld(bs->wi)));
    }
    return L;
}

}  // namespace

RenderResult PathTracer::Render(const Scene& scene, ThreadPool& pool,
                                const RenderControl& control) {
    const Camera& camera = scene.GetCamera();
    const PtSetup setup(scene);
    PixelLoopOptions options = ImageOptions(scene, control);
    return RenderPixels(
        scene, pool, Stop(control),
        [&](Vec2 p, const PixelSampler& sampler, SampleCounters& counters) {
            return Li(scene, setup, camera.GenerateRay(p), sampler, counters);
        },
        options);
}

}  // namespace mlt
