#include "mlt/integrators/error_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mlt/core/error.h"
#include "mlt/core/math.h"
#include "mlt/core/statistics.h"
#include "mlt/io/metrics.h"

namespace mlt {
namespace {

/// The halves test (error_figure.h): the p-value of S_A / S_B under F(nu, nu), and
/// max(S_A, S_B) / mean(S_A, S_B) in `spread`.
double HalvesP(const std::vector<RGB>& a, const std::vector<RGB>& b, double* spread) {
    MLT_CHECK(a.size() == b.size());
    double sa = 0, sb = 0, su = 0, su2 = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        const double ua = double(a[i].r) + a[i].g + a[i].b;
        const double ub = double(b[i].r) + b[i].g + b[i].b;
        const double u = 0.5 * (ua + ub);
        sa += ua;
        sb += ub;
        su += u;
        su2 += u * u;
    }
    *spread = sa + sb > 0 ? 2 * std::max(sa, sb) / (sa + sb) : 1;
    if (!(su > 0)) return sa == sb ? 1 : 0;  // both zero: no noise to disagree on
    // u^2 overstates sigma^4 by (k + 1) / k for the mean of two halves of k = 3
    // degrees of freedom each (E[u^2] = sigma^4 (1 + 1 / k)).
    const double nu = 3 * su * su / (0.75 * su2);
    return EqualVarianceP(sa / sb, nu);
}

}  // namespace

std::string ErrorFigure::Reliability() const {
    if (!valid) return "no (no estimate)";
    if (!std::isfinite(relRmse)) return "no (not finite)";
    if (halvesP == 0 && !reliable) return "no (fewer than 8 groups)";
    if (reliable) return "yes";
    char buf[96];
    std::snprintf(buf, sizeof buf, "no (the halves of the groups disagree, p = %.2g)",
                  halvesP);
    return buf;
}

ErrorFigure AssessError(const std::vector<RGB>& pixels, const std::vector<RGB>& variance,
                        const std::vector<RGB>& halfA, const std::vector<RGB>& halfB) {
    ErrorFigure f;
    if (variance.empty() || pixels.empty()) return f;
    const ErrorEstimate e = *EstimateError(pixels, variance);
    f.valid = true;
    f.relRmse = e.relRmse;
    f.relMse = e.relMse;
    if (!halfA.empty() && !halfB.empty())
        f.halvesP = HalvesP(halfA, halfB, &f.halvesSpread);
    f.reliable = std::isfinite(f.relRmse) && f.halvesP >= kHalvesAlpha;
    return f;
}

double TargetProgress(const ErrorFigure& f, double target, double timeFraction) {
    double done = timeFraction;
    if (target > 0 && f.relRmse > 0) done = std::max(done, Sqr(target / f.relRmse));
    return std::min(done, 1.0);
}

}  // namespace mlt
