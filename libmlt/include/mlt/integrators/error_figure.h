#pragma once
/// The error figure a render takes of itself while it runs (docs/accuracy.md): the
/// estimated relative RMSE of its image (what EstimateError reads from the variance
/// layer) and whether that estimate can be trusted. `--target-error` stops on it,
/// `--integrator auto` compares integrators by it, the progress line shows it.
///
/// Trust. The variance layer comes from G = 8 independent groups of samples (or chain
/// replicas). Split them into two halves of 4: each half estimates the same variance
/// from its own samples. Where the estimator's tails are light, the two halves'
/// image sums S_A, S_B of per-pixel variance agree within an F(nu, nu) law, with nu =
/// 3 (Sum u)^2 / Sum u^2 (3 degrees of freedom per pixel from 4 groups; u a pixel's
/// variance summed over channels, Satterthwaite's effective count). Rare samples far
/// above the rest (a caustic, the singularity near a point light) land in one half
/// and make the two disagree beyond it: the figure is then unreliable, and neither
/// stopping rule trusts it. What no sample has seen yet, no test can see: an image whose
/// tail is still unsampled looks reliable (docs/accuracy.md).

#include <string>
#include <vector>

#include "mlt/core/spectrum.h"

namespace mlt {

/// The level of the halves test, per figure taken.
constexpr double kHalvesAlpha = 1e-3;
/// The confidence of the figure's upper bound, on which --target-error stops.
constexpr double kBoundConfidence = 0.9;

struct ErrorFigure {
    bool valid = false;  ///< there was a variance layer to read
    double relRmse = 0;  ///< sqrt(mean(variance)) / mean(image), as EstimateError
    double relMse = 0;   ///< mean(variance / (image^2 + kRelMseEpsilon))
    /// The variance layer's effective degrees of freedom (Satterthwaite: a few pixels
    /// that carry most of the variance make it small), and the upper bound of relRmse
    /// at kBoundConfidence from it: relRmse * sqrt(dof / chi2_{1 - confidence}(dof)).
    double dof = 0;
    double relRmseBound = 0;
    bool reliable = false;  ///< valid, finite, and the halves agree (p >= kHalvesAlpha)
    double halvesP = 0;     ///< the halves test's p-value; 0 without halves
    /// The larger half's variance sum over the mean of the two (1 to 2; 1 without
    /// halves): what a figure whose halves disagree may understate its MSE by, at least.
    double halvesSpread = 1;
    /// "yes", or why not: "no estimate", "fewer than 8 groups", "the halves disagree
    /// (p = ...)"; for the metadata "error/reliable".
    std::string Reliability() const;
};

/// The upper bound at kBoundConfidence of a relative RMSE `e` whose MSE has `dof`
/// degrees of freedom: e * sqrt(dof / chi2_{1 - confidence}(dof)); `e` when dof <= 0.
double RelRmseUpperBound(double e, double dof);

/// The figure of `pixels` with its `variance`; `halfA`, `halfB` the two halves'
/// estimates of a part of that variance (empty when there are none: unreliable).
ErrorFigure AssessError(const std::vector<RGB>& pixels, const std::vector<RGB>& variance,
                        const std::vector<RGB>& halfA, const std::vector<RGB>& halfB);

/// Whether `f` ends a render with target error `target` (> 0): reliable, and its upper
/// bound at most the target (so that a figure that happens to be low on a few pixels'
/// luck does not end the render early).
inline bool MeetsTarget(const ErrorFigure& f, double target) {
    return target > 0 && f.reliable && f.relRmseBound <= target;
}

/// The progress of an uncapped render towards target error `target` (0 = none), which
/// has used `timeFraction` of its time limit: the larger of that and (target / bound)^2
/// (the MSE falls as 1 / samples), at most 1.
double TargetProgress(const ErrorFigure& f, double target, double timeFraction);

/// Which groups make a variance estimate: all, or one half (even or odd groups).
enum class GroupHalf { All, Even, Odd };

/// Whether group g belongs to `half`.
inline bool InHalf(GroupHalf half, int g) {
    return half == GroupHalf::All || (g % 2 == 0) == (half == GroupHalf::Even);
}

}  // namespace mlt
