#include "mlt/lights/point_light.h"

#include <sstream>

#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

std::optional<LightLiSample> PointLight::SampleLi(const Vec3& ref, Vec2, float) const {
    Vec3 d = p_ - ref;
    float dist2 = LengthSquared(d);
    if (dist2 == 0) return std::nullopt;
    float dist = std::sqrt(dist2);
    return LightLiSample{I_ / dist2, d / dist, p_, Vec3(0), dist, 1.0f};
}

std::optional<LightLeSample> PointLight::SampleLe(Vec2, Vec2 uDir, float) const {
    Vec3 d = SampleUniformSphere(uDir);
    return LightLeSample{Ray(p_, d), I_, Vec3(0), 1.0f, UniformSpherePdf()};
}

LightLePdf PointLight::PdfLe(const Ray&, const Vec3&) const {
    return LightLePdf{1.0f, UniformSpherePdf()};
}

RGB PointLight::Power() const { return 4 * kPi * I_; }

std::string PointLight::ToString() const {
    std::ostringstream os;
    os << "PointLight{p=" << p_ << " I=" << I_ << "}";
    return os.str();
}

}  // namespace mlt
