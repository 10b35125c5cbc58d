#pragma once
/// The light interface. Implementations (listed in lights/lights.h): AreaLight (an
/// emissive shape), PointLight, SpotLight, SunLight (directional, optional angular
/// radius), EnvironmentLight (constant radiance). Lights are immutable and thread-safe
/// after Preprocess.
///
/// Units: radiance for area and environment lights, radiant intensity (W/sr) for
/// point and spot, irradiance on a plane perpendicular to the sun's direction.

#include <optional>
#include <string>

#include "mlt/core/aabb.h"
#include "mlt/core/spectrum.h"
#include "mlt/core/vec.h"

namespace mlt {

/// Incident light sampled from a reference point.
struct LightLiSample {
    RGB L;           ///< radiance arriving at the reference point (intensity / d^2 for
                     ///< point lights), before visibility
    Vec3 wi;         ///< unit direction from the reference point towards the light
    Vec3 pLight;     ///< point on the light (far away along wi for infinite lights)
    Vec3 nLight;     ///< normal at pLight; zero for point-like and infinite lights
    float distance;  ///< to pLight; infinity for infinite lights
    float pdf;       ///< solid angle density at the reference point; 1 for delta lights
};

class Light {
public:
    virtual ~Light() = default;

    /// Called once by the scene builder with the world bounds of all geometry.
    virtual void Preprocess(const AABB& sceneBounds) { (void)sceneBounds; }
    /// Samples a direction towards the light from `ref`, with `u` for the point or
    /// direction and `uc` for a discrete choice (a triangle). Empty when nothing arrives.
    virtual std::optional<LightLiSample> SampleLi(const Vec3& ref, Vec2 u, float uc) const = 0;
    /// Solid-angle density of SampleLi from `ref` producing direction `wi` and
    /// reaching the light at `pLight` with normal `nLight` (area lights) — or just
    /// `wi` for infinite lights. Zero for delta lights.
    virtual float PdfLi(const Vec3& ref, const Vec3& wi, const Vec3& pLight,
                        const Vec3& nLight) const = 0;
    /// Radiance leaving an emitting surface point with normal `n` in direction `w`
    /// (area lights only; zero otherwise).
    virtual RGB L(const Vec3& n, const Vec3& w) const { (void)n; (void)w; return RGB(0); }
    /// Radiance arriving along a ray with direction `dir` that escapes the scene
    /// (infinite lights only; zero otherwise).
    virtual RGB Le(const Vec3& dir) const { (void)dir; return RGB(0); }
    /// Total emitted power (W), for light selection in proportion to power.
    virtual RGB Power() const = 0;
    /// A delta light cannot be hit by a ray: point, spot, and a sun of zero radius.
    virtual bool IsDelta() const = 0;
    /// Infinite lights are reached by rays that leave the scene (environment, sun).
    virtual bool IsInfinite() const { return false; }
    virtual std::string ToString() const = 0;
};

}  // namespace mlt
