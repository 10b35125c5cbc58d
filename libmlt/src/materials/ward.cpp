#include "mlt/materials/ward.h"

#include <cmath>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {
namespace {

/// Below this z of the unnormalised half vector (both directions within ~1e-4 of the
/// horizon) the glossy lobe is taken as zero: its f and pdf would overflow.
constexpr float kMinHalfZ = 1e-4f;
/// exp(-x) is below the smallest normal float beyond this.
constexpr float kMaxExponent = 87;

/// `v` mirrored to the z > 0 side when `wo` lies below the surface.
Vec3 ToUpperSide(const Vec3& v, const Vec3& wo) {
    return wo.z < 0 ? Vec3(v.x, v.y, -v.z) : v;
}

}  // namespace

Ward::Ward(const RGB& diffuse, const RGB& specular, float alpha)
    : diffuse_(diffuse), specular_(specular), alpha_(alpha) {
    MLT_CHECK(diffuse.IsFinite() && !diffuse.HasNegative());
    MLT_CHECK(specular.IsFinite() && !specular.HasNegative());
    MLT_CHECK(std::isfinite(alpha) && alpha > 0);
    float yDiffuse = diffuse.Luminance(), ySpecular = specular.Luminance();
    pSpecular_ = yDiffuse + ySpecular > 0 ? ySpecular / (yDiffuse + ySpecular) : 0.5f;
}

float Ward::SpecularTerm(const Vec3& wo, const Vec3& wi) const {
    Vec3 h = wo + wi;
    if (h.z < kMinHalfZ) return 0;
    float exponent = (Sqr(h.x) + Sqr(h.y)) / Sqr(h.z) / Sqr(alpha_);
    if (exponent > kMaxExponent) return 0;
    return Dot(h, h) / (kPi * Sqr(alpha_) * Sqr(Sqr(h.z))) * std::exp(-exponent);
}

float Ward::SpecularPdf(const Vec3& wo, const Vec3& wi) const {
    // Ward's half-vector density exp(-tan^2 / alpha^2) / (pi alpha^2 cos^3), times
    // the reflection Jacobian 1 / (4 wo.h), written for the unnormalised h.
    Vec3 h = wo + wi;
    float woDotH = Dot(wo, h);
    if (h.z < kMinHalfZ || woDotH <= 0) return 0;
    float exponent = (Sqr(h.x) + Sqr(h.y)) / Sqr(h.z) / Sqr(alpha_);
    if (exponent > kMaxExponent) return 0;
    float h2 = Dot(h, h);
    float denominator = 4 * kPi * Sqr(alpha_) * h.z * Sqr(h.z) * woDotH;
    return Sqr(h2) / denominator * std::exp(-exponent);
}

RGB Ward::Eval(const Vec3& wo, const Vec3& wi, TransportMode) const {
    if (wo.z * wi.z <= 0) return RGB(0);
    Vec3 woUp = ToUpperSide(wo, wo), wiUp = ToUpperSide(wi, wo);
    return diffuse_ * kInvPi + specular_ * SpecularTerm(woUp, wiUp);
}

std::optional<BsdfSample> Ward::Sample(const Vec3& wo, float uLobe, Vec2 u,
                                       TransportMode mode) const {
    if (wo.z == 0) return std::nullopt;
    Vec3 woUp = ToUpperSide(wo, wo);
    Vec3 wiUp;
    if (uLobe < pSpecular_) {
        float tan2Theta = -Sqr(alpha_) * std::log1p(-u.x);
        float cosTheta = 1 / std::sqrt(1 + tan2Theta);
        float sinTheta = SafeSqrt(1 - Sqr(cosTheta));
        Vec3 h = SphericalDirection(sinTheta, cosTheta, 2 * kPi * u.y);
        wiUp = Reflect(woUp, h);
    } else {
        wiUp = SampleCosineHemisphere(u);
    }
    BsdfSample s;
    s.wi = ToUpperSide(wiUp, wo);
    s.pdf = Pdf(wo, s.wi, mode);
    s.f = Eval(wo, s.wi, mode);
    if (!(s.pdf > 0) || !std::isfinite(s.pdf) || s.f.IsBlack()) return std::nullopt;
    return s;
}

float Ward::Pdf(const Vec3& wo, const Vec3& wi, TransportMode) const {
    if (wo.z * wi.z <= 0) return 0;
    Vec3 woUp = ToUpperSide(wo, wo), wiUp = ToUpperSide(wi, wo);
    float pdfDiffuse = CosineHemispherePdf(wiUp.z);
    float pdfSpecular = SpecularPdf(woUp, wiUp);
    return (1 - pSpecular_) * pdfDiffuse + pSpecular_ * pdfSpecular;
}

std::string Ward::ToString() const {
    std::ostringstream os;
    os << "Ward{diffuse=" << diffuse_ << " specular=" << specular_ << " alpha=" << alpha_
       << "}";
    return os.str();
}

}  // namespace mlt
