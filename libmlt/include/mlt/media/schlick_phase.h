#pragma once
/// Schlick's phase function (Blasi, Le Saec and Schlick 1993), a cheap rational
/// stand-in for Henyey-Greenstein used by Pauly et al. 2000 (section 6):
///   p_k(theta) = (1 - k^2) / (4 pi (1 - k cos theta)^2),
/// with cos theta = -dot(wo, wi) (see phase_function.h), so k > 0 scatters forward.
/// Sampled by inversion of its angular CDF in closed form.

#include "mlt/media/phase_function.h"

namespace mlt {

class SchlickPhase final : public PhaseFunction {
public:
    /// `k` in (-1, 1); k = 0 is isotropic. Throws std::logic_error otherwise.
    /// Accurate for |k| up to 0.999 and at k = 0 (no division by k).
    explicit SchlickPhase(float k);

    /// k = 1.55 g - 0.55 g^3: the k whose lobe approximates the shape of
    /// Henyey-Greenstein with parameter g (Blasi et al. 1993). Odd, and within (-1, 1)
    /// only for |g| < 0.938 (it peaks at 1.0017 near g = 0.969), so callers must
    /// clamp beyond. The lobe's mean cosine is not g (0.53 for g = 0.5).
    static float SchlickKFromG(float g) { return 1.55f * g - 0.55f * g * g * g; }

    /// p_k(theta) in 1/sr for unit `wo` and `wi`; symmetric in them bit for bit.
    float Eval(const Vec3& wo, const Vec3& wi) const override;
    /// wi by inversion of the CDF of cos theta (u.x) and a uniform azimuth (u.y).
    /// Never empty; p and pdf are Eval and Pdf at the returned wi.
    std::optional<PhaseSample> Sample(const Vec3& wo, Vec2 u) const override;
    /// Equals Eval: the sampling is exact.
    float Pdf(const Vec3& wo, const Vec3& wi) const override;
    /// The closed form 1/k - (1 - k^2) atanh(k) / k^2 (its series near k = 0),
    /// computed once in the constructor; it is not k.
    float MeanCosine() const override { return meanCosine_; }
    std::string ToString() const override;

    float K() const { return k_; }

private:
    float k_;
    float meanCosine_;
};

}  // namespace mlt
