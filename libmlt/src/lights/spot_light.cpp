#include "mlt/lights/spot_light.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "mlt/core/frame.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

SpotLight::SpotLight(const Vec3& position, const Vec3& direction, const RGB& intensity,
                     float coneAngleDeg, float falloffAngleDeg)
    : p_(position), axis_(Normalize(direction)), I_(intensity) {
    cosCone_ = std::cos(Radians(coneAngleDeg));
    cosFalloff_ = std::cos(Radians(std::min(falloffAngleDeg, coneAngleDeg)));
}

RGB SpotLight::Intensity(const Vec3& w) const {
    return I_ * SmoothStep(Dot(w, axis_), cosCone_, cosFalloff_);
}

bool SpotLight::LitInterval(const Ray& ray, float* t0, float* t1) const {
    // x(t) = o + t d is lit only where h(t) = (x - p).a >= c |x - p| (Intensity is 0
    // outside the cone; c a little below cos(cone) for rounding): h >= 0 and
    // q(t) = h^2 - c^2 |x - p|^2 = A t^2 + B t + C >= 0, with w = o - p,
    // A = (d.a)^2 - c^2, B = 2 ((w.a)(d.a) - c^2 (w.d)), C = (w.a)^2 - c^2 |w|^2.
    const double c = double(cosCone_) - 1e-5;
    if (c < 0.1) return *t1 >= *t0;
    const Vec3 w = ray.o - p_;
    const double wa = Dot(w, axis_), da = Dot(ray.d, axis_), wd = Dot(w, ray.d);
    const double c2 = c * c;
    const double A = da * da - c2, B = 2 * (wa * da - c2 * wd),
                 C = wa * wa - c2 * double(Dot(w, w));
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    // h >= 0: a half-line (or all, or nothing, when d is across the axis).
    if (da > 0)
        lo = -wa / da;
    else if (da < 0)
        hi = -wa / da;
    else if (wa < 0)
        return false;
    const double disc = B * B - 4 * A * C;
    if (std::abs(A) < 1e-12) {
        // q is linear: B t + C >= 0.
        if (B > 0)
            lo = std::max(lo, -C / B);
        else if (B < 0)
            hi = std::min(hi, -C / B);
        else if (C < 0)
            return false;
    } else if (disc < 0) {
        if (A < 0) return false;  // q < 0 everywhere
    } else {
        const double s = std::sqrt(disc);
        // Roots without cancellation (Numerical Recipes 5.6).
        const double k = -0.5 * (B + std::copysign(s, B));
        double r1 = k / A, r2 = k != 0 ? C / k : r1;
        if (r1 > r2) std::swap(r1, r2);
        if (A < 0) {  // between the roots
            lo = std::max(lo, r1);
            hi = std::min(hi, r2);
        } else if (da > 0) {  // beyond the root on the lit nappe's side
            lo = std::max(lo, r2);
        } else {
            hi = std::min(hi, r1);
        }
    }
    lo = std::max(lo, double(*t0));
    hi = std::min(hi, double(*t1));
    if (!(hi >= lo)) return false;
    *t0 = float(lo);
    *t1 = float(hi);
    return true;
}

std::optional<LightLiSample> SpotLight::SampleLi(const Vec3& ref, Vec2, float) const {
    Vec3 d = p_ - ref;
    float dist2 = LengthSquared(d);
    if (dist2 == 0) return std::nullopt;
    float dist = std::sqrt(dist2);
    Vec3 wi = d / dist;
    RGB L = Intensity(-wi) / dist2;
    if (L.IsBlack()) return std::nullopt;
    return LightLiSample{L, wi, p_, Vec3(0), dist, 1.0f};
}

// Uniform in the outer cone; the smoothstep fall-off is left to the weight I(d) / pdf.
std::optional<LightLeSample> SpotLight::SampleLe(Vec2, Vec2 uDir, float) const {
    Vec3 d = Normalize(Frame::FromZ(axis_).ToWorld(SampleUniformCone(uDir, cosCone_)));
    RGB I = Intensity(d);
    if (I.IsBlack()) return std::nullopt;
    return LightLeSample{Ray(p_, d), I, Vec3(0), 1.0f, UniformConePdf(cosCone_)};
}

LightLePdf SpotLight::PdfLe(const Ray& ray, const Vec3&) const {
    return LightLePdf{1.0f,
                      Dot(ray.d, axis_) >= cosCone_ ? UniformConePdf(cosCone_) : 0.0f};
}

RGB SpotLight::Power() const {
    // Integral of the intensity over the sphere: full inside the falloff cone, and the
    // smoothstep ramp between the cones integrates to half the ring's solid angle.
    return I_ * (2 * kPi * ((1 - cosFalloff_) + (cosFalloff_ - cosCone_) / 2));
}

std::string SpotLight::ToString() const {
    std::ostringstream os;
    os << "SpotLight{p=" << p_ << " axis=" << axis_ << " I=" << I_
       << " cosCone=" << cosCone_ << " cosFalloff=" << cosFalloff_ << "}";
    return os.str();
}

}  // namespace mlt
