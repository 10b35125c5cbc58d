#pragma once
/// The variance of an estimate from independent group estimates of it (the variance
/// layers of docs/accuracy.md). G groups of one pixel, each an unbiased estimate x_k
/// of the pixel with variance sigma^2 / w_k (w_k: the group's samples or mutations),
/// make the weighted mean x = sum w_k x_k / W, W = sum w_k, of variance sigma^2 / W.
/// Since the sqrt(w_k) (x_k - mu) are independent with variance sigma^2,
///   m2 = sum w_k (x_k - x)^2  has expectation (G - 1) sigma^2,
/// and m2 / ((G - 1) W) estimates Var(x) without bias, whatever the group sizes (for
/// normal x_k, m2 / sigma^2 is chi-square with G - 1 degrees of freedom). The sums are
/// updated one group at a time (West 1979), which avoids the cancellation of
/// sum w x^2 - W x^2 when the noise is small against the mean.

#include <cstdint>

#include "mlt/core/spectrum.h"

namespace mlt {

struct GroupMoments {
    double mean[3] = {0, 0, 0};  ///< weighted mean of the groups so far
    double m2[3] = {0, 0, 0};    ///< sum w_k (x_k - mean)^2
    double weight = 0;           ///< W
    uint32_t groups = 0;         ///< groups with w > 0

    /// Adds group estimate x (r, g, b) of weight w; w <= 0 is ignored.
    void Add(double r, double g, double b, double w);
    /// The estimated variance of the weighted mean, per channel; needs groups >= 2.
    RGB VarianceOfMean() const { return VarianceOfMean(weight); }
    /// The same for a mean of total weight `total` of groups like these (m2 / ((G - 1)
    /// total)): a half of the groups' estimate of the variance of all of them.
    RGB VarianceOfMean(double total) const;
};

}  // namespace mlt
