#pragma once
/// Spot light: radiant intensity I inside `falloffAngle` of its axis, fading smoothly
/// (Hermite smoothstep in cos theta) to zero at `coneAngle` (half-angles, degrees).

#include "mlt/lights/light.h"

namespace mlt {

class SpotLight : public Light {
public:
    SpotLight(const Vec3& position, const Vec3& direction, const RGB& intensity,
              float coneAngleDeg, float falloffAngleDeg);
    std::optional<LightLiSample> SampleLi(const Vec3& ref, Vec2 u,
                                          float uc) const override;
    float PdfLi(const Vec3&, const Vec3&, const Vec3&, const Vec3&) const override {
        return 0;
    }
    std::optional<LightLeSample> SampleLe(Vec2 uPos, Vec2 uDir, float uc) const override;
    LightLePdf PdfLe(const Ray& ray, const Vec3& n) const override;
    RGB Emission(const Vec3& n, const Vec3& w) const override {
        (void)n;
        return Intensity(w);
    }
    RGB Power() const override;
    bool IsDelta() const override { return true; }
    std::optional<Vec3> DeltaPosition() const override { return p_; }
    /// The cone is convex (half-angle below 90 degrees): the ray's part inside it is
    /// one interval. A cone of 84 degrees or more leaves the interval whole.
    bool LitInterval(const Ray& ray, float* t0, float* t1) const override;
    std::string ToString() const override;
    /// Intensity towards the unit world direction `w` (leaving the light).
    RGB Intensity(const Vec3& w) const;
    const Vec3& Position() const { return p_; }
    const Vec3& Axis() const { return axis_; }

private:
    Vec3 p_, axis_;
    RGB I_;
    float cosCone_, cosFalloff_;
};

}  // namespace mlt
