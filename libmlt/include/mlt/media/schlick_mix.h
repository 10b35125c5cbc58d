#pragma once
/// A convex combination of Schlick lobes, the phase function of Pauly et al. 2000
/// (section 6): p = sum_i w_i p_{k_i}, with weights normalised to sum 1. Sampling
/// picks a lobe by weight, then inverts that lobe's CDF; Pdf is the mixture density.

#include <vector>

#include "mlt/media/schlick_phase.h"

namespace mlt {

/// One lobe of a SchlickMix.
struct SchlickLobe {
    float k = 0;       ///< Schlick's parameter, in (-1, 1); k > 0 scatters forward
    float weight = 1;  ///< relative weight, finite and >= 0
};

class SchlickMix final : public PhaseFunction {
public:
    /// Lobes with k in (-1, 1) and weights >= 0 of positive, finite sum. Weights are
    /// divided by their sum, and lobes of weight zero dropped. Throws std::logic_error
    /// otherwise.
    explicit SchlickMix(const std::vector<SchlickLobe>& lobes);

    /// sum_i w_i p_{k_i}(theta) in 1/sr; symmetric in `wo` and `wi` bit for bit.
    float Eval(const Vec3& wo, const Vec3& wi) const override;
    /// u.x picks lobe i with probability w_i and, rescaled to [0, 1) within its
    /// interval, inverts that lobe's CDF; u.y is the azimuth. Never empty; p and pdf
    /// are Eval and Pdf (the mixture, not the lobe) at the returned wi.
    std::optional<PhaseSample> Sample(const Vec3& wo, Vec2 u) const override;
    /// The mixture density, equal to Eval.
    float Pdf(const Vec3& wo, const Vec3& wi) const override;
    /// sum_i w_i times the lobes' mean cosines (SchlickPhase::MeanCosine).
    float MeanCosine() const override { return meanCosine_; }
    std::string ToString() const override;

    /// The lobes of non-zero weight, with normalised weights, in the order given.
    const std::vector<SchlickLobe>& Lobes() const { return lobes_; }

private:
    std::vector<SchlickLobe> lobes_;
    std::vector<SchlickPhase> phases_;  ///< one per lobe
    std::vector<float> cdfBelow_;       ///< sum of the weights of the lobes before i
    float meanCosine_ = 0;
};

}  // namespace mlt
