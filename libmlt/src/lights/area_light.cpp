#include "mlt/lights/area_light.h"

#include <sstream>

#include "mlt/core/math.h"

namespace mlt {

RGB AreaLight::L(const Vec3& n, const Vec3& w) const {
    return (twoSided_ || Dot(n, w) > 0) ? Le_ : RGB(0);
}

std::optional<LightLiSample> AreaLight::SampleLi(const Vec3& ref, Vec2 u, float uc) const {
    AreaSample s = shape_->SampleArea(u, uc);
    Vec3 d = s.p - ref;
    float dist2 = LengthSquared(d);
    if (dist2 == 0) return std::nullopt;
    float dist = std::sqrt(dist2);
    Vec3 wi = d / dist;
    float cosLight = AbsDot(s.n, wi);
    if (cosLight == 0) return std::nullopt;
    RGB Le = L(s.n, -wi);
    if (Le.IsBlack()) return std::nullopt;
    // Area density to solid angle at ref: p_w = p_A d^2 / |cos theta_light|.
    float pdf = s.pdfArea * dist2 / cosLight;
    if (!std::isfinite(pdf)) return std::nullopt;
    return LightLiSample{Le, wi, s.p, s.n, dist, pdf};
}

float AreaLight::PdfLi(const Vec3& ref, const Vec3& wi, const Vec3& pLight,
                       const Vec3& nLight) const {
    float cosLight = AbsDot(nLight, wi);
    if (cosLight == 0) return 0;
    return DistanceSquared(ref, pLight) / (shape_->Area() * cosLight);
}

RGB AreaLight::Power() const { return Le_ * (kPi * shape_->Area() * (twoSided_ ? 2 : 1)); }

std::string AreaLight::ToString() const {
    std::ostringstream os;
    os << "AreaLight{Le=" << Le_ << " area=" << shape_->Area()
       << " twoSided=" << twoSided_ << "}";
    return os.str();
}

}  // namespace mlt
