#include "mlt/materials/dielectric.h"

#include <cmath>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/core/math.h"
#include "mlt/materials/fresnel.h"

namespace mlt {

Dielectric::Dielectric(float ior, const RGB& tint) : ior_(ior), tint_(tint) {
    MLT_CHECK(std::isfinite(ior) && ior > 0);
    MLT_CHECK(tint.IsFinite() && !tint.HasNegative());
}

RGB Dielectric::Eval(const Vec3&, const Vec3&, TransportMode) const { return RGB(0); }

std::optional<BsdfSample> Dielectric::Sample(const Vec3& wo, float uLobe, Vec2,
                                             TransportMode mode) const {
    if (wo.z == 0 || tint_.IsBlack()) return std::nullopt;
    float reflectance = FresnelDielectric(wo.z, ior_);
    BsdfSample s;
    s.singular = true;
    if (uLobe < reflectance) {
        s.wi = Vec3(-wo.x, -wo.y, wo.z);
        s.f = tint_ * (reflectance / std::abs(wo.z));
        s.pdf = reflectance;
        return s;
    }
    std::optional<Vec3> wt = Refract(wo, Vec3(0, 0, 1), ior_);
    if (!wt || wt->z == 0) return std::nullopt;
    float transmittance = 1 - reflectance;
    s.wi = *wt;
    s.f = tint_ * (transmittance / std::abs(wt->z));
    if (mode == TransportMode::Radiance) {
        float eta = wo.z > 0 ? ior_ : 1 / ior_;
        s.f = s.f / Sqr(eta);
    }
    s.pdf = transmittance;
    s.transmission = true;
    return s;
}

float Dielectric::Pdf(const Vec3&, const Vec3&, TransportMode) const { return 0; }

std::string Dielectric::ToString() const {
    std::ostringstream os;
    os << "Dielectric{ior=" << ior_ << " tint=" << tint_ << "}";
    return os.str();
}

}  // namespace mlt
