#pragma once
/// Affine transforms as 4x4 row-major matrices (points are columns: p' = M p).
/// Built in double so that chains of scene transforms stay exact enough.

#include <array>
#include <ostream>

#include "mlt/core/vec.h"

namespace mlt {

class Transform {
public:
    Transform();  // identity
    /// From 16 row-major values. Throws std::invalid_argument if it is singular.
    explicit Transform(const std::array<double, 16>& rowMajor);

    static Transform Translate(const Vec3& t);
    static Transform Scale(const Vec3& s);
    /// Rotation by `degrees` about a coordinate axis (0 = x, 1 = y, 2 = z),
    /// counter-clockwise looking down the axis towards the origin.
    static Transform RotateAxis(int axis, double degrees);

    Transform operator*(const Transform& rhs) const;  // apply rhs first
    Transform Inverse() const;
    bool IsIdentity() const;

    Vec3 ApplyPoint(const Vec3& p) const;
    Vec3 ApplyVector(const Vec3& v) const;
    /// Normals transform by the inverse transpose; the result is not normalised.
    Vec3 ApplyNormal(const Vec3& n) const;
    /// Whether the transform flips handedness (negative determinant).
    bool SwapsHandedness() const;

    double m(int r, int c) const { return m_[r * 4 + c]; }

private:
    std::array<double, 16> m_, inv_;
};

std::ostream& operator<<(std::ostream& os, const Transform& t);

}  // namespace mlt
