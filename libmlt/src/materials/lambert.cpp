#include "mlt/materials/lambert.h"

#include <sstream>

#include "mlt/core/error.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

Lambert::Lambert(const RGB& albedo) : albedo_(albedo) {
    MLT_CHECK(albedo.IsFinite() && !albedo.HasNegative());
}

RGB Lambert::Eval(const Vec3& wo, const Vec3& wi, TransportMode) const {
    if (wo.z * wi.z <= 0) return RGB(0);
    return albedo_ * kInvPi;
}

std::optional<BsdfSample> Lambert::Sample(const Vec3& wo, float, Vec2 u,
                                          TransportMode mode) const {
    if (wo.z == 0) return std::nullopt;
    Vec3 wi = SampleCosineHemisphere(u);
    if (wo.z < 0) wi.z = -wi.z;
    float pdf = Pdf(wo, wi, mode);
    if (pdf == 0 || albedo_.IsBlack()) return std::nullopt;
    BsdfSample s;
    s.f = Eval(wo, wi, mode);
    s.wi = wi;
    s.pdf = pdf;
    return s;
}

float Lambert::Pdf(const Vec3& wo, const Vec3& wi, TransportMode) const {
    if (wo.z * wi.z <= 0) return 0;
    return std::abs(wi.z) * kInvPi;
}

std::string Lambert::ToString() const {
    std::ostringstream os;
    os << "Lambert{albedo=" << albedo_ << "}";
    return os.str();
}

}  // namespace mlt
