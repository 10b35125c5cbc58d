#include "mlt/integrators/mlt/walk.h"

namespace mlt {

std::optional<Hop> Propagate(const Sampler& s, const Vertex& from, const Vec3& w,
                             bool escape) {
    std::optional<Hop> hop = NextVertex(Walker(s), from, SpawnFrom(from, w), escape);
    if (hop) hop->v.delta = IsSingularSurface(hop->v);
    return hop;
}

void AssignInfiniteLight(const Sampler& s, Vertex* v) {
    const std::vector<int>& lights = s.ctx.scene.InfiniteLights();
    int i = lights[s.rng.UniformInt(uint32_t(lights.size()))];
    v->lightIndex = i;
    v->light = s.ctx.scene.Lights()[size_t(i)].get();
}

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
        SampleScatter(Walker(s), start, DirectionTo(*start, *prev), mode);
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
        std::optional<ScatterSample> sc =
            SampleScatter(Walker(s), &out->back(), -w, mode);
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
