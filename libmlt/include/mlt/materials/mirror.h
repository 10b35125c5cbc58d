#pragma once
/// Perfect specular reflection (a delta lobe), two-sided.

#include "mlt/materials/bsdf.h"

namespace mlt {

class Mirror final : public Bsdf {
public:
    /// `reflectance`: the fraction of radiance reflected, per channel, in [0, 1].
    explicit Mirror(const RGB& reflectance);

    /// Zero: the lobe is a delta and cannot be evaluated.
    RGB Eval(const Vec3& wo, const Vec3& wi, TransportMode mode) const override;
    /// wi = wo mirrored about the normal; f = reflectance / |cos wi|, pdf = 1.
    std::optional<BsdfSample> Sample(const Vec3& wo, float uLobe, Vec2 u,
                                     TransportMode mode) const override;
    /// Zero: the lobe is a delta.
    float Pdf(const Vec3& wo, const Vec3& wi, TransportMode mode) const override;
    bool IsSingular() const override { return true; }
    bool ChoosesLobe() const override { return false; }
    std::string ToString() const override;

    const RGB& Reflectance() const { return reflectance_; }

private:
    RGB reflectance_;
};

}  // namespace mlt
