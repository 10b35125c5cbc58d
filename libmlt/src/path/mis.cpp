#include "mlt/path/mis.h"

#include <cmath>

namespace mlt {

bool StrategyPossible(const PathDensities& d, int s) {
    const int n = d.Size();
    if (s < 0 || s >= n) return false;
    if (d.delta[size_t(s)]) return false;
    return s == 0 || !d.delta[size_t(s - 1)];
}

namespace {

/// Visits r = p_s' / p_s for s' = s+1 .. n-1, then s' = s-1 .. 0. Returns false when a
/// density of the sampled strategy itself is zero (the ratios are then undefined).
template <typename Visit>
bool ForEachRatio(const PathDensities& d, int s, Visit&& visit) {
    const int n = d.Size();
    double r = 1;
    for (int sp = s + 1; sp < n; ++sp) {
        double den = d.pE[size_t(sp - 1)];
        if (den == 0) return false;
        r *= d.pL[size_t(sp - 1)] / den;
        visit(sp, r);
    }
    r = 1;
    for (int sp = s - 1; sp >= 0; --sp) {
        double den = d.pL[size_t(sp)];
        if (den == 0) return false;
        r *= d.pE[size_t(sp)] / den;
        visit(sp, r);
    }
    return true;
}

}  // namespace

std::vector<double> StrategyDensities(const PathDensities& d, int s) {
    const int n = d.Size();
    std::vector<double> p(size_t(n), 0.0);
    double ps = 1;
    for (int i = 0; i < n; ++i) ps *= i < s ? d.pL[size_t(i)] : d.pE[size_t(i)];
    p[size_t(s)] = StrategyPossible(d, s) ? ps : 0;
    ForEachRatio(d, s, [&](int sp, double r) {
        p[size_t(sp)] = StrategyPossible(d, sp) ? ps * r : 0;
    });
    return p;
}

double MisWeight(const PathDensities& d, int s) {
    if (!StrategyPossible(d, s)) return 0;
    double sum = 1;
    bool ok = ForEachRatio(d, s, [&](int sp, double r) {
        if (StrategyPossible(d, sp)) sum += r * r;
    });
    if (!ok || !std::isfinite(sum)) return 0;
    return 1 / sum;
}

}  // namespace mlt
