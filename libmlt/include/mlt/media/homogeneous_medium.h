#pragma once
/// Constant coefficients, filling the whole scene or a box (with a transform: the box
/// is given in object space and the medium fills its transformed, oriented volume).

#include <optional>

#include "mlt/core/transform.h"
#include "mlt/media/medium.h"

namespace mlt {

class HomogeneousMedium : public Medium {
public:
    /// `box` in object space (placed by `toWorld`); none = the whole scene.
    HomogeneousMedium(const RGB& sigma_a, const RGB& sigma_s, const RGB& Le,
                      PhasePtr phase, std::optional<AABB> box, const Transform& toWorld);

    AABB Bounds() const override { return worldBounds_; }
    MediumCoefficients At(const Vec3& p) const override;
    void AppendSpans(const Ray& ray, float tMin, float tMax,
                     std::vector<MediumSpan>* spans) const override;
    const PhaseFunction& Phase() const override { return *phase_; }
    float VoxelSize() const override { return kInfinity; }
    bool IsHomogeneous() const override { return true; }
    bool Emits() const override { return !c_.Le.IsBlack(); }
    std::string ToString() const override;

private:
    MediumCoefficients c_;
    PhasePtr phase_;
    std::optional<AABB> box_;  // object space
    Transform objectFromWorld_;
    AABB worldBounds_;
};

}  // namespace mlt
