#include "mlt/core/statistics.h"

#include <cmath>

namespace mlt {

double SidakLevel(double alpha, int m) {
    return m <= 1 ? alpha : -std::expm1(std::log1p(-alpha) / m);
}

double NormalTwoSidedP(double z) { return std::erfc(std::abs(z) / std::sqrt(2.0)); }

double NormalTwoSidedCritical(double alpha) {
    // Bisection on the decreasing tail probability.
    double lo = 0, hi = 1;
    while (NormalTwoSidedP(hi) > alpha) hi *= 2;
    for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
        const double mid = (lo + hi) / 2;
        (NormalTwoSidedP(mid) > alpha ? lo : hi) = mid;
    }
    return hi;
}

}  // namespace mlt
