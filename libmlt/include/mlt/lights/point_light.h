#pragma once
/// Isotropic point light of radiant intensity I (W/sr).

#include "mlt/lights/light.h"

namespace mlt {

class PointLight : public Light {
public:
    PointLight(const Vec3& position, const RGB& intensity)
        : p_(position), I_(intensity) {}
    std::optional<LightLiSample> SampleLi(const Vec3& ref, Vec2 u,
                                          float uc) const override;
    float PdfLi(const Vec3&, const Vec3&, const Vec3&, const Vec3&) const override {
        return 0;
    }
    std::optional<LightLeSample> SampleLe(Vec2 uPos, Vec2 uDir, float uc) const override;
    LightLePdf PdfLe(const Ray& ray, const Vec3& n) const override;
    RGB Emission(const Vec3& n, const Vec3& w) const override {
        (void)n;
        (void)w;
        return I_;
    }
    RGB Power() const override;
    bool IsDelta() const override { return true; }
    std::optional<Vec3> DeltaPosition() const override { return p_; }
    std::string ToString() const override;
    const Vec3& Position() const { return p_; }
    const RGB& Intensity() const { return I_; }

private:
    Vec3 p_;
    RGB I_;
};

}  // namespace mlt
