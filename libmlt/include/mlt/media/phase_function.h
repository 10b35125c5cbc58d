#pragma once
/// Phase functions. Implementations (listed in media/phase_functions.h): Isotropic,
/// HenyeyGreenstein (g), Schlick (k), SchlickMix (convex combination of Schlick lobes,
/// Pauly et al. 2000, section 6). Immutable and thread-safe.
///
/// Directions point away from the scattering point (pbrt): `wo` towards where the
/// light goes (the viewer), `wi` towards where it comes from. The paper's p(theta)
/// takes the angle between the incident and scattered propagation directions, -wi and
/// wo, so cos theta = -dot(wo, wi) here, and g > 0 and k > 0 scatter forward.
/// Every phase function is normalised over the sphere and reciprocal.

#include <memory>
#include <optional>
#include <string>

#include "mlt/core/vec.h"

namespace mlt {

struct PhaseSample {
    Vec3 wi;        ///< unit world direction
    float p = 0;    ///< phase function value p(wo, wi) (1/sr)
    float pdf = 0;  ///< solid-angle density of wi (equals p for exact inversion)
};

class PhaseFunction {
public:
    virtual ~PhaseFunction() = default;
    /// p(wo, wi) in 1/sr; both unit world directions.
    virtual float Eval(const Vec3& wo, const Vec3& wi) const = 0;
    /// Samples wi given wo by inversion of the angular CDF.
    virtual std::optional<PhaseSample> Sample(const Vec3& wo, Vec2 u) const = 0;
    /// Solid-angle density of Sample producing wi.
    virtual float Pdf(const Vec3& wo, const Vec3& wi) const = 0;
    /// Mean cosine of the scattering angle (the asymmetry g).
    virtual float MeanCosine() const = 0;
    virtual std::string ToString() const = 0;
};

using PhasePtr = std::shared_ptr<const PhaseFunction>;

}  // namespace mlt
