#pragma once
/// The Henyey-Greenstein phase function (Henyey and Greenstein 1941),
///   p(theta) = (1 - g^2) / (4 pi (1 + g^2 - 2 g cos theta)^(3/2)),
/// with cos theta = -dot(wo, wi) (see phase_function.h), so g > 0 scatters forward.
/// Sampled by inversion of its angular CDF in closed form.

#include "mlt/media/phase_function.h"

namespace mlt {

class HenyeyGreenstein final : public PhaseFunction {
public:
    /// `g` in (-1, 1) is the mean cosine; g = 0 is isotropic. Throws std::logic_error
    /// otherwise. Accurate for |g| up to 0.999 and at g = 0 (no division by g).
    explicit HenyeyGreenstein(float g);

    /// p(theta) in 1/sr for unit `wo` and `wi`; symmetric in them bit for bit.
    float Eval(const Vec3& wo, const Vec3& wi) const override;
    /// wi by inversion of the CDF of cos theta (u.x) and a uniform azimuth (u.y).
    /// Never empty; p and pdf are Eval and Pdf at the returned wi.
    std::optional<PhaseSample> Sample(const Vec3& wo, Vec2 u) const override;
    /// Equals Eval: the sampling is exact.
    float Pdf(const Vec3& wo, const Vec3& wi) const override;
    /// g.
    float MeanCosine() const override { return g_; }
    std::string ToString() const override;

    float G() const { return g_; }

private:
    float g_;
};

}  // namespace mlt
