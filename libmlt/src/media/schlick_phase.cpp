#include "mlt/media/schlick_phase.h"

#include <cmath>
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

/// Below this |k| the mean cosine is summed as a series: the closed form cancels.
constexpr double kSeriesBelow = 0.05;

/// E[mu] = 2 pi int_{-1}^{1} mu p_k(mu) dmu. With s = 1 - k mu it is (1 - k^2) / (2 k^2)
/// times int_{1-k}^{1+k} (1/s^2 - 1/s) ds, whence 1/k - (1 - k^2) atanh(k) / k^2; near
/// k = 0 that cancels, and its series sum_m 2 k^(2m+1) / ((2m+1) (2m+3)) = 2k/3 +
/// 2k^3/15 + ... is summed instead (8 terms: the remainder is below 1e-20).
double SchlickMeanCosine(double k) {
    if (std::abs(k) >= kSeriesBelow) return 1 / k - (1 - k * k) * std::atanh(k) / (k * k);
    double sum = 0, power = k;
    for (int m = 0; m < 8; ++m, power *= k * k)
        sum += 2 * power / ((2 * m + 1) * (2 * m + 3));
    return sum;
}

}  // namespace

SchlickPhase::SchlickPhase(float k) : k_(k) {
    MLT_CHECK(std::isfinite(k) && k > -1 && k < 1);
    meanCosine_ = float(SchlickMeanCosine(k));
}

float SchlickPhase::Eval(const Vec3& wo, const Vec3& wi) const {
    // 1 - k cos theta as a sum of non-negative terms: (1 - k) + k (1 - cos) for k >= 0,
    // (1 + k) + |k| (1 + cos) for k < 0.
    AngleCosines c = CosinesOf(wo, wi);
    float denominator = k_ >= 0 ? (1 - k_) + k_ * c.oneMinus : (1 + k_) - k_ * c.onePlus;
    return kInv4Pi * (1 - k_) * (1 + k_) / Sqr(denominator);
}

std::optional<PhaseSample> SchlickPhase::Sample(const Vec3& wo, Vec2 u) const {
    // The density of mu = cos theta is (1 - k^2) / (2 (1 - k mu)^2), its CDF
    // F(mu) = (1 - k) (1 + mu) / (2 (1 - k mu)), and F(mu) = u solves to the Moebius map
    // mu = (2u - 1 + k) / (1 - k + 2 k u). With D = 1 - k + 2 k u,
    //   1 - mu = 2 (1 - k) (1 - u) / D,   1 + mu = 2 (1 + k) u / D,
    // exact at k = 0 (mu = 2u - 1), and D is a sum of non-negative terms for either sign.
    float k = k_, v = u.x, vc = 1 - u.x;
    float d = k >= 0 ? (1 - k) + 2 * k * v : (1 + k) - 2 * k * vc;
    AngleCosines c{2 * (1 - k) * vc / d, 2 * (1 + k) * v / d};
    PhaseSample s;
    s.wi = IncidentDirection(wo, c, u.y);
    s.p = Eval(wo, s.wi);
    s.pdf = s.p;
    return s;
}

float SchlickPhase::Pdf(const Vec3& wo, const Vec3& wi) const { return Eval(wo, wi); }

std::string SchlickPhase::ToString() const {
    std::ostringstream os;
    os << "SchlickPhase{k=" << k_ << "}";
    return os.str();
}

}  // namespace mlt
