#include "mlt/lights/sun_light.h"

#include <sstream>

#include "mlt/core/frame.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

SunLight::SunLight(const Vec3& direction, const RGB& irradiance, float angularRadiusDeg)
    : toSun_(-Normalize(direction)), E_(irradiance) {
    cosThetaMax_ = angularRadiusDeg > 0 ? std::cos(Radians(angularRadiusDeg)) : 1.0f;
    // A disk of constant radiance L seen within theta_max gives, on a plane facing it,
    // E = integral of L cos over the cone = L pi sin^2 theta_max.
    float sin2 = 1 - cosThetaMax_ * cosThetaMax_;
    L_ = IsDelta() ? RGB(0) : E_ / (kPi * sin2);
}

void SunLight::Preprocess(const AABB& b) {
    sceneCenter_ = b.Center();
    sceneRadius_ = std::max(1e-6f, Length(b.Extent()) * 0.5f);
}

std::optional<LightLiSample> SunLight::SampleLi(const Vec3& ref, Vec2 u, float) const {
    Vec3 wi = toSun_;
    float pdf = 1;
    RGB L = E_;
    if (!IsDelta()) {
        wi = Frame::FromZ(toSun_).ToWorld(SampleUniformCone(u, cosThetaMax_));
        pdf = UniformConePdf(cosThetaMax_);
        L = L_;
    }
    Vec3 pFar = ref + wi * (2 * sceneRadius_ + Length(ref - sceneCenter_));
    return LightLiSample{L, wi, pFar, Vec3(0), kInfinity, pdf};
}

float SunLight::PdfLi(const Vec3&, const Vec3& wi, const Vec3&, const Vec3&) const {
    if (IsDelta() || Dot(wi, toSun_) < cosThetaMax_) return 0;
    return UniformConePdf(cosThetaMax_);
}

RGB SunLight::Le(const Vec3& dir) const {
    if (IsDelta() || Dot(dir, toSun_) < cosThetaMax_) return RGB(0);
    return L_;
}

RGB SunLight::Power() const { return E_ * (kPi * sceneRadius_ * sceneRadius_); }

std::string SunLight::ToString() const {
    std::ostringstream os;
    os << "SunLight{toSun=" << toSun_ << " E=" << E_ << " cosThetaMax=" << cosThetaMax_ << "}";
    return os.str();
}

}  // namespace mlt
