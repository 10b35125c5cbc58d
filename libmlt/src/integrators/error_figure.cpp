#include "mlt/integrators/error_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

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

/// The effective degrees of freedom of a variance layer from G = 8 groups (k = 7 per
/// pixel): nu = k (Sum sigma^2)^2 / Sum sigma^4, with Sum sigma^4 estimated by
/// Sum u^2 / (1 + 2 / k) (E[u^2] = sigma^4 (1 + 2 / k) for u = sigma^2 chi2_k / k).
double LayerDof(const std::vector<RGB>& variance) {
    constexpr double k = 7;
    double su = 0, su2 = 0;
    for (const RGB& v : variance) {
        const double u = double(v.r) + v.g + v.b;
        su += u;
        su2 += u * u;
    }
    return su2 > 0 ? (k + 2) * su * su / su2 : 0;
}

}  // namespace

// The Wilson-Hilferty quantile chi2_p(n) = n (1 - 2 / (9 n) + z_p sqrt(2 / (9 n)))^3.
double RelRmseUpperBound(double e, double dof) {
    if (!(dof > 0) || !std::isfinite(e)) return e;
    const double z = -NormalTwoSidedCritical(2 * (1 - kBoundConfidence));
    const double c = 1 - 2 / (9 * dof) + z * std::sqrt(2 / (9 * dof));
    if (!(c > 0)) return std::numeric_limits<double>::infinity();
    return e * std::sqrt(1 / (c * c * c));
}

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
    f.dof = LayerDof(variance);
    f.relRmseBound = RelRmseUpperBound(f.relRmse, f.dof);
    if (!halfA.empty() && !halfB.empty())
        f.halvesP = HalvesP(halfA, halfB, &f.halvesSpread);
    f.reliable = std::isfinite(f.relRmse) && f.halvesP >= kHalvesAlpha;
    return f;
}

double TargetProgress(const ErrorFigure& f, double target, double timeFraction) {
    double done = timeFraction;
    if (target > 0 && f.relRmseBound > 0)
        done = std::max(done, Sqr(target / f.relRmseBound));
    return std::min(done, 1.0);
}

}  // namespace mlt
