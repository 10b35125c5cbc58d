#include "mlt/core/statistics.h"

#include <cmath>

namespace mlt {
namespace {

/// The continued fraction of I_x(a, b) (modified Lentz; Press et al., Numerical Recipes,
/// sec. 6.4), which converges fast for x < (a + 1) / (a + b + 2).
double BetaFraction(double a, double b, double x) {
    constexpr double kTiny = 1e-300, kEps = 1e-15;
    auto guard = [](double v) { return std::abs(v) < kTiny ? kTiny : v; };
    double c = 1, d = 1 / guard(1 - (a + b) * x / (a + 1)), h = d;
    for (int m = 1; m <= 1000; ++m) {
        const double m2 = 2.0 * m;
        double aa = m * (b - m) * x / ((a - 1 + m2) * (a + m2));
        d = 1 / guard(1 + aa * d);
        c = guard(1 + aa / c);
        h *= d * c;
        aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1 + m2));
        d = 1 / guard(1 + aa * d);
        c = guard(1 + aa / c);
        const double step = d * c;
        h *= step;
        if (std::abs(step - 1) < kEps) break;
    }
    return h;
}

}  // namespace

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

double RegularizedBeta(double a, double b, double x) {
    if (!(x > 0)) return 0;
    if (!(x < 1)) return 1;
    const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                  a * std::log(x) + b * std::log1p(-x));
    if (x < (a + 1) / (a + b + 2)) return front * BetaFraction(a, b, x) / a;
    return 1 - front * BetaFraction(b, a, 1 - x) / b;
}

double FCdf(double f, double d1, double d2) {
    if (!(f > 0)) return 0;
    if (std::isinf(f)) return 1;
    return RegularizedBeta(d1 / 2, d2 / 2, d1 * f / (d1 * f + d2));
}

double EqualVarianceP(double r, double d) {
    if (std::isnan(r)) return 0;
    // F(d, d) is symmetric in log r: P(F >= r) = P(F <= 1 / r).
    const double lower = FCdf(std::min(r, 1 / r), d, d);
    return std::min(1.0, 2 * lower);
}

}  // namespace mlt
