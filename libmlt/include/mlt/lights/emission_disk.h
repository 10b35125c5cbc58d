#pragma once
/// Where infinite lights (sun, environment) start their emitted rays: a disk of the
/// radius of the scene's bounding sphere, perpendicular to the direction of travel and
/// tangent to the sphere on the light's side (pbrt-v3's construction). Every ray of that
/// direction that can meet the scene crosses the disk once.

#include "mlt/core/frame.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

struct EmissionDisk {
    Vec3 center;
    float radius = 1;

    /// Origin of the ray of unit direction `d` through the disk point chosen by `u`.
    Vec3 Origin(const Vec3& d, Vec2 u) const {
        Frame f = Frame::FromZ(d);
        Vec2 q = SampleConcentricDisk(u);
        return center + radius * (f.s * q.x + f.t * q.y) - d * radius;
    }
    /// Area density of Origin on the disk.
    float Pdf() const { return 1.0f / (kPi * radius * radius); }
    /// Whether a ray of unit direction `d` started on the disk passes through `p`: `p`
    /// lies in front of the disk and within its radius of the axis.
    bool Reaches(const Vec3& p, const Vec3& d) const {
        Vec3 o = center - d * radius;
        float t = Dot(p - o, d);
        if (t < -1e-4f * radius) return false;  // rounding of points on the disk itself
        return LengthSquared(p - o - d * t) <= radius * radius * (1 + 1e-5f);
    }
};

}  // namespace mlt
