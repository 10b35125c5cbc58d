#include "mlt/lights/spot_light.h"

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
