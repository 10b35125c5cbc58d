#include "mlt/scene/group_moments.h"

#include <algorithm>

#include "mlt/core/error.h"

namespace mlt {

void GroupMoments::Add(double r, double g, double b, double w) {
    if (!(w > 0)) return;
    weight += w;
    ++groups;
    const double x[3] = {r, g, b};
    for (int c = 0; c < 3; ++c) {
        const double delta = x[c] - mean[c];
        mean[c] += delta * (w / weight);
        m2[c] += w * delta * (x[c] - mean[c]);
    }
}

RGB GroupMoments::VarianceOfMean(double total) const {
    MLT_CHECK(groups >= 2);
    const double d = double(groups - 1) * total;
    return RGB(float(std::max(0.0, m2[0] / d)), float(std::max(0.0, m2[1] / d)),
               float(std::max(0.0, m2[2] / d)));
}

}  // namespace mlt
