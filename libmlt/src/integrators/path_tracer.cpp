#include "mlt/integrators/path_tracer.h"

#include "mlt/core/fault.h"
#include "mlt/core/math.h"
#include "mlt/core/roulette.h"
#include "mlt/geometry/ray_caster.h"
#include "mlt/integrators/equiangular.h"
#include "mlt/media/cell_media.h"

namespace mlt {
namespace {

/// The majorants' optical depth at which an equiangular segment ends: beyond it the
/// transmittance from the segment's start is below e^-4 = 1.8%, and free flights
/// sample the rest well. In a dense cloud this keeps the segment to the cloud's skin,
/// which subtends a small angle at a light outside it (no equiangular sample, no
/// extra shadow ray); thin fog is never cut.
constexpr float kEquiangularDepth = 4;

/// A camera-path ray through the media, for MIS between free-flight and equiangular
/// distance sampling of the light scattered along it. Its segment [a, b] (the media's
/// extent before the surface, up to kEquiangularDepth) takes a DDA over the media's
/// spans, found only when a strategy needs it; the ray's overlap [a0, b0] with the
/// media's bounds holds it and costs a slab test.
class MediaSegment {
public:
    MediaSegment(const MediaSet& media, const CellMedia& cells, const AABB& bounds,
                 const Ray& ray, float tMax)
        : ray(ray), cells(&cells), media_(&media), tMax_(tMax) {
        Ray clipped = ray;
        clipped.tMax = tMax;
        inBounds_ = bounds.Intersect(clipped, &a0_, &b0_);
    }
    /// The segment's extent; empty when the ray meets no medium.
    const std::optional<std::pair<float, float>>& Extent() const {
        if (!found_) {
            found_ = true;
            if (inBounds_) extent_ = FindExtent();
        }
        return extent_;
    }
    /// An interval that holds the segment (empty: none).
    bool Bound(float* a, float* b) const {
        *a = a0_;
        *b = b0_;
        return inBounds_;
    }

    Ray ray;
    const CellMedia* cells;
    /// The equiangular strategy last found on the segment (EquiangularTowards), by
    /// light and point: a delta light's next-event estimate at the free-flight vertex
    /// asks again for the one EquiangularDirect found.
    struct Towards {
        int light = -1;
        Vec3 y;
        std::optional<Equiangular> strategy;
    };
    mutable Towards towards;

private:
    std::optional<std::pair<float, float>> FindExtent() const {
        thread_local std::vector<MediaSet::Span> spans;
        media_->CollectSpans(ray, tMax_, &spans);
        if (spans.empty()) return std::nullopt;
        float depth = 0, b = spans.back().t1;
        for (const MediaSet::Span& sp : spans) {
            const float d = sp.majorant > 0 ? sp.majorant * (sp.t1 - sp.t0) : 0.0f;
            if (depth + d >= kEquiangularDepth) {
                b = sp.t0 + (kEquiangularDepth - depth) / sp.majorant;
                break;
            }
            depth += d;
        }
        return std::make_pair(spans.front().t0, b);
    }

    const MediaSet* media_;
    float tMax_;
    float a0_ = 0, b0_ = 0;
    bool inBounds_ = false;
    mutable bool found_ = false;
    mutable std::optional<std::pair<float, float>> extent_;
};

/// Where a free-flight vertex lies on its segment, for the equiangular strategy's
/// share of the light reached from it.
struct SegmentPoint {
    SegmentPoint(const MediaSegment& seg, float t) : seg(seg), t(t) {}
    MediaSegment seg;
    float t;
    /// FreeFlightWeightDensity(seg, t), found once for the vertex's light sample and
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

/// A light that equiangular sampling aims at, in a scene with media: a point or spot
/// light, or an area light whose bounds' half-diagonal is at most a quarter of the
/// scene's. Towards a large light (a ceiling panel, a furnace's walls) the 1/r^2 of a
/// sampled point y varies little along a segment for most y, and a third strategy only
/// adds noise to what light and phase sampling do well (measured: a furnace's standard
/// error up to 17 x).
bool IsEquiangularTarget(const Scene& scene, const Light& light) {
    if (!scene.HasMedia() || light.IsInfinite()) return false;
    const AABB world = scene.Bounds(), own = light.Bounds();
    if (world.IsEmpty() || own.IsEmpty()) return !own.IsEmpty();
    return Length(own.Extent()) <= 0.25f * Length(world.Extent());
}

/// What every sample of a render shares: the lights equiangular sampling aims at, and
/// the cell model its MIS weights use.
struct PtSetup {
    explicit PtSetup(const Scene& scene)
        : cells(scene.Media(), scene.Render().marcher.step) {
        for (const auto& l : scene.Lights()) {
            lights.push_back(l.get());
            targets.push_back(IsEquiangularTarget(scene, *l));
            equiangular = equiangular || targets.back();
        }
        for (const MediumPtr& m : scene.Media().Media()) mediaBounds.Expand(m->Bounds());
    }
    bool IsTarget(int lightIndex) const { return targets[size_t(lightIndex)] != 0; }

    std::vector<const Light*> lights;
    std::vector<char> targets;  ///< per light
    bool equiangular = false;   ///< any target
    CellMedia cells;
    AABB mediaBounds;  ///< of every medium
};

/// The weights' stand-in for the free-flight density at t: avg(sigma_t T) in the cell
/// model of the media (exact for homogeneous media). Any positive function serves, if
/// all strategies' weights use the same one: they then sum to one.
double FreeFlightWeightDensity(const MediaSegment& seg, float t) {
    const RGB T = Exp(seg.cells->OpticalDepth(seg.ray, t) * -1.0f);
    return double((seg.cells->At(seg.ray(t)).sigma_t * T).Average());
}

double SegmentPoint::FreeFlight() const {
    if (!freeFlight_) freeFlight_ = FreeFlightWeightDensity(seg, t);
    return *freeFlight_;
}

/// The tangent of the smallest angle, pi / 4, a segment must subtend at a light point
/// for equiangular sampling towards it (EquiangularSpanAtLeast): below it free flight
/// does as well, without the extra shadow ray (measured on fog-room at 64 spp: spans of
/// 0, pi/8, pi/4 and pi/3 give relative errors of 0.075 to 0.085, against 0.147 without
/// equiangular sampling; the larger spans cost less time). A strategy may be switched off
/// anywhere, if its weights and those of its competitors agree on where: they all test
/// the span of the same (segment, light point).
constexpr double kTanMinEquiangularSpan = 1;

/// The equiangular strategy towards the point y of light `lightIndex` on `seg`, or
/// nothing where it does not sample (not a target, too small a span, nothing of the
/// segment lit). The span of the bound is tested first: it is at least the segment's,
/// and needs no DDA. Then the segment is cut to the part the light can light (a spot's
/// cone: Light::LitInterval; Kulla and Fajardo 2012, sec. 4.1): free flight seldom
/// lands in the short chord of a narrow cone near its apex, where the light is
/// brightest. (The span is the whole segment's: a chord of a cone of half-angle alpha
/// subtends at most about 2 alpha, which would switch narrow spots off.)
std::optional<Equiangular> FindEquiangular(const PtSetup& setup, const MediaSegment& seg,
                                           int lightIndex, const Vec3& y) {
    float a0, b0;
    if (!setup.IsTarget(lightIndex) || !seg.Bound(&a0, &b0) ||
        !EquiangularSpanAtLeast({seg.ray, a0, b0, y}, kTanMinEquiangularSpan))
        return std::nullopt;
    const std::optional<std::pair<float, float>>& extent = seg.Extent();
    if (!extent) return std::nullopt;
    EquiangularSegment es{seg.ray, extent->first, extent->second, y};
    if (!EquiangularSpanAtLeast(es, kTanMinEquiangularSpan) ||
        !setup.lights[size_t(lightIndex)]->LitInterval(seg.ray, &es.a, &es.b))
        return std::nullopt;
    return Equiangular::For(es);
}

/// FindEquiangular, remembered on the segment for the last (light, point).
std::optional<Equiangular> EquiangularTowards(const PtSetup& setup,
                                              const MediaSegment& seg, int lightIndex,
                                              const Vec3& y) {
    MediaSegment::Towards& last = seg.towards;
    if (last.light != lightIndex || !(last.y == y))
        last = {lightIndex, y, FindEquiangular(setup, seg, lightIndex, y)};
    return last.strategy;
}

/// Emission reached by a sampled direction, MIS-weighted against light sampling (and,
/// from a medium vertex, against equiangular sampling towards pLight).
RGB WeightedEmission(const Scene& scene, const PtSetup& setup, const RGB& Le,
                     int lightIndex, const PrevVertex& prev, const Vec3& wi,
                     const Vec3& pLight, const Vec3& nLight) {
    if (Le.IsBlack()) return RGB(0);
    if (prev.singular) return Le;
    const Light& light = *scene.Lights()[lightIndex];
    float pdfLight =
        scene.GetLightSampler().Pmf(lightIndex) * light.PdfLi(prev.p, wi, pLight, nLight);
    const SegmentPoint* sp = prev.onSegment ? &*prev.onSegment : nullptr;
    const std::optional<Equiangular> es =
        sp ? EquiangularTowards(setup, sp->seg, lightIndex, pLight) : std::nullopt;
    if (!es) return Le * PowerHeuristic(1, prev.pdf, 1, pdfLight);
    const StrategyDensities q(sp->FreeFlight(), prev.pdf, pdfLight, es->Pdf(sp->t));
    return Le * q.Weight(q.phaseSampled);
}

RGB EscapedRadiance(const Scene& scene, const PtSetup& setup, const Ray& ray,
                    const PrevVertex& prev) {
    RGB L(0);
    for (int i : scene.InfiniteLights()) {
        RGB Le = scene.Lights()[i]->Le(ray.d);
        L += WeightedEmission(scene, setup, Le, i, prev, ray.d, Vec3(0), Vec3(0));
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
RGB SampleDirect(const Scene& scene, const PtSetup& setup, const ScatterVertex& v,
                 const PixelSampler& sampler, int depth, SampleCounters& counters,
                 const SegmentPoint* sp = nullptr) {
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
    const float pdfLight = choice.pmf * ls->pdf;
    const float pdfScatter = light.IsDelta() ? 0.0f : v.Pdf(scene, ls->wi);
    float w = light.IsDelta() ? 1.0f : PowerHeuristic(1, pdfLight, 1, pdfScatter);
    const std::optional<Equiangular> es =
        sp ? EquiangularTowards(setup, sp->seg, choice.index, ls->pLight) : std::nullopt;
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
RGB EquiangularDirect(const Scene& scene, const PtSetup& setup, const MediaSegment& seg,
                      const PixelSampler& sampler, int depth, SampleCounters& counters) {
    LightSampler::Choice choice = scene.GetLightSampler().Sample(
        sampler.Get1D(SampleDim(depth, SampleUse::EquiangularChoice)));
    Vec2 u = sampler.Get2D(SampleDim(depth, SampleUse::EquiangularPoint));
    float uc = sampler.Get1D(SampleDim(depth, SampleUse::EquiangularSub)),
          ut = sampler.Get1D(SampleDim(depth, SampleUse::EquiangularDistance));
    Rng& rng = sampler.Stream();
    if (choice.index < 0 || choice.pmf == 0 || !setup.IsTarget(choice.index))
        return RGB(0);
    const Light& light = *scene.Lights()[choice.index];
    const std::optional<Vec3> y = light.SamplePoint(u, uc);
    if (!y) return RGB(0);
    const std::optional<Equiangular> es =
        EquiangularTowards(setup, seg, choice.index, *y);
    if (!es) return RGB(0);
    std::optional<float> t = es->Sample(ut);
    if (!t) return RGB(0);
    const Vec3 x = seg.ray(*t);
    const MediumPoint mp = scene.Media().At(x);
    std::optional<LightLiSample> ls = light.SampleLi(x, u, uc);  // reaches y
    if (mp.count == 0 || !ls || ls->pdf == 0 || ls->L.IsBlack()) return RGB(0);
    const ScatterVertex v{x, Vec3(0), -seg.ray.d, nullptr, &mp};
    const RGB f = v.F(scene, ls->wi);
    if (f.IsBlack()) return RGB(0);
    const RGB T0 = scene.Media().Transmittance(seg.ray, *t, rng);
    if (T0.IsBlack()) return RGB(0);
    const RGB Tr = ShadowTransmittance(scene, v, *ls, rng, counters);
    if (Tr.IsBlack()) return RGB(0);
    const double pdf = es->Pdf(*t);
    const double pdfLight = double(choice.pmf) * ls->pdf;
    const StrategyDensities q(FreeFlightWeightDensity(seg, *t),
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
                seg.emplace(media, cells, setup.mediaBounds, ray, si ? si->t : kInfinity);
                L += beta *
                     EquiangularDirect(scene, setup, *seg, sampler, depth, counters);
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
                L += beta * SampleDirect(scene, setup, v, sampler, depth, counters,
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
            L += beta * EscapedRadiance(scene, setup, ray, prev);
            break;
        }
        if (si->light)
            L += beta * WeightedEmission(scene, setup, si->light->L(si->ng, wo),
                                         si->lightIndex, prev, ray.d, si->p, si->ng);
        if (depth >= maxDepth) break;

        Vec3 woLocal = si->frame.ToLocal(wo);
        if (!si->bsdf->IsSingular()) {
            ScatterVertex v{si->p, si->ng, wo, &*si, nullptr};
            L += beta * SampleDirect(scene, setup, v, sampler, depth, counters);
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
