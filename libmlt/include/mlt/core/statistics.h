#pragma once
/// The few distribution functions the renderer's own statistics need (image checks,
/// error estimates); the test suite uses the same ones (test/support/stat_rule.h).

namespace mlt {

/// Per-comparison level 1 - (1 - alpha)^(1/m), so that m independent comparisons
/// reject a correct estimator with probability alpha (Sidak).
double SidakLevel(double alpha, int m);

/// P(|Z| > z) for a standard normal Z, and its inverse: the two-sided critical value
/// at level alpha in (0, 1).
double NormalTwoSidedP(double z);
double NormalTwoSidedCritical(double alpha);

}  // namespace mlt
