#include "mlt/path/subpath.h"

#include <algorithm>

#include "mlt/core/math.h"
#include "mlt/geometry/ray_caster.h"

namespace mlt {

// ---- PdfTransmittance -------------------------------------------------------------

PdfTransmittance::PdfTransmittance(const Scene& scene) : scene_(scene) {
    const MediaSet& media = scene.Media();
    if (media.Empty() || media.Settings().method != MarchMethod::Delta) return;
    MarchSettings s = media.Settings();
    s.method = MarchMethod::Equidistant;
    march_.emplace(media.Media(), s);
}

RGB PdfTransmittance::Edge(const Vec3& a, const Vec3& b, const RGB& estimate) const {
    if (!march_) return estimate;
    // Always from the lexicographically smaller end, so both subpaths agree.
    bool swap = a.x > b.x || (a.x == b.x && (a.y > b.y || (a.y == b.y && a.z > b.z)));
    const Vec3& o = swap ? b : a;
    Vec3 d = (swap ? a : b) - o;
    float dist = Length(d);
    if (dist == 0) return RGB(1);
    Rng unused;  // equidistant marching draws no random numbers
    return march_->Transmittance(Ray(o, d / dist), dist, unused);
}

RGB PdfTransmittance::ToInfinity(const Vec3& a, const Vec3& w,
                                 const RGB& estimate) const {
    if (!march_) return estimate;
    Rng unused;
    return march_->Transmittance(Ray(a, w), kInfinity, unused);
}

bool SurvivesRoulette(int bounces, RGB* throughput, RGB* beta, Rng& rng) {
    if (bounces < 3) return true;
    float q = std::max(0.0f, 1 - throughput->MaxComponent());
    if (q == 0) return true;
    if (rng.Uniform() < q) return false;
    *throughput *= 1 / (1 - q);
    *beta *= 1 / (1 - q);
    return true;
}

namespace {

/// The state of a walk between two vertices.
struct Walk {
    Ray ray;
    RGB beta;
    RGB throughput{1};
    RGB tPrefix{1};  // transmittance before ray.o (behind an infinite light's disk)
    TransportMode mode;
};

/// Scatters at the last vertex of `path` (a surface or medium vertex): samples the
/// next direction and updates the walk. Densities wait for the next vertex.
bool Scatter(const WalkContext& ctx, Walk* walk, std::vector<Vertex>* path) {
    Vertex& v = path->back();
    Vec3 wo = -walk->ray.d;
    float uc = ctx.rng.Uniform();
    Vec2 u = ctx.rng.Uniform2();
    RGB weight;
    if (v.type == VertexType::Medium) {
        std::optional<MediumScatter> ms =
            ctx.scene.Media().SampleScatter(v.mp, wo, uc, u);
        if (!ms) return false;
        weight = ms->f / ms->pdf;
        walk->ray = Ray(v.p, ms->wi);
    } else {
        std::optional<BsdfSample> bs =
            v.bsdf->Sample(v.frame.ToLocal(wo), uc, u, walk->mode);
        if (!bs || bs->pdf == 0) return false;
        weight = bs->f * (std::abs(bs->wi.z) / bs->pdf);
        if (bs->singular) {
            v.delta = true;
            v.fDelta = bs->f;
            v.deltaPdf = bs->pdf;
        }
        walk->ray = SpawnRay(v.p, v.ng, Normalize(v.frame.ToWorld(bs->wi)));
    }
    walk->beta *= weight;
    walk->throughput *= weight;
    return !walk->beta.IsBlack() && walk->beta.IsFinite();
}

/// Densities between the new last vertex of `path` and the two before it, from their
/// positions (not from the offset ray), so that they are a function of the path alone:
/// Appends the light vertex at infinity that an escaping camera ray reaches.
void AddEscapeVertex(const WalkContext& ctx, const Walk& walk, const RGB& T,
                     std::vector<Vertex>* path) {
    Vertex v;
    v.type = VertexType::Light;
    v.infinite = true;
    v.wInf = -walk.ray.d;
    v.p = walk.ray.o + walk.ray.d * (2 * Length(ctx.scene.Bounds().Extent()) + 1);
    v.beta = walk.beta;
    v.T = ctx.pdfT.ToInfinity(path->back().p, walk.ray.d, T);
    path->push_back(v);
    LinkDensities(ctx.scene, walk.mode, path);
}

/// Extends `path` by free flights and scattering until it has `maxVertices` vertices,
/// leaves the scene, or is absorbed (pbrt-v3's RandomWalk, with media).
void RandomWalk(const WalkContext& ctx, Walk walk, size_t maxVertices,
                std::vector<Vertex>* path) {
    const MediaSet& media = ctx.scene.Media();
    for (int bounces = 0; path->size() < maxVertices; ++bounces) {
        ++ctx.rays;
        std::optional<SurfaceInteraction> si = ctx.scene.Intersect(walk.ray);
        FreeFlight ff;
        ff.t = si ? si->t : kInfinity;
        if (ctx.scene.HasMedia()) {
            ff = media.SampleFreeFlight(walk.ray, si ? si->t : kInfinity, ctx.rng);
            walk.beta *= ff.weight;
            walk.throughput *= ff.weight;
            if (walk.beta.IsBlack() || !walk.beta.IsFinite()) return;
        }
        if (!ff.scattered && !si) {
            if (walk.mode == TransportMode::Radiance &&
                !ctx.scene.InfiniteLights().empty())
                AddEscapeVertex(ctx, walk, walk.tPrefix * ff.T, path);
            return;
        }
        Vertex v = ff.scattered ? MediumVertex(walk.ray(ff.t), ff.point, walk.beta)
                                : SurfaceVertex(*si, walk.beta);
        const Vertex& prev = path->back();
        RGB T = walk.tPrefix * ff.T;
        v.T = prev.infinite ? ctx.pdfT.ToInfinity(v.p, -walk.ray.d, T)
                            : ctx.pdfT.Edge(prev.p, v.p, T);
        path->push_back(v);
        LinkDensities(ctx.scene, walk.mode, path);
        walk.tPrefix = RGB(1);
        if (path->size() >= maxVertices) return;
        if (!Scatter(ctx, &walk, path)) return;
        if (!SurvivesRoulette(bounces, &walk.throughput, &walk.beta, ctx.rng)) return;
    }
}

}  // namespace

void LinkDensities(const Scene& scene, TransportMode mode, std::vector<Vertex>* path) {
    const size_t k = path->size() - 1;
    Vertex& v = (*path)[k];
    Vertex& mid = (*path)[k - 1];
    Vertex* back = k >= 2 ? &(*path)[k - 2] : nullptr;
    TransportMode adjoint = mode == TransportMode::Radiance ? TransportMode::Importance
                                                            : TransportMode::Radiance;
    if (mid.delta) {
        // Each way with its own Fresnel term (equal in exact arithmetic), light-side
        // densities through a refraction times J (SingularLobeDensity).
        double fwd = mid.deltaPdf;
        if (back) {
            Vec3 toBack = DirectionTo(mid, *back), toNew = DirectionTo(mid, v);
            mid.deltaPdf = SingularLobePdf(mid, toBack, toNew, mode);
            fwd = SingularLobeDensity(mid, toBack, toNew, mode);
            back->pdfRev = ConvertDensity(
                SingularLobeDensity(mid, toNew, toBack, adjoint), mid, *back, mid.T);
        }
        v.pdfFwd = ConvertDensity(fwd, mid, v, v.T);
        return;
    }
    v.pdfFwd = PdfTo(scene, mid, back, v, v.T, mode);
    if (back && back->type != VertexType::Camera)
        back->pdfRev = PdfTo(scene, mid, &v, *back, mid.T, adjoint);
}

int CameraSubpath(const WalkContext& ctx, Vec2 pRaster, int maxVertices,
                  std::vector<Vertex>* path) {
    path->clear();
    if (maxVertices < 1) return 0;
    const Camera& camera = ctx.scene.GetCamera();
    path->push_back(CameraVertex(camera));
    Walk walk;
    walk.ray = camera.GenerateRay(pRaster);
    walk.beta = RGB(1);
    walk.mode = TransportMode::Radiance;
    if (camera.DirectionPdf(walk.ray.d) > 0)
        RandomWalk(ctx, walk, size_t(maxVertices), path);
    AccumulateMisSums(true, path);
    return int(path->size());
}

namespace {

/// The first vertex of a light subpath and the walk that leaves it.
std::optional<Walk> StartLightSubpath(const WalkContext& ctx, std::vector<Vertex>* path) {
    LightSampler::Choice choice = ctx.scene.GetLightSampler().Sample(ctx.rng.Uniform());
    Vec2 uPos = ctx.rng.Uniform2(), uDir = ctx.rng.Uniform2();
    float uc = ctx.rng.Uniform();
    if (choice.index < 0 || choice.pmf == 0) return std::nullopt;
    const Light& light = *ctx.scene.Lights()[choice.index];
    std::optional<LightLeSample> le = light.SampleLe(uPos, uDir, uc);
    if (!le || le->pdfPos == 0 || le->pdfDir == 0 || le->L.IsBlack()) return std::nullopt;
    Vertex v;
    v.type = VertexType::Light;
    v.p = le->ray.o;
    v.light = &light;
    v.lightIndex = choice.index;
    v.infinite = light.IsInfinite();
    v.wInf = le->ray.d;
    if (!v.infinite) v.ng = le->n;
    v.beta = le->L / (choice.pmf * le->pdfPos);
    v.pdfFwd = choice.pmf * (v.infinite ? le->pdfDir : le->pdfPos);
    path->push_back(v);

    Walk walk;
    walk.mode = TransportMode::Importance;
    walk.beta = le->L * (CosAt(v, le->ray.d) / (choice.pmf * le->pdfPos * le->pdfDir));
    walk.ray = v.infinite ? le->ray : SpawnRay(v.p, v.ng, le->ray.d);
    if (v.infinite && ctx.scene.HasMedia()) {
        // Whatever lies between infinity and the disk attenuates the light.
        ++ctx.rays;
        walk.tPrefix =
            ctx.scene.Media().Transmittance(Ray(v.p, -le->ray.d), kInfinity, ctx.rng);
        walk.beta *= walk.tPrefix;
    }
    return walk;
}

}  // namespace

int LightSubpath(const WalkContext& ctx, int maxVertices, std::vector<Vertex>* path) {
    path->clear();
    if (maxVertices < 1) return 0;
    std::optional<Walk> walk = StartLightSubpath(ctx, path);
    if (!walk) return 0;
    if (walk->beta.IsBlack()) {
        AccumulateMisSums(false, path);
        return 1;
    }
    RandomWalk(ctx, *walk, size_t(maxVertices), path);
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

std::optional<SampledLight> SampleLightVertex(const WalkContext& ctx, const Vertex& ref) {
    LightSampler::Choice choice = ctx.scene.GetLightSampler().Sample(ctx.rng.Uniform());
    Vec2 u = ctx.rng.Uniform2();
    float uc = ctx.rng.Uniform();
    if (choice.index < 0 || choice.pmf == 0) return std::nullopt;
    const Light& light = *ctx.scene.Lights()[choice.index];
    std::optional<LightLiSample> ls = light.SampleLi(ref.p, u, uc);
    if (!ls || ls->pdf == 0 || ls->L.IsBlack()) return std::nullopt;
    SampledLight s;
    Vertex& v = s.vertex;
    v.type = VertexType::Light;
    v.light = &light;
    v.lightIndex = choice.index;
    v.infinite = light.IsInfinite();
    v.p = ls->pLight;
    v.ng = ls->nLight;
    v.wInf = -ls->wi;
    v.pdfFwd = LightOriginDensity(ctx.scene, v);
    if (!(v.pdfFwd > 0)) return std::nullopt;
    v.beta = RGB(float(1 / v.pdfFwd));
    s.distance = ls->distance;
    s.wi = ls->wi;
    return s;
}

}  // namespace mlt
