#pragma once
/// Axis-aligned bounding box in world space.

#include <ostream>

#include "mlt/core/math.h"
#include "mlt/core/ray.h"
#include "mlt/core/vec.h"

namespace mlt {

struct AABB {
    Vec3 lo{kInfinity}, hi{-kInfinity};
    AABB() = default;
    AABB(const Vec3& a, const Vec3& b) : lo(Min(a, b)), hi(Max(a, b)) {}
    bool IsEmpty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    void Expand(const Vec3& p) {
        lo = Min(lo, p);
        hi = Max(hi, p);
    }
    void Expand(const AABB& b) {
        lo = Min(lo, b.lo);
        hi = Max(hi, b.hi);
    }
    Vec3 Center() const { return (lo + hi) * 0.5f; }
    Vec3 Extent() const { return hi - lo; }
    bool Contains(const Vec3& p) const {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z &&
               p.z <= hi.z;
    }
    /// Slab test: the parametric overlap [t0, t1] of the ray with the box, clipped to
    /// [0, ray.tMax]; false when they do not overlap.
    bool Intersect(const Ray& ray, float* t0, float* t1) const {
        float a = 0, b = ray.tMax;
        for (int i = 0; i < 3; ++i) {
            float inv = 1.0f / ray.d[i];
            float tn = (lo[i] - ray.o[i]) * inv, tf = (hi[i] - ray.o[i]) * inv;
            if (tn > tf) std::swap(tn, tf);
            a = tn > a ? tn : a;  // NaN-safe: a NaN slab leaves the interval as it is
            b = tf < b ? tf : b;
            if (a > b) return false;
        }
        *t0 = a;
        *t1 = b;
        return true;
    }
};

inline std::ostream& operator<<(std::ostream& os, const AABB& b) {
    return os << "AABB{" << b.lo << " - " << b.hi << "}";
}

}  // namespace mlt
