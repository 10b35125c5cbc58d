#pragma once
/// Smooth glass: a delta reflection and a delta refraction, chosen in proportion to
/// the Fresnel reflectance. z > 0 is outside (index 1), z < 0 is inside (index `ior`).

#include "mlt/materials/bsdf.h"

namespace mlt {

class Dielectric final : public Bsdf {
public:
    /// `ior` > 0: index of refraction of the inside relative to the outside.
    /// `tint` multiplies both the reflected and the transmitted light (1 = clear).
    explicit Dielectric(float ior, const RGB& tint = RGB(1));

    /// Zero: both lobes are deltas.
    RGB Eval(const Vec3& wo, const Vec3& wi, TransportMode mode) const override;
    /// Reflection with probability F(wo), else refraction (always reflection at total
    /// internal reflection). pdf is the lobe's probability; f = tint * F / |cos wi| or
    /// tint * (1 - F) / |cos wi|, the latter divided by eta^2 in radiance transport,
    /// eta = ior entering from z > 0 and 1 / ior leaving (Veach 1997, section 5.2).
    std::optional<BsdfSample> Sample(const Vec3& wo, float uLobe, Vec2 u,
                                     TransportMode mode) const override;
    /// Zero: both lobes are deltas.
    float Pdf(const Vec3& wo, const Vec3& wi, TransportMode mode) const override;
    bool IsSingular() const override { return true; }
    std::string ToString() const override;

    float Ior() const { return ior_; }
    const RGB& Tint() const { return tint_; }

private:
    float ior_;
    RGB tint_;
};

}  // namespace mlt
