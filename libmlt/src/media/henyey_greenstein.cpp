#include "mlt/media/henyey_greenstein.h"

#include <sstream>

#include "mlt/core/error.h"
#include "mlt/core/frame.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"
#include "phase_angles.h"

namespace mlt {
namespace {

using phase::AngleCosines;
using phase::CosinesOf;
using phase::IncidentDirection;

}  // namespace

HenyeyGreenstein::HenyeyGreenstein(float g) : g_(g) {
    MLT_CHECK(std::isfinite(g) && g > -1 && g < 1);
}

float HenyeyGreenstein::Eval(const Vec3& wo, const Vec3& wi) const {
    // 1 + g^2 - 2 g cos theta as a sum of non-negative terms: (1 - g)^2 + 2 g (1 - cos)
    // for g >= 0, (1 + g)^2 + 2 |g| (1 + cos) for g < 0.
    AngleCosines c = CosinesOf(wo, wi);
    float denominator =
        g_ >= 0 ? Sqr(1 - g_) + 2 * g_ * c.oneMinus : Sqr(1 + g_) - 2 * g_ * c.onePlus;
    return kInv4Pi * (1 - g_) * (1 + g_) / (denominator * std::sqrt(denominator));
}

std::optional<PhaseSample> HenyeyGreenstein::Sample(const Vec3& wo, Vec2 u) const {
    // The CDF of mu = cos theta, F(mu) = (1 - g^2) / (2 g) ((1 + g^2 - 2 g mu)^(-1/2) -
    // 1 / (1 + g)), inverts to mu = (1 + g^2 - ((1 - g^2) / D)^2) / (2 g) with
    // D = 1 - g + 2 g u. Expanded, the factor g cancels and
    //   1 - mu = 2 (1 - g)^2 (1 - u) (1 + g u) / D^2,
    //   1 + mu = 2 (1 + g)^2 u (1 - g + g u) / D^2,
    // exact at g = 0 (mu = 2 u - 1). Every factor is written as a sum of non-negative
    // terms, so nothing cancels as |g| -> 1.
    float g = g_, v = u.x, vc = 1 - u.x;
    float d = g >= 0 ? (1 - g) + 2 * g * v : (1 + g) - 2 * g * vc;
    float onePlusGu = g >= 0 ? 1 + g * v : (1 + g) - g * vc;
    float oneMinusGPlusGu = g >= 0 ? (1 - g) + g * v : 1 - g * vc;
    float invD2 = 1 / Sqr(d);
    AngleCosines c{2 * Sqr(1 - g) * vc * onePlusGu * invD2,
                   2 * Sqr(1 + g) * v * oneMinusGPlusGu * invD2};
    PhaseSample s;
    s.wi = IncidentDirection(wo, c, u.y);
    s.p = Eval(wo, s.wi);
    s.pdf = s.p;
    return s;
}

float HenyeyGreenstein::Pdf(const Vec3& wo, const Vec3& wi) const { return Eval(wo, wi); }

std::string HenyeyGreenstein::ToString() const {
    std::ostringstream os;
    os << "HenyeyGreenstein{g=" << g_ << "}";
    return os.str();
}

}  // namespace mlt
