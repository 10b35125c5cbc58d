#pragma once
/// A ray `o + t d`, t in [0, tMax). `d` need not be unit length unless stated.

#include <ostream>

#include "mlt/core/math.h"
#include "mlt/core/vec.h"

namespace mlt {

struct Ray {
    Vec3 o, d;
    float tMax = kInfinity;
    Ray() = default;
    Ray(const Vec3& o_, const Vec3& d_, float tMax_ = kInfinity)
        : o(o_), d(d_), tMax(tMax_) {}
    Vec3 operator()(float t) const { return o + d * t; }
};

inline std::ostream& operator<<(std::ostream& os, const Ray& r) {
    return os << "Ray{o=" << r.o << " d=" << r.d << " tMax=" << r.tMax << "}";
}

}  // namespace mlt
