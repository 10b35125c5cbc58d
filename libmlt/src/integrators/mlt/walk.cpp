#include "mlt/integrators/mlt/walk.h"

#include "mlt/geometry/ray_caster.h"

namespace mlt {

namespace {

/// The vertex at infinity that a ray leaving `from` along w reaches.
Vertex EscapeVertex(const Scene& scene, const Vec3& from, const Vec3& w) {
    Vertex v;
    v.type = VertexType::Light;
    v.infinite = true;
    v.wInf = -w;
    v.p = from + w * (2 * Length(scene.Bounds().Extent()) + 1);
    v.beta = RGB(1);
    return v;
}

}  // namespace

std::optional<Hop> Propagate(const Sampler& s, const Vertex& from, const Vec3& w,
                             bool escape) {
    const Scene& scene = s.ctx.scene;
    ++s.rays;
    Ray ray = LengthSquared(from.ng) > 0 ? SpawnRay(from.p, from.ng, w) : Ray(from.p, w);
    std::optional<SurfaceInteraction> si = scene.Intersect(ray);
    // The free flight starts at the vertex itself (not the offset origin), so that its
    // transmittance is the model's T(from, next) (CellMedia::Transmittance).
    float tHit = si ? Distance(from.p, si->p) : kInfinity;
    float uChannel = s.rng.Uniform(), uDistance = s.rng.Uniform();
    RGB prefix =
        from.infinite ? s.ctx.media.OpticalDepth(Ray(from.p, -w), kInfinity) : RGB(0);
    CellFlight ff =
        s.ctx.media.SampleFreeFlight(Ray(from.p, w), tHit, uChannel, uDistance, prefix);
    if (!(ff.pdf > 0)) return std::nullopt;
    Hop hop;
    if (ff.scattered) {
        hop.v = MediumVertex(from.p + w * ff.t, ff.mp, RGB(1));
    } else if (si) {
        hop.v = SurfaceVertex(*si, RGB(1));
        hop.v.delta = IsSingularSurface(hop.v);
    } else if (escape && !scene.InfiniteLights().empty() && !from.infinite) {
        hop.v = EscapeVertex(scene, from.p, w);
    } else {
        return std::nullopt;
    }
    hop.T = ff.T;
    hop.pdf = ff.pdf;
    return hop;
}

void AssignInfiniteLight(const Sampler& s, Vertex* v) {
    const std::vector<int>& lights = s.ctx.scene.InfiniteLights();
    int i = lights[s.rng.UniformInt(uint32_t(lights.size()))];
    v->lightIndex = i;
    v->light = s.ctx.scene.Lights()[size_t(i)].get();
}

std::optional<ScatterSample> ScatterAt(const Sampler& s, Vertex* v, const Vec3& wo,
                                       TransportMode mode) {
    float uc = s.rng.Uniform();
    Vec2 u = s.rng.Uniform2();
    ScatterSample out;
    if (v->type == VertexType::Medium) {
        std::optional<MediumScatter> ms =
            s.ctx.scene.Media().SampleScatter(v->mp, wo, uc, u);
        if (!ms) return std::nullopt;
        out.wi = ms->wi;
        out.weight = ms->f / ms->pdf;
        return out;
    }
    if (v->type != VertexType::Surface || !v->bsdf) return std::nullopt;
    std::optional<BsdfSample> bs = v->bsdf->Sample(v->frame.ToLocal(wo), uc, u, mode);
    if (!bs || !(bs->pdf > 0) || bs->f.IsBlack()) return std::nullopt;
    out.wi = Normalize(v->frame.ToWorld(bs->wi));
    out.weight = bs->f * (std::abs(bs->wi.z) / bs->pdf);
    v->delta = bs->singular;
    v->fDelta = bs->singular ? bs->f : RGB(0);
    v->deltaPdf = bs->singular ? bs->pdf : 0.0f;
    return out;
}

std::optional<LightStart> SampleLightStart(const Sampler& s) {
    const Scene& scene = s.ctx.scene;
    LightSampler::Choice choice = scene.GetLightSampler().Sample(s.rng.Uniform());
    Vec2 uPos = s.rng.Uniform2(), uDir = s.rng.Uniform2();
    float uc = s.rng.Uniform();
    if (choice.index < 0 || !(choice.pmf > 0)) return std::nullopt;
    const Light& light = *scene.Lights()[size_t(choice.index)];
    std::optional<LightLeSample> le = light.SampleLe(uPos, uDir, uc);
    if (!le || !(le->pdfPos > 0) || !(le->pdfDir > 0) || le->L.IsBlack())
        return std::nullopt;
    LightStart ls;
    ls.v.type = VertexType::Light;
    ls.v.p = le->ray.o;
    ls.v.infinite = light.IsInfinite();
    ls.v.wInf = le->ray.d;
    if (!ls.v.infinite) ls.v.ng = le->n;
    ls.v.light = &light;
    ls.v.lightIndex = choice.index;
    ls.v.beta = RGB(1);
    ls.w = le->ray.d;
    ls.Le = le->L;
    ls.pmf = choice.pmf;
    ls.pdfPos = double(choice.pmf) * le->pdfPos;
    ls.pdfDir = le->pdfDir;
    return ls;
}

double LightStart::OriginDensity() const { return v.infinite ? pmf * pdfDir : pdfPos; }

Vec2 SampleRaster(const Sampler& s) {
    const Camera& camera = s.ctx.scene.GetCamera();
    Vec2 u = s.rng.Uniform2();
    return Vec2(u.x * float(camera.Width()), u.y * float(camera.Height()));
}

namespace {

/// The first direction of a walk from `start`.
std::optional<Vec3> FirstDirection(const Sampler& s, Vertex* start, const Vertex* prev,
                                   TransportMode mode) {
    if (start->type == VertexType::Camera) {
        Vec3 w = s.ctx.scene.GetCamera().GenerateRay(SampleRaster(s)).d;
        if (!(s.ctx.scene.GetCamera().DirectionPdf(w) > 0)) return std::nullopt;
        return w;
    }
    if (!prev) return std::nullopt;
    std::optional<ScatterSample> sc =
        ScatterAt(s, start, DirectionTo(*start, *prev), mode);
    if (!sc) return std::nullopt;
    return sc->wi;
}

}  // namespace

bool WalkAlong(const Sampler& s, const Vertex& from, Vec3 w, int count,
               TransportMode mode, std::vector<Vertex>* out, std::vector<RGB>* edgeT,
               bool escapeLast) {
    const Vertex* at = &from;
    for (int i = 0; i < count; ++i) {
        const bool last = i + 1 == count;
        std::optional<Hop> hop = Propagate(s, *at, w, last && escapeLast);
        if (!hop) return false;
        if (hop->v.infinite) AssignInfiniteLight(s, &hop->v);
        out->push_back(hop->v);
        edgeT->push_back(hop->T);
        at = &out->back();  // valid until the next push_back
        if (last) break;
        std::optional<ScatterSample> sc = ScatterAt(s, &out->back(), -w, mode);
        if (!sc) return false;
        w = sc->wi;
    }
    return true;
}

bool ExtendWalk(const Sampler& s, Vertex* start, const Vertex* prev, int count,
                TransportMode mode, std::vector<Vertex>* out, std::vector<RGB>* edgeT,
                bool escapeLast) {
    if (count <= 0) return true;
    std::optional<Vec3> w = FirstDirection(s, start, prev, mode);
    if (!w) return false;
    return WalkAlong(s, *start, *w, count, mode, out, edgeT, escapeLast);
}

}  // namespace mlt
