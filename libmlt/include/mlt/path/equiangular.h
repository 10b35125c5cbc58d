#pragma once
/// Equiangular distance sampling towards a point light (Kulla and Fajardo 2012,
/// "Importance Sampling Techniques for Path Tracing in Participating Media", sec. 4):
/// along the ray o + t d, t in [a, b], the density proportional to 1 / |x(t) - c|^2
/// for the light position c cancels the inverse-square singularity of the light's
/// contribution. With Delta = dot(c - o, d) and D = |c - x(Delta)| (unit d),
///   t = Delta + D tan(theta_a + u (theta_b - theta_a)),  theta = atan((t - Delta) / D),
///   pdf(t) = D / ((theta_b - theta_a) (D^2 + (t - Delta)^2)).
/// b may be infinite (theta_b = pi / 2). Degenerate cases (the light on the ray's line,
/// an empty interval) have no sample and density 0 everywhere, consistently.

#include <optional>

#include "mlt/core/ray.h"

namespace mlt {

struct EquiangularSegment {
    Ray ray;             ///< unit direction
    float a = 0, b = 0;  ///< the interval, a < b (b may be infinite)
    Vec3 light;          ///< the light's position c
};

/// One segment's sampler, set up once (two arctangents) for its samples and densities.
class Equiangular {
public:
    /// Empty when degenerate.
    static std::optional<Equiangular> For(const EquiangularSegment& s);
    /// The distance t in [a, b] for u in [0, 1); empty when rounding leaves [a, b].
    std::optional<float> Sample(float u) const;
    /// The density at t (0 outside [a, b]).
    double Pdf(float t) const;
    double Span() const { return thetaB_ - thetaA_; }

private:
    EquiangularSegment s_;
    double delta_ = 0, D_ = 0, thetaA_ = 0, thetaB_ = 0;
};

/// Whether EquiangularSpan(s) >= angle, for 0 < angle < pi / 2 given by its tangent,
/// without trigonometry: with x and y the ends' (t - Delta) / D, theta_b - theta_a =
/// atan2(x - y, 1 + x y). False when degenerate.
bool EquiangularSpanAtLeast(const EquiangularSegment& s, double tanAngle);

/// The distance t in [a, b] for u in [0, 1); empty when degenerate.
std::optional<float> SampleEquiangular(const EquiangularSegment& s, float u);
/// Its density at t (0 outside [a, b] or when degenerate).
double EquiangularPdf(const EquiangularSegment& s, float t);
/// theta_b - theta_a: the angle the interval subtends at the light, in (0, pi]; 0 when
/// degenerate. Small when the light is far from the interval for its length: 1/r^2 =
/// cos^2(theta) / D^2 then hardly varies along it.
double EquiangularSpan(const EquiangularSegment& s);

}  // namespace mlt
