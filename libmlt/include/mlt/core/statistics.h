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

/// The regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double RegularizedBeta(double a, double b, double x);

/// P(F <= f) for F with (d1, d2) degrees of freedom, d1, d2 > 0.
double FCdf(double f, double d1, double d2);

/// The two-sided p-value of the ratio r = s1 / s2 of two independent variance
/// estimates of one variance, with d degrees of freedom each: 2 min(P(F <= r),
/// P(F >= r)) for F with (d, d), at most 1.
double EqualVarianceP(double r, double d);

}  // namespace mlt
