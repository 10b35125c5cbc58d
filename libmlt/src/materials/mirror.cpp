#include "mlt/materials/mirror.h"

#include <cmath>
#include <sstream>

#include "mlt/core/error.h"

namespace mlt {

Mirror::Mirror(const RGB& reflectance) : reflectance_(reflectance) {
    MLT_CHECK(reflectance.IsFinite() && !reflectance.HasNegative());
}

RGB Mirror::Eval(const Vec3&, const Vec3&, TransportMode) const { return RGB(0); }

std::optional<BsdfSample> Mirror::Sample(const Vec3& wo, float, Vec2,
                                         TransportMode) const {
    if (wo.z == 0 || reflectance_.IsBlack()) return std::nullopt;
    BsdfSample s;
    s.wi = Vec3(-wo.x, -wo.y, wo.z);
    s.f = reflectance_ / std::abs(wo.z);
    s.pdf = 1;
    s.singular = true;
    return s;
}

float Mirror::Pdf(const Vec3&, const Vec3&, TransportMode) const { return 0; }

std::string Mirror::ToString() const {
    std::ostringstream os;
    os << "Mirror{reflectance=" << reflectance_ << "}";
    return os.str();
}

}  // namespace mlt
