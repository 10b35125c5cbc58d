#pragma once
/// Chi-square goodness-of-fit tests for sampling routines, after pbrt-v3's
/// `bsdfs_test.cpp` and Mitsuba 3's `chi2.py`: draw samples, histogram them, integrate
/// the claimed density over every cell to get the expected counts, pool the cells
/// whose expected count is below 5, and compare. Samples the routine declines (an
/// empty optional) form one more cell, expected N (1 - integral of the density), so a
/// density that claims mass the sampler never produces fails too.
///
/// False alarms follow support/stat_rule.h: `alpha` is the rate of the whole ctest case
/// (kCaseFalseAlarm by default) and `numTests` the number of chi-square tests that case
/// makes, so each test runs at SidakLevel(alpha, numTests). Pass seeds as
/// test::Seed(base) so that MLT_TEST_SEED reruns them on fresh streams. Fixed sample
/// counts; the samples drawn from a seed may differ between CPUs. Not thread-safe.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mlt/core/frame.h"
#include "mlt/core/rng.h"
#include "mlt/core/vec.h"
#include "support/stat_rule.h"

namespace mlt::test {

/// The outcome of one test. `details` summarises it for a failure message.
struct Chi2Result {
    double statistic = 0;
    int dof = 0;
    double pValue = 1;
    double significance = 0;  ///< the per-test level, SidakLevel(alpha, numTests)
    std::string summary;      ///< one line: statistic, dof, p-value, level
    std::string details;      ///< the summary, the worst cell, the pooled cell, layout
    bool Passed() const { return pValue >= significance; }
};

/// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a), for
/// a > 0 and x >= 0: the series for P(a, x) when x < a + 1, else the continued
/// fraction for Q (Numerical Recipes, 3rd ed., section 6.2), in double precision.
double RegularizedGammaQ(double a, double x);

/// Pools the cells with expected count < 5 (smallest first, until the pool reaches
/// 5) and returns the statistic, degrees of freedom (cells used - 1) and p-value. A
/// cell with expected count 0 and observed count > 0 fails outright (p = 0).
Chi2Result Chi2FromCounts(const std::vector<double>& observed,
                          const std::vector<double>& expected, double significance);

/// Integral of f over [x0, x1] x [y0, y1] by nested adaptive Simpson quadrature with
/// absolute tolerance `eps`. Every dimension is first split 8 ways so that narrow
/// features are not missed; steps are resolved down to 2^-20 of the interval.
double IntegrateRect(const std::function<double(double, double)>& f, double x0, double x1,
                     double y0, double y1, double eps = 1e-8);

/// Solid-angle density of a direction sampler, at a unit direction.
using DirectionPdf = std::function<double(const Vec3& w)>;
/// One direction drawn with `rng` (unit length), or nothing when the sampler declines.
using DirectionSampler = std::function<std::optional<Vec3>(Rng& rng)>;

/// Integral of `pdf` over the unit sphere (10 x 20 cells in theta, phi).
double IntegrateSphere(const DirectionPdf& pdf);

struct SphereChi2Options {
    int thetaRes = 10;  ///< bins of theta in [0, pi], angle from frame.n
    int phiRes = 20;    ///< bins of phi in [0, 2 pi), about frame.n from frame.s
    int sampleCount = 200000;
    Frame frame;                     ///< cells are laid out about frame.n (default: +z)
    double alpha = kCaseFalseAlarm;  ///< the ctest case's false-alarm rate
    int numTests = 1;   ///< chi-square tests within this one ctest case (Sidak size)
    uint64_t seed = 1;  ///< pass test::Seed(base)
};

/// Chi-square test of a direction sampler against its density on the whole sphere.
Chi2Result SphereChi2Test(const DirectionSampler& sample, const DirectionPdf& pdf,
                          const SphereChi2Options& options);

/// Density of a sampler of the plane, with respect to dx dy.
using PointPdf = std::function<double(double x, double y)>;
/// One point drawn with `rng`, or nothing when the sampler declines.
using PointSampler = std::function<std::optional<Vec2>(Rng& rng)>;

struct RectChi2Options {
    Vec2 lo{0, 0}, hi{1, 1};  ///< the binned rectangle; points outside it fail
    int xRes = 20, yRes = 20;
    int sampleCount = 200000;
    double alpha = kCaseFalseAlarm;  ///< the ctest case's false-alarm rate
    int numTests = 1;   ///< chi-square tests within this one ctest case (Sidak size)
    uint64_t seed = 1;  ///< pass test::Seed(base)
};

/// Chi-square test of a sampler of a rectangle (a disk or triangle mapped onto one)
/// against its density.
Chi2Result RectChi2Test(const PointSampler& sample, const PointPdf& pdf,
                        const RectChi2Options& options);

}  // namespace mlt::test
