#include "mlt/lights/point_light.h"

#include <sstream>

#include "mlt/core/math.h"

namespace mlt {

std::optional<LightLiSample> PointLight::SampleLi(const Vec3& ref, Vec2, float) const {
    Vec3 d = p_ - ref;
    float dist2 = LengthSquared(d);
    if (dist2 == 0) return std::nullopt;
    float dist = std::sqrt(dist2);
    return LightLiSample{I_ / dist2, d / dist, p_, Vec3(0), dist, 1.0f};
}

RGB PointLight::Power() const { return 4 * kPi * I_; }

std::string PointLight::ToString() const {
    std::ostringstream os;
    os << "PointLight{p=" << p_ << " I=" << I_ << "}";
    return os.str();
}

}  // namespace mlt
