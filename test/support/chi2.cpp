#include "support/chi2.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "mlt/core/math.h"

namespace mlt::test {
namespace {

constexpr int kMinDepth = 3;   // 8 sub-intervals before any test of convergence
constexpr int kMaxDepth = 16;  // a step is resolved to 2^-16 of the interval
/// Relative tolerance of one Simpson step; float densities are noisy below ~1e-7,
/// so a purely absolute tolerance would recurse to kMaxDepth everywhere.
constexpr double kRelativeEps = 1e-6;
constexpr double kMinPooledExpected = 5;

using Fn1 = std::function<double(double)>;

double SimpsonStep(const Fn1& f, double a, double b, double fa, double fm, double fb,
                   double whole, double eps, int depth) {
    double m = (a + b) / 2, lm = (a + m) / 2, rm = (m + b) / 2;
    double flm = f(lm), frm = f(rm);
    double left = (m - a) / 6 * (fa + 4 * flm + fm);
    double right = (b - m) / 6 * (fm + 4 * frm + fb);
    double delta = left + right - whole;
    double tolerance = std::max(eps, kRelativeEps * std::abs(left + right));
    if (depth >= kMaxDepth || (depth >= kMinDepth && std::abs(delta) <= 15 * tolerance))
        return left + right + delta / 15;
    return SimpsonStep(f, a, m, fa, flm, fm, left, eps / 2, depth + 1) +
           SimpsonStep(f, m, b, fm, frm, fb, right, eps / 2, depth + 1);
}

double AdaptiveSimpson(const Fn1& f, double a, double b, double eps) {
    double fa = f(a), fm = f((a + b) / 2), fb = f(b);
    double whole = (b - a) / 6 * (fa + 4 * fm + fb);
    return SimpsonStep(f, a, b, fa, fm, fb, whole, eps, 0);
}

Vec3 DirectionAt(const Frame& frame, double theta, double phi) {
    Vec3 local(float(std::sin(theta) * std::cos(phi)),
               float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
    return frame.ToWorld(local);
}

/// Probability of each (theta, phi) cell, theta-major.
std::vector<double> SphereCellIntegrals(const DirectionPdf& pdf, const Frame& frame,
                                        int thetaRes, int phiRes) {
    std::vector<double> cells;
    double dTheta = M_PI / thetaRes, dPhi = 2 * M_PI / phiRes;
    auto integrand = [&](double theta, double phi) {
        return pdf(DirectionAt(frame, theta, phi)) * std::sin(theta);
    };
    for (int i = 0; i < thetaRes; ++i)
        for (int j = 0; j < phiRes; ++j)
            cells.push_back(IntegrateRect(integrand, i * dTheta, (i + 1) * dTheta,
                                          j * dPhi, (j + 1) * dPhi, 1e-9));
    return cells;
}

int Bin(double v, double lo, double hi, int res) {
    return Clamp(int((v - lo) / (hi - lo) * res), 0, res - 1);
}

/// Appends the cell of declined samples (expected N (1 - total probability)) and
/// tests. The expected count has a tiny floor so that a rare decline of a sampler
/// whose density integrates to 1 up to quadrature error is pooled, not fatal.
Chi2Result FinishTest(std::vector<double> observed, const std::vector<double>& cellProb,
                      int sampleCount, int invalid, double alpha, int numTests,
                      const std::string& layout) {
    double total = std::accumulate(cellProb.begin(), cellProb.end(), 0.0);
    std::vector<double> expected;
    for (double p : cellProb) expected.push_back(p * sampleCount);
    expected.push_back(std::max(1e-6, sampleCount * (1 - total)));
    Chi2Result r = Chi2FromCounts(observed, expected, SidakLevel(alpha, numTests));
    std::ostringstream os;
    os << r.details << "; density integral " << total << "; " << layout;
    if (invalid > 0) {
        os << "; " << invalid << " samples were not finite or outside the domain";
        r.pValue = 0;
        r.summary += " (invalid samples)";
    }
    r.details = os.str();
    return r;
}

}  // namespace

double RegularizedGammaQ(double a, double x) {
    if (x <= 0) return 1;
    double logPrefix = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1) {
        double ap = a, term = 1 / a, sum = term;
        for (int n = 0; n < 10000 && std::abs(term) > std::abs(sum) * 1e-16; ++n) {
            ap += 1;
            term *= x / ap;
            sum += term;
        }
        return std::max(0.0, 1 - sum * std::exp(logPrefix));
    }
    // Modified Lentz evaluation of the continued fraction for Q.
    constexpr double kTiny = 1e-300;
    double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < kTiny) d = kTiny;
        c = b + an / c;
        if (std::abs(c) < kTiny) c = kTiny;
        d = 1 / d;
        double step = d * c;
        h *= step;
        if (std::abs(step - 1) < 1e-16) break;
    }
    return std::exp(logPrefix) * h;
}

Chi2Result Chi2FromCounts(const std::vector<double>& observed,
                          const std::vector<double>& expected, double significance) {
    Chi2Result r;
    r.significance = significance;
    std::vector<size_t> order(expected.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    double pooledObs = 0, pooledExp = 0, worst = -1;
    size_t worstCell = 0;
    std::ostringstream os;
    for (size_t i : order) {
        if (expected[i] <= 0) {
            if (observed[i] > 0) {
                os << "cell " << i << ": " << observed[i]
                   << " samples where the density is 0";
                r.pValue = 0;
                r.summary = r.details = os.str();
                return r;
            }
            continue;
        }
        if (expected[i] < kMinPooledExpected ||
            (pooledExp > 0 && pooledExp < kMinPooledExpected)) {
            pooledObs += observed[i];
            pooledExp += expected[i];
            continue;
        }
        double term = Sqr(observed[i] - expected[i]) / expected[i];
        if (term > worst) {
            worst = term;
            worstCell = i;
        }
        r.statistic += term;
        ++r.dof;
    }
    if (pooledExp > 0) {
        r.statistic += Sqr(pooledObs - pooledExp) / pooledExp;
        ++r.dof;
    }
    r.dof -= 1;
    r.pValue = r.dof >= 1 ? RegularizedGammaQ(r.dof / 2.0, r.statistic / 2) : 0;
    os << "chi2 " << r.statistic << ", dof " << r.dof << ", p " << r.pValue << ", level "
       << significance;
    if (r.dof < 1) os << " (too few cells with expected count >= 5)";
    r.summary = os.str();
    if (worst >= 0)
        os << "; worst cell " << worstCell << ": observed " << observed[worstCell]
           << ", expected " << expected[worstCell];
    os << "; pooled: observed " << pooledObs << ", expected " << pooledExp;
    r.details = os.str();
    return r;
}

double IntegrateRect(const std::function<double(double, double)>& f, double x0, double x1,
                     double y0, double y1, double eps) {
    double innerEps = eps / std::max(x1 - x0, 1e-30);
    auto inner = [&](double x) {
        return AdaptiveSimpson([&](double y) { return f(x, y); }, y0, y1, innerEps);
    };
    return AdaptiveSimpson(inner, x0, x1, eps);
}

double IntegrateSphere(const DirectionPdf& pdf) {
    std::vector<double> cells = SphereCellIntegrals(pdf, Frame(), 10, 20);
    return std::accumulate(cells.begin(), cells.end(), 0.0);
}

Chi2Result SphereChi2Test(const DirectionSampler& sample, const DirectionPdf& pdf,
                          const SphereChi2Options& o) {
    int cells = o.thetaRes * o.phiRes, invalid = 0;
    std::vector<double> observed(cells + 1, 0.0);
    Rng rng(o.seed);
    for (int n = 0; n < o.sampleCount; ++n) {
        std::optional<Vec3> w = sample(rng);
        if (!w) {
            observed[cells] += 1;
            continue;
        }
        Vec3 local = o.frame.ToLocal(*w);
        if (!IsFinite(local) || std::abs(Length(local) - 1) > 1e-3f) {
            ++invalid;
            continue;
        }
        double theta = std::acos(Clamp(double(local.z), -1.0, 1.0));
        double phi = std::atan2(double(local.y), double(local.x));
        if (phi < 0) phi += 2 * M_PI;
        int i = Bin(theta, 0, M_PI, o.thetaRes), j = Bin(phi, 0, 2 * M_PI, o.phiRes);
        observed[i * o.phiRes + j] += 1;
    }
    std::vector<double> prob = SphereCellIntegrals(pdf, o.frame, o.thetaRes, o.phiRes);
    std::ostringstream layout;
    layout << "cell k is theta bin k / " << o.phiRes << ", phi bin k % " << o.phiRes
           << "; cell " << cells << " counts declined samples";
    return FinishTest(observed, prob, o.sampleCount, invalid, o.alpha, o.numTests,
                      layout.str());
}

Chi2Result RectChi2Test(const PointSampler& sample, const PointPdf& pdf,
                        const RectChi2Options& o) {
    int cells = o.xRes * o.yRes, invalid = 0;
    std::vector<double> observed(cells + 1, 0.0);
    Rng rng(o.seed);
    for (int n = 0; n < o.sampleCount; ++n) {
        std::optional<Vec2> p = sample(rng);
        if (!p) {
            observed[cells] += 1;
            continue;
        }
        bool inside =
            p->x >= o.lo.x && p->x <= o.hi.x && p->y >= o.lo.y && p->y <= o.hi.y;
        if (!inside) {
            ++invalid;
            continue;
        }
        int i = Bin(p->x, o.lo.x, o.hi.x, o.xRes), j = Bin(p->y, o.lo.y, o.hi.y, o.yRes);
        observed[i * o.yRes + j] += 1;
    }
    std::vector<double> prob;
    double dx = double(o.hi.x - o.lo.x) / o.xRes, dy = double(o.hi.y - o.lo.y) / o.yRes;
    for (int i = 0; i < o.xRes; ++i)
        for (int j = 0; j < o.yRes; ++j)
            prob.push_back(IntegrateRect(pdf, o.lo.x + i * dx, o.lo.x + (i + 1) * dx,
                                         o.lo.y + j * dy, o.lo.y + (j + 1) * dy, 1e-9));
    std::ostringstream layout;
    layout << "cell k is x bin k / " << o.yRes << ", y bin k % " << o.yRes << "; cell "
           << cells << " counts declined samples";
    return FinishTest(observed, prob, o.sampleCount, invalid, o.alpha, o.numTests,
                      layout.str());
}

}  // namespace mlt::test
