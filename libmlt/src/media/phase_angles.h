#pragma once
// Internal to the phase functions (src/media): the scattering angle in a form that
// stays accurate near both poles, and the direction at a given angle.

#include <algorithm>

#include "mlt/core/frame.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt::phase {

/// 1 - cos theta and 1 + cos theta, cos theta = -dot(wo, wi), as |wo + wi|^2 / 2 and
/// |wo - wi|^2 / 2: accurate near both poles, where 1 + dot(wo, wi) would cancel, and
/// symmetric in wo and wi bit for bit.
struct AngleCosines {
    float oneMinus, onePlus;
};

inline AngleCosines CosinesOf(const Vec3& wo, const Vec3& wi) {
    return {std::min(2.0f, 0.5f * LengthSquared(wo + wi)),
            std::min(2.0f, 0.5f * LengthSquared(wo - wi))};
}

/// The wi at angle theta (given by 1 -+ cos theta) from -wo, at azimuth 2 pi uPhi.
inline Vec3 IncidentDirection(const Vec3& wo, AngleCosines c, float uPhi) {
    float cosTheta = c.oneMinus < 1 ? 1 - c.oneMinus : c.onePlus - 1;
    float sinTheta = SafeSqrt(c.oneMinus * c.onePlus);
    Vec3 local = SphericalDirection(sinTheta, cosTheta, 2 * kPi * uPhi);
    return Frame::FromZ(-wo).ToWorld(local);
}

}  // namespace mlt::phase
