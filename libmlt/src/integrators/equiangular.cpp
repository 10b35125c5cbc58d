#include "mlt/integrators/equiangular.h"

#include <cmath>

#include "mlt/core/math.h"

namespace mlt {
namespace {

/// Delta, D and the angles of the interval's ends, in double.
struct Frame1D {
    double delta, D, thetaA, thetaB;
};

std::optional<Frame1D> Setup(const EquiangularSegment& s) {
    if (!(s.b > s.a)) return std::nullopt;
    const Vec3 oc = s.light - s.ray.o;
    const double delta = double(Dot(oc, s.ray.d));
    const double dist2 = double(Dot(oc, oc));
    const double D = std::sqrt(std::max(0.0, dist2 - delta * delta));
    // The light (nearly) on the line: the density would be a spike at Delta.
    if (!(D > 1e-7 * (std::sqrt(dist2) + 1e-30))) return std::nullopt;
    Frame1D f{
        delta, D, std::atan((double(s.a) - delta) / D),
        std::isinf(s.b) ? 1.5707963267948966 : std::atan((double(s.b) - delta) / D)};
    if (!(f.thetaB > f.thetaA)) return std::nullopt;
    return f;
}

}  // namespace

std::optional<float> SampleEquiangular(const EquiangularSegment& s, float u) {
    std::optional<Frame1D> f = Setup(s);
    if (!f) return std::nullopt;
    const double theta = f->thetaA + double(u) * (f->thetaB - f->thetaA);
    const float t = float(f->delta + f->D * std::tan(theta));
    if (!(t >= s.a && t <= s.b) || !std::isfinite(t)) return std::nullopt;
    return t;
}

double EquiangularPdf(const EquiangularSegment& s, float t) {
    if (!(t >= s.a && t <= s.b)) return 0;
    std::optional<Frame1D> f = Setup(s);
    if (!f) return 0;
    const double x = double(t) - f->delta;
    return f->D / ((f->thetaB - f->thetaA) * (f->D * f->D + x * x));
}

double EquiangularSpan(const EquiangularSegment& s) {
    std::optional<Frame1D> f = Setup(s);
    return f ? f->thetaB - f->thetaA : 0.0;
}

}  // namespace mlt
