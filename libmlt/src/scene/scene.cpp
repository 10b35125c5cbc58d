#include "mlt/scene/scene.h"

namespace mlt {

std::optional<SurfaceInteraction> Scene::Intersect(const Ray& ray) const {
    std::optional<SurfaceHit> hit = surfaces_->caster->Intersect(ray);
    if (!hit) return std::nullopt;
    SurfaceInteraction si;
    si.p = hit->p;
    si.ng = hit->ng;
    si.frame = Frame::FromZ(hit->ng);
    si.t = hit->t;
    si.shapeId = hit->shapeId;
    si.bsdf = shapeBsdfs_[hit->shapeId].get();
    si.lightIndex = shapeLights_[hit->shapeId];
    si.light = si.lightIndex >= 0 ? lights_[si.lightIndex].get() : nullptr;
    return si;
}

bool Scene::Unoccluded(const Vec3& p0, const Vec3& n0, const Vec3& p1,
                       const Vec3& n1) const {
    return !surfaces_->caster->Occluded(SpawnRayTo(p0, n0, p1, n1));
}

}  // namespace mlt
