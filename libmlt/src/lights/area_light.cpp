#include "mlt/lights/area_light.h"

#include <sstream>

#include "mlt/core/frame.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

RGB AreaLight::L(const Vec3& n, const Vec3& w) const {
    return (twoSided_ || Dot(n, w) > 0) ? Le_ : RGB(0);
}

std::optional<LightLiSample> AreaLight::SampleLi(const Vec3& ref, Vec2 u,
                                                 float uc) const {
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

// Uniform by area, then cosine-weighted about the emitting side (either side with
// probability 1/2 when two-sided; uc picks the side, then is reused for the triangle).
std::optional<LightLeSample> AreaLight::SampleLe(Vec2 uPos, Vec2 uDir, float uc) const {
    float side = 1, sidePmf = 1;
    if (twoSided_) {
        side = uc < 0.5f ? 1.0f : -1.0f;
        uc = uc < 0.5f ? 2 * uc : 2 * uc - 1;
        sidePmf = 0.5f;
    }
    AreaSample s = shape_->SampleArea(uPos, std::min(uc, kOneMinusEpsilon));
    Vec3 local = SampleCosineHemisphere(uDir);
    if (local.z <= 0) return std::nullopt;
    Vec3 d = Normalize(Frame::FromZ(s.n * side).ToWorld(local));
    float pdfDir = sidePmf * CosineHemispherePdf(local.z);
    return LightLeSample{Ray(s.p, d), Le_, s.n, s.pdfArea, pdfDir};
}

LightLePdf AreaLight::PdfLe(const Ray& ray, const Vec3& n) const {
    float cosTheta = Dot(n, ray.d);
    LightLePdf pdf;
    pdf.pdfPos = 1 / shape_->Area();
    pdf.pdfDir = twoSided_ ? 0.5f * CosineHemispherePdf(std::abs(cosTheta))
                           : CosineHemispherePdf(cosTheta);
    return pdf;
}

RGB AreaLight::Power() const {
    return Le_ * (kPi * shape_->Area() * (twoSided_ ? 2 : 1));
}

std::string AreaLight::ToString() const {
    std::ostringstream os;
    os << "AreaLight{Le=" << Le_ << " area=" << shape_->Area()
       << " twoSided=" << twoSided_ << "}";
    return os.str();
}

}  // namespace mlt
