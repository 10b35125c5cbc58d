#pragma once
/// An emissive shape: constant radiance `emission` leaving the front side (the side
/// the geometric normal points to), or both sides when two-sided. Sampled uniformly
/// by area; densities are converted to solid angle at the reference point.

#include "mlt/geometry/shape.h"
#include "mlt/lights/light.h"

namespace mlt {

class AreaLight : public Light {
public:
    /// `shape` must outlive the light (the Scene owns both).
    AreaLight(const Shape* shape, const RGB& emission, bool twoSided)
        : shape_(shape), Le_(emission), twoSided_(twoSided) {}
    std::optional<LightLiSample> SampleLi(const Vec3& ref, Vec2 u,
                                          float uc) const override;
    float PdfLi(const Vec3& ref, const Vec3& wi, const Vec3& pLight,
                const Vec3& nLight) const override;
    std::optional<LightLeSample> SampleLe(Vec2 uPos, Vec2 uDir, float uc) const override;
    LightLePdf PdfLe(const Ray& ray, const Vec3& n) const override;
    RGB L(const Vec3& n, const Vec3& w) const override;
    RGB Emission(const Vec3& n, const Vec3& w) const override { return L(n, w); }
    RGB Power() const override;
    bool IsDelta() const override { return false; }
    AABB Bounds() const override { return shape_->Bounds(); }
    std::optional<Vec3> SamplePoint(Vec2 u, float uc) const override {
        return shape_->SampleArea(u, uc).p;
    }
    std::string ToString() const override;
    const Shape& GetShape() const { return *shape_; }

private:
    const Shape* shape_;
    RGB Le_;
    bool twoSided_;
};

}  // namespace mlt
