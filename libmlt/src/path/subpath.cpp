#include "mlt/path/subpath.h"

#include <algorithm>

#include "mlt/core/math.h"
#include "mlt/core/roulette.h"
#include "mlt/geometry/ray_caster.h"

namespace mlt {

Ray SpawnFrom(const Vertex& v, const Vec3& w) {
    return LengthSquared(v.ng) > 0 ? SpawnRay(v.p, v.ng, w) : Ray(v.p, w);
}

std::optional<Hop> NextVertex(const WalkContext& ctx, const Vertex& from, const Ray& ray,
                              bool escape, float* tSurface) {
    ++ctx.rays;
    std::optional<SurfaceInteraction> si = ctx.scene.Intersect(ray);
    if (tSurface) *tSurface = si ? si->t : kInfinity;
    Flight ff = ctx.media.SampleFreeFlight(from, ray, si ? &*si : nullptr, ctx.rng);
    const RGB factor = ff.prefix * ff.weight;
    if (factor.IsBlack() || !factor.IsFinite()) return std::nullopt;
    Hop hop{Vertex(), ff.weight, ff.prefix, ff.T};
    if (ff.scattered) {
        hop.v = MediumVertex(ff.p, ff.point, RGB(1));
    } else if (si) {
        hop.v = SurfaceVertex(*si, RGB(1));
    } else if (escape && !from.infinite && !ctx.scene.InfiniteLights().empty()) {
        hop.v.type = VertexType::Light;
        hop.v.infinite = true;
        hop.v.wInf = -ray.d;
        hop.v.p = ray.o + ray.d * (2 * Length(ctx.scene.Bounds().Extent()) + 1);
        hop.v.beta = RGB(1);
    } else {
        return std::nullopt;
    }
    hop.v.T = ctx.media.DensityT(from, hop.v, ff.T);
    return hop;
}

std::optional<ScatterSample> SampleScatter(const WalkContext& ctx, Vertex* v,
                                           const Vec3& wo, TransportMode mode,
                                           int bounce) {
    const bool camera = mode == TransportMode::Radiance;
    const bool lobe =
        v->type != VertexType::Surface || !v->bsdf || v->bsdf->ChoosesLobe();
    float uc = lobe ? ctx.sampler.Get1D(SampleDim(
                          bounce, camera ? SampleUse::Lobe : SampleUse::LightLobe))
                    : 0.5f;
    Vec2 u = ctx.sampler.Get2D(
        SampleDim(bounce, camera ? SampleUse::Direction : SampleUse::LightDirection));
    ScatterSample out;
    if (v->type == VertexType::Medium) {
        std::optional<MediumScatter> ms =
            ctx.scene.Media().SampleScatter(v->mp, wo, uc, u);
        if (!ms) return std::nullopt;
        out.wi = ms->wi;
        out.weight = ms->f / ms->pdf;
        return out;
    }
    if (v->type != VertexType::Surface || !v->bsdf) return std::nullopt;
    std::optional<BsdfSample> bs = v->bsdf->Sample(v->frame.ToLocal(wo), uc, u, mode);
    if (!bs || !(bs->pdf > 0)) return std::nullopt;
    out.wi = Normalize(v->frame.ToWorld(bs->wi));
    out.weight = bs->f * (std::abs(bs->wi.z) / bs->pdf);
    v->delta = bs->singular;
    v->fDelta = bs->singular ? bs->f : RGB(0);
    v->deltaPdf = bs->singular ? bs->pdf : 0.0f;
    return out;
}

namespace {

/// A walk that ends on a ray without a vertex at its end (absorbed, or leaving the
/// scene): with `rays` kept, the vertex before the ray's origin gets its pdfRev for
/// that direction, as a vertex along the ray would give it (LinkDensities), so that
/// equiangular sampling on the ray has its full MIS weight.
void EndOnRay(const Scene& scene, TransportMode mode, const Ray& ray,
              const std::vector<WalkRay>* rays, std::vector<Vertex>* path) {
    if (!rays || rays->empty() || !rays->back().equiangular || path->size() < 2) return;
    Vertex ahead = MediumVertex(path->back().p + ray.d, MediumPoint(), RGB(0));
    LinkReverse(scene, mode, path->back(), ahead, &(*path)[path->size() - 2]);
}

/// Extends `path` by free flights and scattering from its last vertex along `ray`, with
/// throughput `beta`, until it has `maxVertices` vertices, leaves the scene, or is
/// absorbed (pbrt-v3's RandomWalk, with media and Russian roulette). Camera walks that
/// leave the scene end on a light vertex at infinity when there are infinite lights.
/// `rays`, when given, receives the rays cast (WalkRay).
void RandomWalk(const WalkContext& ctx, Ray ray, RGB beta, TransportMode mode,
                size_t maxVertices, std::vector<Vertex>* path,
                std::vector<WalkRay>* rays = nullptr) {
    RGB throughput(1);
    for (int bounces = 0; path->size() < maxVertices; ++bounces) {
        float tSurface = kInfinity;
        std::optional<Hop> hop = NextVertex(ctx, path->back(), ray,
                                            mode == TransportMode::Radiance, &tSurface);
        if (rays)
            rays->push_back({int(path->size()) - 1, Ray(ray.o, ray.d, tSurface), beta,
                             path->back().delta});
        if (!hop) return EndOnRay(ctx.scene, mode, ray, rays, path);
        beta *= hop->prefix;
        beta *= hop->weight;
        throughput *= hop->weight;
        if (beta.IsBlack() || !beta.IsFinite())
            return EndOnRay(ctx.scene, mode, ray, rays, path);
        hop->v.beta = beta;
        path->push_back(hop->v);
        LinkDensities(ctx.scene, mode, path);
        if (path->size() >= maxVertices || hop->v.infinite) return;
        std::optional<ScatterSample> sc =
            SampleScatter(ctx, &path->back(), -ray.d, mode, bounces);
        if (!sc) return;
        beta *= sc->weight;
        throughput *= sc->weight;
        if (beta.IsBlack() || !beta.IsFinite()) return;
        ray = SpawnFrom(path->back(), sc->wi);
        const float survival =
            RouletteFactor(bounces, throughput, ctx.sampler,
                           SampleDim(bounces, mode == TransportMode::Radiance
                                                  ? SampleUse::Roulette
                                                  : SampleUse::LightRoulette));
        if (survival == 0) return;
        throughput *= survival;
        beta *= survival;
    }
}

}  // namespace

void LinkDensities(const Scene& scene, TransportMode mode, std::vector<Vertex>* path) {
    const size_t k = path->size() - 1;
    Vertex& v = (*path)[k];
    Vertex& mid = (*path)[k - 1];
    Vertex* back = k >= 2 ? &(*path)[k - 2] : nullptr;
    // Each way with its own Fresnel term (equal in exact arithmetic).
    if (mid.delta && back)
        mid.deltaPdf =
            SingularLobePdf(mid, DirectionTo(mid, *back), DirectionTo(mid, v), mode);
    v.pdfFwd = ForwardDensity(scene, mode, back, mid, v);
    if (back) LinkReverse(scene, mode, mid, v, back);
}

void LinkReverse(const Scene& scene, TransportMode mode, const Vertex& mid,
                 const Vertex& ahead, Vertex* back) {
    const TransportMode adjoint = mode == TransportMode::Radiance
                                      ? TransportMode::Importance
                                      : TransportMode::Radiance;
    if (mid.delta) {
        // Light-side densities through a refraction times J (SingularLobeDensity).
        back->pdfRev =
            ConvertDensity(SingularLobeDensity(mid, DirectionTo(mid, ahead),
                                               DirectionTo(mid, *back), adjoint),
                           mid, *back, mid.T);
    } else if (back->type != VertexType::Camera) {
        back->pdfRev = PdfTo(scene, mid, &ahead, *back, mid.T, adjoint);
    }
}

double ForwardDensity(const Scene& scene, TransportMode mode, const Vertex* back,
                      const Vertex& mid, const Vertex& v) {
    if (!mid.delta) return PdfTo(scene, mid, back, v, v.T, mode);
    const double fwd = back ? SingularLobeDensity(mid, DirectionTo(mid, *back),
                                                  DirectionTo(mid, v), mode)
                            : double(mid.deltaPdf);
    return ConvertDensity(fwd, mid, v, v.T);
}

int CameraSubpath(const WalkContext& ctx, Vec2 pRaster, int maxVertices,
                  std::vector<Vertex>* path, std::vector<WalkRay>* rays) {
    path->clear();
    if (rays) rays->clear();
    if (!ctx.scene.HasMedia()) rays = nullptr;
    if (maxVertices < 1) return 0;
    const Camera& camera = ctx.scene.GetCamera();
    path->push_back(CameraVertex(camera));
    Ray ray = camera.GenerateRay(pRaster);
    if (camera.DirectionPdf(ray.d) > 0)
        RandomWalk(ctx, ray, RGB(1), TransportMode::Radiance, size_t(maxVertices), path,
                   rays);
    AccumulateMisSums(true, path);
    return int(path->size());
}

std::optional<LightStart> SampleLightStart(const WalkContext& ctx) {
    LightSampler::Choice choice = ctx.scene.GetLightSampler().Sample(
        ctx.sampler, SampleDim(0, SampleUse::EmitChoice));
    Vec2 uPos = ctx.sampler.Get2D(SampleDim(0, SampleUse::EmitPoint)),
         uDir = ctx.sampler.Get2D(SampleDim(0, SampleUse::EmitDirection));
    float uc = ctx.sampler.Get1D(SampleDim(0, SampleUse::EmitSub));
    if (choice.index < 0 || !(choice.pmf > 0)) return std::nullopt;
    const Light& light = *ctx.scene.Lights()[size_t(choice.index)];
    std::optional<LightLeSample> le = light.SampleLe(uPos, uDir, uc);
    if (!le || !(le->pdfPos > 0) || !(le->pdfDir > 0) || le->L.IsBlack())
        return std::nullopt;
    LightStart ls;
    Vertex& v = ls.v;
    v.type = VertexType::Light;
    v.p = le->ray.o;
    v.light = &light;
    v.lightIndex = choice.index;
    v.infinite = light.IsInfinite();
    v.wInf = le->ray.d;
    if (!v.infinite) v.ng = le->n;
    ls.ray = le->ray;
    ls.Le = le->L;
    ls.pmf = choice.pmf;
    ls.pdfPos = le->pdfPos;
    ls.pdfDir = le->pdfDir;
    return ls;
}

double LightStart::OriginDensity() const {
    return double(pmf) * (v.infinite ? pdfDir : pdfPos);
}

int LightSubpath(const WalkContext& ctx, int maxVertices, std::vector<Vertex>* path,
                 std::vector<WalkRay>* rays) {
    path->clear();
    if (rays) rays->clear();
    if (!ctx.scene.HasMedia()) rays = nullptr;
    if (maxVertices < 1) return 0;
    std::optional<LightStart> ls = SampleLightStart(ctx);
    if (!ls) return 0;
    Vertex& v = ls->v;
    v.beta = ls->Le / (ls->pmf * ls->pdfPos);
    v.pdfFwd = ls->pmf * (v.infinite ? ls->pdfDir : ls->pdfPos);
    path->push_back(v);
    const RGB beta = ls->Le * (CosAt(v, ls->ray.d) / (ls->pmf * ls->pdfPos * ls->pdfDir));
    if (beta.IsBlack()) {
        AccumulateMisSums(false, path);
        return 1;
    }
    // From a light at infinity the walk starts on its emission disk.
    const Ray ray = v.infinite ? ls->ray : SpawnRay(v.p, v.ng, ls->ray.d);
    RandomWalk(ctx, ray, beta, TransportMode::Importance, size_t(maxVertices), path,
               rays);
    // From a light at infinity the next vertex is a disk point, then straight on.
    if (path->size() > 1 && (*path)[0].infinite)
        (*path)[1].pdfFwd =
            LightDensityOfNext(ctx.scene, (*path)[0], (*path)[1], (*path)[1].T);
    AccumulateMisSums(false, path);
    return int(path->size());
}

void AccumulateMisSums(bool cameraSubpath, std::vector<Vertex>* path) {
    double sum = 0;
    for (size_t k = 0; k < path->size(); ++k) {
        Vertex& v = (*path)[k];
        if (cameraSubpath && k == 0) {
            v.misSum = 0;  // the pinhole cannot be hit
            continue;
        }
        bool previousDelta = k > 0 && (*path)[k - 1].delta && (cameraSubpath || k > 1);
        bool possible = (k == 0 || !v.delta) && !previousDelta;
        if (!(v.pdfFwd > 0)) {
            sum = kInfinity;
        } else {
            double r = v.pdfRev / v.pdfFwd;
            sum = r == 0 ? 0 : r * r * ((possible ? 1 : 0) + sum);
        }
        v.misSum = sum;
    }
}

std::optional<SampledLight> SampleLightVertex(const WalkContext& ctx, const Vertex& ref,
                                              int bounce) {
    LightSampler::Choice choice = ctx.scene.GetLightSampler().Sample(
        ctx.sampler, SampleDim(bounce, SampleUse::LightChoice));
    Vec2 u = ctx.sampler.Get2D(SampleDim(bounce, SampleUse::LightPoint));
    float uc = ctx.sampler.Get1D(SampleDim(bounce, SampleUse::LightSub));
    if (choice.index < 0 || choice.pmf == 0) return std::nullopt;
    const Light& light = *ctx.scene.Lights()[choice.index];
    std::optional<LightLiSample> ls = light.SampleLi(ref.p, u, uc);
    if (!ls) return std::nullopt;
    return LightVertexOf(ctx.scene, choice.index, *ls);
}

std::optional<SampledLight> LightVertexOf(const Scene& scene, int lightIndex,
                                          const LightLiSample& ls) {
    if (ls.pdf == 0 || ls.L.IsBlack()) return std::nullopt;
    const Light& light = *scene.Lights()[size_t(lightIndex)];
    SampledLight s;
    Vertex& v = s.vertex;
    v.type = VertexType::Light;
    v.light = &light;
    v.lightIndex = lightIndex;
    v.infinite = light.IsInfinite();
    v.p = ls.pLight;
    v.ng = ls.nLight;
    v.wInf = -ls.wi;
    v.pdfFwd = LightOriginDensity(scene, v);
    if (!(v.pdfFwd > 0)) return std::nullopt;
    v.beta = RGB(float(1 / v.pdfFwd));
    s.distance = ls.distance;
    s.wi = ls.wi;
    return s;
}

}  // namespace mlt
