#include "mlt/path/equiangular.h"

#include <cmath>

#include "mlt/core/math.h"

namespace mlt {
namespace {

/// Delta and D of the segment's line; empty when degenerate.
struct Line {
    double delta, D;
};

std::optional<Line> LineOf(const EquiangularSegment& s) {
    if (!(s.b > s.a)) return std::nullopt;
    const Vec3 oc = s.light - s.ray.o;
    const double delta = double(Dot(oc, s.ray.d));
    const double dist2 = double(Dot(oc, oc));
    const double D = std::sqrt(std::max(0.0, dist2 - delta * delta));
    // The light (nearly) on the line: the density would be a spike at Delta.
    if (!(D > 1e-7 * (std::sqrt(dist2) + 1e-30))) return std::nullopt;
    return Line{delta, D};
}

}  // namespace

std::optional<Equiangular> Equiangular::For(const EquiangularSegment& s) {
    const std::optional<Line> line = LineOf(s);
    if (!line) return std::nullopt;
    Equiangular e;
    e.s_ = s;
    e.delta_ = line->delta;
    e.D_ = line->D;
    e.thetaA_ = std::atan((double(s.a) - line->delta) / line->D);
    e.thetaB_ = std::isinf(s.b) ? 1.5707963267948966
                                : std::atan((double(s.b) - line->delta) / line->D);
    if (!(e.thetaB_ > e.thetaA_)) return std::nullopt;
    return e;
}

std::optional<float> Equiangular::Sample(float u) const {
    const double theta = thetaA_ + double(u) * (thetaB_ - thetaA_);
    const float t = float(delta_ + D_ * std::tan(theta));
    if (!(t >= s_.a && t <= s_.b) || !std::isfinite(t)) return std::nullopt;
    return t;
}

double Equiangular::Pdf(float t) const {
    if (!(t >= s_.a && t <= s_.b)) return 0;
    const double x = double(t) - delta_;
    return D_ / ((thetaB_ - thetaA_) * (D_ * D_ + x * x));
}

bool EquiangularSpanAtLeast(const EquiangularSegment& s, double tanAngle) {
    const std::optional<Line> line = LineOf(s);
    if (!line) return false;
    const double y = (double(s.a) - line->delta) / line->D;
    // theta_b = pi / 2: the span is at least the angle where theta_a <= pi / 2 - angle.
    if (std::isinf(s.b)) return y * tanAngle <= 1;
    const double x = (double(s.b) - line->delta) / line->D;
    const double cosine = 1 + x * y;  // the span's cosine, over cos(theta_a) cos(theta_b)
    if (cosine <= 0) return true;     // at least a right angle (x > y)
    return x - y >= tanAngle * cosine;
}

std::optional<float> SampleEquiangular(const EquiangularSegment& s, float u) {
    const std::optional<Equiangular> e = Equiangular::For(s);
    return e ? e->Sample(u) : std::nullopt;
}

double EquiangularPdf(const EquiangularSegment& s, float t) {
    if (!(t >= s.a && t <= s.b)) return 0;
    const std::optional<Equiangular> e = Equiangular::For(s);
    return e ? e->Pdf(t) : 0.0;
}

double EquiangularSpan(const EquiangularSegment& s) {
    const std::optional<Equiangular> e = Equiangular::For(s);
    return e ? e->Span() : 0.0;
}

}  // namespace mlt
