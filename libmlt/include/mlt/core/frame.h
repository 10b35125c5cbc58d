#pragma once
/// An orthonormal frame around a unit vector: the local shading space of BSDFs and
/// phase functions, with the z axis along the normal (or the incident direction).

#include <ostream>

#include "mlt/core/vec.h"

namespace mlt {

struct Frame {
    Vec3 s, t, n;

    Frame() : s(1, 0, 0), t(0, 1, 0), n(0, 0, 1) {}
    /// Frame with z = `n` (unit). Branchless basis of Duff et al., JCGT 2017.
    static Frame FromZ(const Vec3& n) {
        float sign = std::copysign(1.0f, n.z);
        float a = -1.0f / (sign + n.z);
        float b = n.x * n.y * a;
        Frame f;
        f.s = Vec3(1 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        f.t = Vec3(b, sign + n.y * n.y * a, -n.y);
        f.n = n;
        return f;
    }
    Vec3 ToLocal(const Vec3& v) const { return {Dot(v, s), Dot(v, t), Dot(v, n)}; }
    Vec3 ToWorld(const Vec3& v) const { return s * v.x + t * v.y + n * v.z; }
};

inline std::ostream& operator<<(std::ostream& os, const Frame& f) {
    return os << "Frame{s=" << f.s << " t=" << f.t << " n=" << f.n << "}";
}

}  // namespace mlt
