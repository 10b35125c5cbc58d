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
#include "mlt/core/ray.h"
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

/// An emitted ray sampled from the light itself (the light subpaths of BDPT).
struct LightLeSample {
    Ray ray;       ///< unit direction of travel; origin on the light, not offset (on the
                   ///< emission disk for infinite lights, see lights/emission_disk.h)
    RGB L;         ///< radiance (area, environment, sun disk), intensity (point, spot) or
                   ///< irradiance (delta sun) carried along the ray
    Vec3 n;        ///< normal at the origin: the surface's (area), ray.d (infinite
                   ///< lights' disk); zero for point and spot lights
    float pdfPos;  ///< area density of the origin; 1 for a point light's delta position
    float pdfDir;  ///< solid-angle density of ray.d; 1 for the delta sun's direction
};

/// Densities of Light::SampleLe producing a given ray.
struct LightLePdf {
    float pdfPos = 0, pdfDir = 0;
};

class Light {
public:
    virtual ~Light() = default;

    /// Called once by the scene builder with the world bounds of all geometry.
    virtual void Preprocess(const AABB& sceneBounds) { (void)sceneBounds; }
    /// Samples a direction towards the light from `ref`, with `u` for the point or
    /// direction and `uc` for a discrete choice (a triangle). Empty when nothing arrives.
    virtual std::optional<LightLiSample> SampleLi(const Vec3& ref, Vec2 u,
                                                  float uc) const = 0;
    /// Solid-angle density of SampleLi from `ref` producing direction `wi` and
    /// reaching the light at `pLight` with normal `nLight` (area lights) — or just
    /// `wi` for infinite lights. Zero for delta lights.
    virtual float PdfLi(const Vec3& ref, const Vec3& wi, const Vec3& pLight,
                        const Vec3& nLight) const = 0;
    /// Samples an emitted ray: `uPos` for the origin, `uDir` for the direction, `uc` for
    /// a discrete choice (a triangle, the side of a two-sided light). Empty when nothing
    /// is emitted. The estimate L |cos| / (pdfPos pdfDir) of the ray has mean Power().
    virtual std::optional<LightLeSample> SampleLe(Vec2 uPos, Vec2 uDir,
                                                  float uc) const = 0;
    /// Densities of SampleLe producing `ray` (unit direction of travel), `n` being the
    /// light's normal at ray.o (area lights). For infinite lights ray.o is any point of
    /// the ray, and pdfPos is zero when no ray from the emission disk passes through it.
    /// Delta parts (a point light's position, the delta sun's direction) are reported as
    /// 1, as in SampleLe: the caller knows that the ray came from the light.
    virtual LightLePdf PdfLe(const Ray& ray, const Vec3& n) const = 0;
    /// What leaves the light along the unit direction of travel `w` (from a point of
    /// normal `n`, area lights): radiance (area, environment, sun disk), intensity
    /// (point, spot) or irradiance (delta sun, whose direction is not checked). The
    /// Le(x0 -> x1) of the path integral (path/measurement.h).
    virtual RGB Emission(const Vec3& n, const Vec3& w) const = 0;
    /// Radiance leaving an emitting surface point with normal `n` in direction `w`
    /// (area lights only; zero otherwise).
    virtual RGB L(const Vec3& n, const Vec3& w) const {
        (void)n;
        (void)w;
        return RGB(0);
    }
    /// Radiance arriving along a ray with direction `dir` that escapes the scene
    /// (infinite lights only; zero otherwise).
    virtual RGB Le(const Vec3& dir) const {
        (void)dir;
        return RGB(0);
    }
    /// Total emitted power (W), for light selection in proportion to power.
    virtual RGB Power() const = 0;
    /// A delta light cannot be hit by a ray: point, spot, and a sun of zero radius.
    virtual bool IsDelta() const = 0;
    /// Infinite lights are reached by rays that leave the scene (environment, sun).
    virtual bool IsInfinite() const { return false; }
    /// The position of a light that is a point (point, spot), whatever it emits
    /// towards a given point; empty for other lights.
    virtual std::optional<Vec3> DeltaPosition() const { return std::nullopt; }
    /// The light's extent in world space: its shape's bounds (area lights), a point
    /// (point, spot); empty for infinite lights.
    virtual AABB Bounds() const {
        const std::optional<Vec3> p = DeltaPosition();
        return p ? AABB(*p, *p) : AABB();
    }
    /// The point of the light that SampleLi(ref, u, uc) reaches from every ref whose
    /// sample exists: the position of a point or spot light, the area-sampled point of
    /// an area light; empty for infinite lights, whose samples depend on ref. Equiangular
    /// sampling aims at it (path/equiangular.h).
    virtual std::optional<Vec3> SamplePoint(Vec2 u, float uc) const {
        (void)u;
        (void)uc;
        return DeltaPosition();
    }
    /// Narrows [t0, t1] of `ray` (unit direction) to a part outside which this light
    /// lights nothing of it, directly: a spot light's cone (the ray's interval inside
    /// it); others leave it whole. False when nothing of it is lit. Equiangular
    /// sampling aims only there.
    virtual bool LitInterval(const Ray& ray, float* t0, float* t1) const {
        (void)ray;
        (void)t0;
        (void)t1;
        return true;
    }
    virtual std::string ToString() const = 0;
};

}  // namespace mlt
