#include "support/skew_mean.h"

#include <cmath>
#include <sstream>

namespace mlt::test {

SkewedMean SkewedMeanOf(const std::vector<double>& values) {
    SkewedMean s;
    s.mean = MeanOf(values);
    double m2 = 0, m3 = 0;
    for (double v : values) {
        double d = v - s.mean.mean;
        m2 += d * d;
        m3 += d * d * d;
    }
    double n = double(values.size());
    m2 /= n;
    m3 /= n;
    // Constant values up to rounding: no spread, no skew.
    if (n > 2 && m2 > 1e-24 * (s.mean.mean * s.mean.mean + 1e-300))
        s.skewOfMean = m3 / std::pow(m2, 1.5) / std::sqrt(n);
    return s;
}

double SkewRobustCritical(const Family& family, double dof, double skewOfMean) {
    double c = family.Critical(dof);
    return c + std::abs(skewOfMean) * (2 * c * c + 1) / 6;
}

namespace {

bool Within(const Family& family, const TStat& t, double d, double stdErr, double skew,
            double allowance, std::ostringstream& os, std::string* message) {
    double c = SkewRobustCritical(family, t.dof, skew);
    os << family.Describe(t) << "; skewness of the mean " << skew << " widens it to "
       << c;
    if (allowance > 0) os << ", plus " << allowance << " for rounding";
    if (message) *message = os.str();
    return std::abs(d) <= c * stdErr + allowance;
}

}  // namespace

bool WithinSkewRobustBound(const Family& family, const SkewedMean& m, double expected,
                           double allowance, std::string* message) {
    std::ostringstream os;
    os << "mean " << m.mean.mean << " +- " << m.mean.stdErr << " (n " << m.mean.n
       << ") against " << expected << ": ";
    return Within(family, Against(m.mean, expected), m.mean.mean - expected,
                  m.mean.stdErr, m.skewOfMean, allowance, os, message);
}

bool AgreeWithinSkewRobustBound(const Family& family, const SkewedMean& a,
                                const SkewedMean& b, double allowance,
                                std::string* message) {
    double va = a.mean.stdErr * a.mean.stdErr, vb = b.mean.stdErr * b.mean.stdErr;
    double se = std::sqrt(va + vb);
    // Third cumulants of the two means subtract; skewness = kappa3 / se^3.
    double k3 = a.skewOfMean * va * a.mean.stdErr - b.skewOfMean * vb * b.mean.stdErr;
    double skew = se > 0 ? k3 / (se * se * se) : 0;
    std::ostringstream os;
    os << "means " << a.mean.mean << " +- " << a.mean.stdErr << " and " << b.mean.mean
       << " +- " << b.mean.stdErr << ": ";
    return Within(family, Welch(a.mean, b.mean), a.mean.mean - b.mean.mean, se, skew,
                  allowance, os, message);
}

}  // namespace mlt::test
