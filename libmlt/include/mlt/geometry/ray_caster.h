#pragma once
/// Ray casting: the closest hit h(x, w) and visibility V(x <-> y), through Embree
/// (included only in src/geometry/). Offsets that avoid self-intersection scale with
/// the magnitude of the coordinates, so they hold from millimetre to kilometre scenes.
/// Build once, then Intersect/Occluded are thread-safe.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "mlt/core/aabb.h"
#include "mlt/core/ray.h"
#include "mlt/geometry/shape.h"

namespace mlt {

struct SurfaceHit {
    Vec3 p;            ///< world position, refined from the primitive (not o + t d)
    Vec3 ng;           ///< unit geometric normal, as the shape defines it (not flipped)
    float t = 0;       ///< ray parameter of the hit
    uint32_t shapeId = 0;
    uint32_t primId = 0;
};

class RayCaster {
public:
    /// Builds the acceleration structure over `shapes` (shape i gets shapeId i).
    explicit RayCaster(const std::vector<const Shape*>& shapes);
    ~RayCaster();
    RayCaster(const RayCaster&) = delete;
    RayCaster& operator=(const RayCaster&) = delete;

    /// Closest hit with t in (0, ray.tMax); `ray.d` need not be unit length.
    std::optional<SurfaceHit> Intersect(const Ray& ray) const;
    /// Whether anything is hit with t in (0, ray.tMax).
    bool Occluded(const Ray& ray) const;
    AABB Bounds() const { return bounds_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::vector<const Shape*> shapes_;
    AABB bounds_;
};

/// A ray leaving `p` (on a surface with unit geometric normal `ng`, or in a medium
/// when `ng` is zero) in direction `d`, its origin offset off the surface on the side
/// of `d` by an amount relative to |p|.
Ray SpawnRay(const Vec3& p, const Vec3& ng, const Vec3& d);
/// A shadow ray from `p0` to `p1` (normals as for SpawnRay; zero in a medium), offset
/// at both ends; d = p1' - p0', so tMax < 1 stops just short of the far end.
Ray SpawnRayTo(const Vec3& p0, const Vec3& n0, const Vec3& p1, const Vec3& n1);

}  // namespace mlt
