#pragma once
/// Means of skewed per-sample values, for the t-tests of support/stat_rule.h.
///
/// A Monte Carlo weight that is usually small and rarely large (uniform sampling of a
/// sharp lobe, the backward tail of a strongly forward phase function) makes the
/// studentized mean skewed: a sample that misses the rare values has a low mean and a
/// low standard error at once, and the t statistic's tail at the ~5-sigma critical
/// values of a 2e-6 case is then far heavier than Student's. The first Cornish-Fisher
/// term of the studentized mean, (2 c^2 + 1) g / 6 with g the skewness of the mean
/// (skewness of the values / sqrt(n)), widens the critical value c to keep the rate:
/// for g = 0.15 (measured for Ward alpha 0.05 at 85 degrees under uniform sampling)
/// c = 5.43 (36 comparisons) becomes 6.9; for g < 0.01 the change is below 0.1.

#include <string>
#include <vector>

#include "support/stat_rule.h"

namespace mlt::test {

/// The mean of independent values, with the skewness of that mean.
struct SkewedMean {
    SampleMean mean;
    double skewOfMean = 0;  ///< sample skewness of the values / sqrt(n); 0 if constant
};
SkewedMean SkewedMeanOf(const std::vector<double>& values);

/// `family`'s critical value at `dof` widened by |g| (2 c^2 + 1) / 6.
double SkewRobustCritical(const Family& family, double dof, double skewOfMean);

/// |mean - expected| <= SkewRobustCritical * SE + allowance (an allowance for float
/// rounding, 0 for none); `message` receives the statistic for a failure report.
bool WithinSkewRobustBound(const Family& family, const SkewedMean& m, double expected,
                           double allowance, std::string* message);
/// The same for two independent means (Welch): the skewness of a.mean - b.mean.
bool AgreeWithinSkewRobustBound(const Family& family, const SkewedMean& a,
                                const SkewedMean& b, double allowance,
                                std::string* message);

}  // namespace mlt::test
