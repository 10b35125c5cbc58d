#pragma once
/// Distant light of irradiance E on a plane perpendicular to its `direction` (the
/// direction light travels). With angular radius 0 it is a delta direction; otherwise
/// a disk of constant radiance L = E / (pi sin^2 theta_max) seen in a cone.

#include "mlt/lights/emission_disk.h"
#include "mlt/lights/light.h"

namespace mlt {

class SunLight : public Light {
public:
    SunLight(const Vec3& direction, const RGB& irradiance, float angularRadiusDeg);
    void Preprocess(const AABB& sceneBounds) override;
    std::optional<LightLiSample> SampleLi(const Vec3& ref, Vec2 u,
                                          float uc) const override;
    float PdfLi(const Vec3& ref, const Vec3& wi, const Vec3&, const Vec3&) const override;
    std::optional<LightLeSample> SampleLe(Vec2 uPos, Vec2 uDir, float uc) const override;
    LightLePdf PdfLe(const Ray& ray, const Vec3& n) const override;
    RGB Le(const Vec3& dir) const override;
    RGB Emission(const Vec3& n, const Vec3& w) const override {
        (void)n;
        return IsDelta() ? E_ : Le(-w);
    }
    RGB Power() const override;
    bool IsDelta() const override { return cosThetaMax_ >= 1; }
    bool IsInfinite() const override { return true; }
    std::string ToString() const override;
    /// Unit direction towards the sun.
    const Vec3& ToSun() const { return toSun_; }

private:
    Vec3 toSun_;
    RGB E_, L_;
    float cosThetaMax_;
    EmissionDisk disk_;
};

}  // namespace mlt
