#include "support/stat_rule.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "mlt/core/rng.h"

namespace mlt::test {
namespace {

/// Continued fraction of the incomplete beta function (Numerical Recipes, 3rd ed.,
/// section 6.4, modified Lentz), converging for x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
    constexpr double kTiny = 1e-300, kEps = 1e-15;
    double c = 1, d = 1 - (a + b) * x / (a + 1);
    d = 1 / (std::abs(d) < kTiny ? kTiny : d);
    double h = d;
    for (int m = 1; m < 10000; ++m) {
        for (int odd = 0; odd < 2; ++odd) {
            double num =
                odd == 0 ? m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m))
                         : -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
            d = 1 + num * d;
            d = 1 / (std::abs(d) < kTiny ? kTiny : d);
            c = 1 + num / c;
            if (std::abs(c) < kTiny) c = kTiny;
            h *= d * c;
            if (odd == 1 && std::abs(d * c - 1) < kEps) return h;
        }
    }
    return h;
}

/// Regularised incomplete beta I_x(a, b).
double RegularizedBeta(double a, double b, double x) {
    if (x <= 0) return 0;
    if (x >= 1) return 1;
    double lnFront = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                     a * std::log(x) + b * std::log1p(-x);
    double front = std::exp(lnFront);
    if (x < (a + 1) / (a + b + 2)) return front * BetaContinuedFraction(a, b, x) / a;
    return 1 - front * BetaContinuedFraction(b, a, 1 - x) / b;
}

/// The c > 0 with p(c) = alpha for a decreasing two-sided tail probability p.
template <typename TailP>
double InvertTail(double alpha, TailP p) {
    double lo = 0, hi = 1;
    while (p(hi) > alpha) hi *= 2;
    for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
        double mid = (lo + hi) / 2;
        (p(mid) > alpha ? lo : hi) = mid;
    }
    return hi;
}

}  // namespace

double StudentTwoSidedP(double t, double dof) {
    if (!(dof > 0)) return 1;
    return RegularizedBeta(dof / 2, 0.5, dof / (dof + t * t));
}

double StudentTwoSidedCritical(double alpha, double dof) {
    return InvertTail(alpha, [dof](double t) { return StudentTwoSidedP(t, dof); });
}

SampleMean MeanOf(const std::vector<double>& values) {
    SampleMean m;
    m.n = int(values.size());
    if (m.n == 0) return m;
    double sum = 0;
    for (double v : values) sum += v;
    m.mean = sum / m.n;
    double ss = 0;
    for (double v : values) ss += (v - m.mean) * (v - m.mean);
    m.stdErr = m.n > 1 ? std::sqrt(ss / (m.n - 1) / m.n) : 0;
    return m;
}

TStat Welch(const SampleMean& a, const SampleMean& b) {
    TStat s;
    double va = a.stdErr * a.stdErr, vb = b.stdErr * b.stdErr, se = std::sqrt(va + vb);
    double d = a.mean - b.mean;
    s.t = se > 0 ? d / se : (d == 0 ? 0 : HUGE_VAL);
    double denom =
        (a.n > 1 ? va * va / (a.n - 1) : 0) + (b.n > 1 ? vb * vb / (b.n - 1) : 0);
    s.dof = denom > 0 ? (va + vb) * (va + vb) / denom : std::max(1, a.n + b.n - 2);
    return s;
}

TStat Against(const SampleMean& a, double expected) {
    TStat s;
    double d = a.mean - expected;
    s.t = a.stdErr > 0 ? d / a.stdErr : (d == 0 ? 0 : HUGE_VAL);
    s.dof = std::max(1, a.n - 1);
    return s;
}

Family::Family(int comparisons, double alpha)
    : alpha_(alpha), level_(SidakLevel(alpha, std::max(1, comparisons))) {}

double Family::Critical(double dof) const {
    return std::isinf(dof) ? NormalTwoSidedCritical(level_)
                           : StudentTwoSidedCritical(level_, dof);
}

bool Family::Check(const TStat& s) {
    double c = Critical(s.dof);
    worst_ = std::max(worst_, std::abs(s.t) / c);
    RecordPValue(std::isinf(s.dof) ? NormalTwoSidedP(s.t) : StudentTwoSidedP(s.t, s.dof));
    return std::abs(s.t) <= c;
}

bool Family::CheckNormal(double z) { return Check(TStat{z, HUGE_VAL}); }

std::string Family::Describe(const TStat& s) const {
    std::ostringstream os;
    os << "t = " << s.t << " at " << s.dof << " dof, critical " << Critical(s.dof)
       << " (level " << level_ << ", case rate " << alpha_ << ")";
    return os.str();
}

void RecordPValue(double p) {
    static const char* path = std::getenv("MLT_STAT_PVALUES");
    if (!path) return;
    const ::testing::TestInfo* info =
        ::testing::UnitTest::GetInstance()->current_test_info();
    char line[512];
    int n =
        std::snprintf(line, sizeof line, "%s.%s %.6g\n",
                      info ? info->test_suite_name() : "?", info ? info->name() : "?", p);
    // One short append per line: lines from parallel test processes do not interleave.
    if (FILE* f = std::fopen(path, "a")) {
        std::fwrite(line, 1, size_t(std::min<int>(n, int(sizeof line) - 1)), f);
        std::fclose(f);
    }
}

uint64_t SeedOffset() {
    static const uint64_t offset = [] {
        const char* s = std::getenv("MLT_TEST_SEED");
        return s ? std::strtoull(s, nullptr, 10) : 0ull;
    }();
    return offset;
}

uint64_t Seed(uint64_t base) {
    uint64_t k = SeedOffset();
    return k == 0 ? base : HashSeed(base, k, 0x5eed) >> 1;
}

}  // namespace mlt::test
