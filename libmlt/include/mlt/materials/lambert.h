#pragma once
/// Ideal diffuse reflection, two-sided, with cosine-weighted sampling.

#include "mlt/materials/bsdf.h"

namespace mlt {

class Lambert final : public Bsdf {
public:
    /// `albedo`: directional-hemispherical reflectance per channel, in [0, 1].
    explicit Lambert(const RGB& albedo);

    /// albedo / pi when wo and wi lie on the same side, else zero.
    RGB Eval(const Vec3& wo, const Vec3& wi, TransportMode mode) const override;
    /// Cosine-weighted wi on the side of wo; `uLobe` is unused.
    std::optional<BsdfSample> Sample(const Vec3& wo, float uLobe, Vec2 u,
                                     TransportMode mode) const override;
    /// |cos wi| / pi on the side of wo, else zero.
    float Pdf(const Vec3& wo, const Vec3& wi, TransportMode mode) const override;
    bool IsSingular() const override { return false; }
    bool ChoosesLobe() const override { return false; }
    std::string ToString() const override;

    const RGB& Albedo() const { return albedo_; }

private:
    RGB albedo_;
};

}  // namespace mlt
