#include "mlt/core/distribution.h"

#include <algorithm>

#include "mlt/core/error.h"
#include "mlt/core/math.h"

namespace mlt {

Distribution1D::Distribution1D(const std::vector<double>& weights) {
    size_t n = weights.size();
    pmf_.resize(n);
    cdf_.resize(n + 1);
    total_ = 0;
    for (double w : weights) {
        MLT_CHECK(w >= 0 && std::isfinite(w));
        total_ += w;
    }
    cdf_[0] = 0;
    for (size_t i = 0; i < n; ++i) {
        double p = total_ > 0 ? weights[i] / total_ : 1.0 / double(n);
        pmf_[i] = float(p);
        cdf_[i + 1] = cdf_[i] + p;
    }
    if (n > 0) cdf_[n] = 1.0;
}

int Distribution1D::Sample(float u, float* pmf, float* uRemapped) const {
    MLT_DCHECK(!pmf_.empty());
    // Largest i with cdf_[i] <= u, skipping zero-probability items.
    auto it = std::upper_bound(cdf_.begin(), cdf_.end(), double(u));
    int i = Clamp(int(it - cdf_.begin()) - 1, 0, Size() - 1);
    while (pmf_[i] == 0 && i + 1 < Size()) ++i;
    while (pmf_[i] == 0 && i > 0) --i;
    if (pmf) *pmf = pmf_[i];
    if (uRemapped) {
        double width = cdf_[i + 1] - cdf_[i];
        double r = width > 0 ? (double(u) - cdf_[i]) / width : 0.0;
        *uRemapped = std::min(kOneMinusEpsilon, float(std::max(0.0, r)));
    }
    return i;
}

}  // namespace mlt
