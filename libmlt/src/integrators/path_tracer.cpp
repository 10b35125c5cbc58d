#include "mlt/integrators/path_tracer.h"

#include "mlt/core/fault.h"
#include "mlt/core/math.h"
#include "mlt/core/roulette.h"
#include "mlt/geometry/ray_caster.h"
#include "mlt/path/media_segment.h"

namespace mlt {
namespace {

/// Where a free-flight vertex lies on its segment, for the equiangular strategy's
/// share of the light reached from it.
struct SegmentPoint {
    SegmentPoint(const MediaSegment& seg, float t) : seg(seg), t(t) {}
    MediaSegment seg;
    float t;
    /// seg.FreeFlightDensity(t), found once for the vertex's light sample and
    /// its phase sample.
    double FreeFlight() const;

private:
    mutable std::optional<double> freeFlight_;
};

/// How the previous vertex chose the current direction, for MIS on emitters hit.
struct PrevVertex {
    Vec3 p;
    float pdf = 0;         // solid-angle density of the BSDF or phase sample
    bool singular = true;  // camera ray or a delta lobe: no light sampling competed
    std::optional<SegmentPoint> onSegment = std::nullopt;  // a medium vertex, with eq
};

/// The light sampler's choice, a point y on the light and a medium vertex x at
/// distance t of a segment can come from three strategies: free flight to x, then the
/// light sampled at y; free flight, then the phase function towards y; y sampled, then
/// t equiangularly towards y (Kulla and Fajardo 2012, sec. 4.2 for area lights).
/// Over the common factor (the choice's pmf times y's area density) their densities
/// are pf, pf ph / pL and pe, with pf the free-flight density at t, ph the phase
/// density and pL the light's solid-angle density (both at x towards y) and pe the
/// equiangular density of t given y. Power heuristic, all three times pL:
struct StrategyDensities {
    double lightSampled = 0, phaseSampled = 0, equiangular = 0;

    /// Without the equiangular strategy (pe = 0) pf is a common factor, left out: it
    /// may have underflowed to 0 in a dense medium.
    StrategyDensities(double pf, double ph, double pL, double pe)
        : lightSampled((pe > 0 ? pf : 1) * pL),
          phaseSampled((pe > 0 ? pf : 1) * ph),
          equiangular(pe * pL) {}
    float Weight(double q) const {
        const double sum = Sqr(lightSampled) + Sqr(phaseSampled) + Sqr(equiangular);
        return sum > 0 ? float(Sqr(q) / sum) : 0.0f;
    }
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

double SegmentPoint::FreeFlight() const {
    if (!freeFlight_) freeFlight_ = seg.FreeFlightDensity(t);
    return *freeFlight_;
}

/// Emission reached by a sampled direction, MIS-weighted against light sampling (and,
/// from a medium vertex, against equiangular sampling towards pLight).
RGB WeightedEmission(const Scene& scene, const RGB& Le, int lightIndex,
                     const PrevVertex& prev, const Vec3& wi, const Vec3& pLight,
                     const Vec3& nLight) {
    if (Le.IsBlack()) return RGB(0);
    if (prev.singular) return Le;
    const Light& light = *scene.Lights()[lightIndex];
    float pdfLight =
        scene.GetLightSampler().Pmf(lightIndex) * light.PdfLi(prev.p, wi, pLight, nLight);
    const SegmentPoint* sp = prev.onSegment ? &*prev.onSegment : nullptr;
    const std::optional<Equiangular> es =
        sp ? sp->seg.Towards(lightIndex, pLight) : std::nullopt;
    if (!es) return Le * PowerHeuristic(1, prev.pdf, 1, pdfLight);
    const StrategyDensities q(sp->FreeFlight(), prev.pdf, pdfLight, es->Pdf(sp->t));
    return Le * q.Weight(q.phaseSampled);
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
/// MIS-weighted against BSDF or phase sampling unless the light is a delta, and at a
/// medium vertex on a segment `sp` against equiangular sampling towards the same light
/// point (EquiangularDirect). The numbers are those of bounce `depth`.
RGB SampleDirect(const Scene& scene, const ScatterVertex& v, const PixelSampler& sampler,
                 int depth, SampleCounters& counters, const SegmentPoint* sp = nullptr) {
    LightSampler::Choice choice =
        scene.GetLightSampler().Sample(sampler, SampleDim(depth, SampleUse::LightChoice));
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
    const float pdfLight = choice.pmf * ls->pdf;
    const float pdfScatter = light.IsDelta() ? 0.0f : v.Pdf(scene, ls->wi);
    float w = light.IsDelta() ? 1.0f : PowerHeuristic(1, pdfLight, 1, pdfScatter);
    const std::optional<Equiangular> es =
        sp ? sp->seg.Towards(choice.index, ls->pLight) : std::nullopt;
    if (es) {
        const StrategyDensities q(sp->FreeFlight(), pdfScatter, pdfLight, es->Pdf(sp->t));
        w = q.Weight(q.lightSampled);
    }
    return f * Tr * ls->L * (w / pdfLight);
}

/// The light scattered once towards the camera somewhere on `seg`: a light and a
/// point y on it sampled as SampleDirect does, then a distance sampled equiangularly
/// towards y (Kulla and Fajardo 2012), MIS-weighted against the free-flight vertex's
/// next-event estimation and phase sampling: beta times T(0, t) sigma_s f_p Le G
/// T(t, y) / (pmf p_A(y) pdf(t)). Lights that are not targets: 0. The numbers are those
/// of bounce `depth`.
RGB EquiangularDirect(const Scene& scene, const EquiangularTargets& targets,
                      const MediaSegment& seg, const PixelSampler& sampler, int depth,
                      SampleCounters& counters) {
    LightSampler::Choice choice = scene.GetLightSampler().Sample(
        sampler, SampleDim(depth, SampleUse::EquiangularChoice));
    Vec2 u = sampler.Get2D(SampleDim(depth, SampleUse::EquiangularPoint));
    float uc = sampler.Get1D(SampleDim(depth, SampleUse::EquiangularSub)),
          ut = sampler.Get1D(SampleDim(depth, SampleUse::EquiangularDistance));
    Rng& rng = sampler.Stream();
    if (choice.index < 0 || choice.pmf == 0 || !targets.IsTarget(choice.index))
        return RGB(0);
    const Light& light = *scene.Lights()[choice.index];
    const std::optional<Vec3> y = light.SamplePoint(u, uc);
    if (!y) return RGB(0);
    const std::optional<Equiangular> es = seg.Towards(choice.index, *y);
    if (!es) return RGB(0);
    std::optional<float> t = es->Sample(ut);
    if (!t) return RGB(0);
    const Vec3 x = seg.GetRay()(*t);
    const MediumPoint mp = scene.Media().At(x);
    std::optional<LightLiSample> ls = light.SampleLi(x, u, uc);  // reaches y
    if (mp.count == 0 || !ls || ls->pdf == 0 || ls->L.IsBlack()) return RGB(0);
    const ScatterVertex v{x, Vec3(0), -seg.GetRay().d, nullptr, &mp};
    const RGB f = v.F(scene, ls->wi);
    if (f.IsBlack()) return RGB(0);
    const RGB T0 = scene.Media().Transmittance(seg.GetRay(), *t, rng);
    if (T0.IsBlack()) return RGB(0);
    const RGB Tr = ShadowTransmittance(scene, v, *ls, rng, counters);
    if (Tr.IsBlack()) return RGB(0);
    const double pdf = es->Pdf(*t);
    const double pdfLight = double(choice.pmf) * ls->pdf;
    const StrategyDensities q(seg.FreeFlightDensity(*t),
                              light.IsDelta() ? 0.0 : v.Pdf(scene, ls->wi), pdfLight,
                              pdf);
    return T0 * f * Tr * ls->L * float(q.Weight(q.equiangular) / (pdfLight * pdf));
}

/// Russian roulette (core/roulette.h) on beta, the walk's throughput.
bool Roulette(int depth, RGB* beta, const PixelSampler& sampler) {
    const float factor =
        RouletteFactor(depth, *beta, sampler, SampleDim(depth, SampleUse::Roulette));
    *beta *= factor;
    return factor > 0;
}

/// Radiance arriving at the origin of `ray` (unit direction), one sample.
RGB Li(const Scene& scene, const EquiangularTargets& targets, Ray ray,
       const PixelSampler& sampler, SampleCounters& counters) {
    Rng& rng = sampler.Stream();  // free flights
    const int maxDepth = scene.Render().maxDepth;
    const MediaSet& media = scene.Media();
    const bool equiangular = targets.Any();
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
                seg.emplace(scene, targets, ray, si ? si->t : kInfinity);
                L += beta *
                     EquiangularDirect(scene, targets, *seg, sampler, depth, counters);
            }
            FreeFlight ff = media.SampleFreeFlight(ray, si ? si->t : kInfinity, rng);
            beta *= ff.weight;
            if (beta.IsBlack() || !beta.IsFinite()) break;
            if (ff.scattered) {
                Vec3 p = ray(ff.t);
                L += beta * ff.point.Le;
                if (depth >= maxDepth) break;
                ScatterVertex v{p, Vec3(0), wo, nullptr, &ff.point};
                std::optional<SegmentPoint> sp;
                if (seg) sp.emplace(*seg, ff.t);
                L += beta * SampleDirect(scene, v, sampler, depth, counters,
                                         sp ? &*sp : nullptr);
                float uc = sampler.Get1D(SampleDim(depth, SampleUse::Lobe));
                std::optional<MediumScatter> ms = media.SampleScatter(
                    ff.point, wo, uc,
                    sampler.Get2D(SampleDim(depth, SampleUse::Direction)));
                if (!ms) break;
                beta *= ms->f / ms->pdf;
                prev = PrevVertex{p, ms->pdf, false, sp};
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
        const float uLobe = si->bsdf->ChoosesLobe()
                                ? sampler.Get1D(SampleDim(depth, SampleUse::Lobe))
                                : 0.5f;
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
    const EquiangularTargets targets(scene);
    PixelLoopOptions options = ImageOptions(scene, control);
    return RenderPixels(
        scene, pool, Stop(control),
        [&](Vec2 p, const PixelSampler& sampler, SampleCounters& counters) {
            return Li(scene, targets, camera.GenerateRay(p), sampler, counters);
        },
        options);
}

}  // namespace mlt
