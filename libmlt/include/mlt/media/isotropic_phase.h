#pragma once
/// The isotropic phase function p = 1 / (4 pi), sampled uniformly over the sphere.

#include "mlt/media/phase_function.h"

namespace mlt {

class IsotropicPhase final : public PhaseFunction {
public:
    IsotropicPhase() = default;

    /// 1 / (4 pi) for every pair of directions.
    float Eval(const Vec3& wo, const Vec3& wi) const override;
    /// A uniform direction on the sphere; `wo` is unused. Never empty.
    std::optional<PhaseSample> Sample(const Vec3& wo, Vec2 u) const override;
    /// 1 / (4 pi).
    float Pdf(const Vec3& wo, const Vec3& wi) const override;
    /// 0.
    float MeanCosine() const override { return 0; }
    std::string ToString() const override { return "IsotropicPhase{}"; }
};

}  // namespace mlt
