#pragma once
/// The BSDF interface. Implementations (one file each, listed in materials/materials.h):
/// Lambert, Ward (isotropic, energy-bounded), Mirror, Dielectric.
///
/// All directions are in the local shading frame (z = the surface normal as the shape
/// defines it, pointing outwards) and point away from the surface (wo towards the
/// viewer in radiance transport, wi towards the light). Opaque BSDFs are two-sided:
/// they reflect on whichever side wo lies. Dielectrics treat z > 0 as outside.
/// BSDFs are immutable and thread-safe.

#include <memory>
#include <optional>
#include <string>

#include "mlt/core/spectrum.h"
#include "mlt/core/vec.h"

namespace mlt {

/// Which quantity a path carries: radiance (from the camera) or importance (from a
/// light). Refraction scales radiance by 1/eta^2 but not importance (Veach 1997, 5.2).
enum class TransportMode { Radiance, Importance };

struct BsdfSample {
    RGB f;          ///< BSDF value; for a singular lobe its weight / |cos wi|
    Vec3 wi;        ///< sampled direction, local frame, unit length
    float pdf = 0;  ///< solid-angle density; for a singular lobe the lobe's probability
    bool singular = false;
    bool transmission = false;
};

class Bsdf {
public:
    virtual ~Bsdf() = default;
    /// f(wo, wi), without the cosine. Zero for singular lobes.
    virtual RGB Eval(const Vec3& wo, const Vec3& wi, TransportMode mode) const = 0;
    /// Samples wi given wo; `uLobe` picks a lobe, `u` the direction. Empty when the
    /// sample carries no energy (wo grazing, below the surface of an opaque BSDF, ...).
    virtual std::optional<BsdfSample> Sample(const Vec3& wo, float uLobe, Vec2 u,
                                             TransportMode mode) const = 0;
    /// Solid-angle density of Sample producing wi from wo; zero for singular lobes.
    virtual float Pdf(const Vec3& wo, const Vec3& wi, TransportMode mode) const = 0;
    /// True when every lobe is a delta (mirror, glass): no light sampling there.
    virtual bool IsSingular() const = 0;
    /// False when Sample ignores `uLobe` (one lobe): the walk then draws no number for
    /// it.
    virtual bool ChoosesLobe() const { return true; }
    virtual std::string ToString() const = 0;
};

using BsdfPtr = std::shared_ptr<const Bsdf>;

}  // namespace mlt
