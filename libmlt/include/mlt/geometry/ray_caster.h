#pragma once
/// Ray casting: the closest hit h(x, w) and visibility V(x <-> y), through Embree
/// (included only in src/geometry/ray_caster.cpp). Offsets that avoid
/// self-intersection scale with the magnitude of the coordinates, and every hit is
/// confirmed in double precision, so rays leave surfaces cleanly from millimetre to
/// kilometre scenes and far from the origin (test/stat/ray_robustness_test.cpp).
/// Build once, then Intersect/Occluded are thread-safe. Rendering threads should call
/// EnableFlushToZero() (parallel.h) once, as Embree asks; ThreadPool does it for its
/// tasks.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <vector>

#include "mlt/core/aabb.h"
#include "mlt/core/ray.h"
#include "mlt/geometry/shape.h"

namespace mlt {

struct SurfaceHit {
    Vec3 p;       ///< world position, refined from the primitive (not o + t d)
    Vec3 ng;      ///< unit geometric normal, as the shape defines it (not flipped)
    float t = 0;  ///< ray parameter of the hit
    uint32_t shapeId = 0;
    uint32_t primId = 0;  ///< triangle index in the shape's mesh; 0 for a sphere
};

inline std::ostream& operator<<(std::ostream& os, const SurfaceHit& h) {
    return os << "SurfaceHit{p=" << h.p << " ng=" << h.ng << " t=" << h.t
              << " shape=" << h.shapeId << " prim=" << h.primId << "}";
}

struct RayCasterOptions {
    /// A scene with at most this many spheres has them intersected directly, in
    /// double, one after the other, and gives Embree only its triangles: Embree's
    /// second acceleration structure, for spheres, has a fixed cost per ray (Cornell
    /// box, random rays: raw Embree 8.9 M rays/s with its 2 spheres, 13.8 M without;
    /// RayCaster with them direct, hit refinement included, 9.9 M). More spheres go
    /// to Embree; 0 sends every sphere to Embree.
    size_t maxDirectSpheres = 8;
};

class RayCaster {
public:
    /// Builds the acceleration structure over `shapes` (shape i gets shapeId i). The
    /// shapes must outlive the caster and not change. Throws std::runtime_error on an
    /// Embree error, with Embree's message.
    explicit RayCaster(const std::vector<const Shape*>& shapes,
                       const RayCasterOptions& options = {});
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
/// when `ng` is zero) in direction `d`, its origin offset along ng, on the side of
/// `d`, by 2^-18 max(|p.x|, |p.y|, |p.z|); no offset in a medium. tMax = infinity.
Ray SpawnRay(const Vec3& p, const Vec3& ng, const Vec3& d);
/// A shadow ray from `p0` to `p1` (normals as for SpawnRay; zero in a medium), offset
/// at both ends towards each other, p0 as SpawnRay does and p1 by the larger of the
/// two ends' offsets; d = p1' - p0' (not unit), and tMax = 1 - 2^-16 stops just short
/// of the far end.
Ray SpawnRayTo(const Vec3& p0, const Vec3& n0, const Vec3& p1, const Vec3& n1);

}  // namespace mlt
