#pragma once
/// A discrete distribution over n items with given non-negative weights, sampled by
/// inverting its CDF. Used for light selection in proportion to power and for
/// triangles in proportion to area.

#include <cstdint>
#include <vector>

namespace mlt {

class Distribution1D {
public:
    Distribution1D() = default;
    /// Weights must be finite and >= 0. All-zero weights give a uniform distribution.
    explicit Distribution1D(const std::vector<double>& weights);

    int Size() const { return int(pmf_.size()); }
    bool Empty() const { return pmf_.empty(); }
    /// Item for u in [0, 1). `pmf` (optional) receives its probability. `uRemapped`
    /// (optional) receives u rescaled to [0, 1) within the item, for reuse.
    int Sample(float u, float* pmf = nullptr, float* uRemapped = nullptr) const;
    float Pmf(int i) const { return pmf_[i]; }
    double Total() const { return total_; }

private:
    std::vector<float> pmf_;
    std::vector<double> cdf_;  // cdf_[i] = P(item < i), size n + 1
    double total_ = 0;
};

}  // namespace mlt
