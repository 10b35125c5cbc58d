#pragma once
/// Constant radiance arriving from every direction at infinity.

#include "mlt/lights/emission_disk.h"
#include "mlt/lights/light.h"

namespace mlt {

class EnvironmentLight : public Light {
public:
    explicit EnvironmentLight(const RGB& radiance) : L_(radiance) {}
    void Preprocess(const AABB& sceneBounds) override;
    std::optional<LightLiSample> SampleLi(const Vec3& ref, Vec2 u,
                                          float uc) const override;
    float PdfLi(const Vec3&, const Vec3&, const Vec3&, const Vec3&) const override;
    std::optional<LightLeSample> SampleLe(Vec2 uPos, Vec2 uDir, float uc) const override;
    LightLePdf PdfLe(const Ray& ray, const Vec3& n) const override;
    RGB Le(const Vec3&) const override { return L_; }
    RGB Emission(const Vec3&, const Vec3&) const override { return L_; }
    RGB Power() const override;
    bool IsDelta() const override { return false; }
    bool IsInfinite() const override { return true; }
    std::string ToString() const override;

private:
    RGB L_;
    EmissionDisk disk_;
};

}  // namespace mlt
