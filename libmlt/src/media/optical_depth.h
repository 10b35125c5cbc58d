#pragma once
// Pieces that every propagation model of media/ shares (internal to media/): optical
// depth per channel, its exponential, and the walk over the cells of a lattice.
#include <algorithm>
#include <cmath>

#include "mlt/core/ray.h"
#include "mlt/core/spectrum.h"

namespace mlt::optical {

constexpr float kOpaqueDepth = 104;  // e^-104 is below the smallest float

inline RGB ExpNeg(const RGB& tau) {
    return {std::exp(-tau.r), std::exp(-tau.g), std::exp(-tau.b)};
}

/// sigma * length per channel, zero where sigma is zero (also for an infinite length).
inline RGB Depth(const RGB& sigma, float length) {
    RGB d;
    for (int k = 0; k < 3; ++k) d[k] = sigma[k] > 0 ? sigma[k] * length : 0.0f;
    return d;
}

/// The cells of the lattice of spacing h (o and d: three doubles each) (cell i covers [i
/// h, (i + 1) h) on each axis) that the ray o + t d crosses for t in [a, b], in order
/// (Amanatides and Woo 1987): visit(t0, t1, cell) with integer cell coordinates, until it
/// returns false. Cell boundaries are computed from o, not from a, so every caller sees
/// the same cuts. Returns false when `visit` stopped the walk.
template <typename Visit>
bool ForEachLatticeCell(const double* o, const double* d, double a, double b, double h,
                        Visit&& visit) {
    long long cell[3];
    double tNext[3], tDelta[3];
    int step[3];
    for (int i = 0; i < 3; ++i) {
        cell[i] = (long long)std::floor((o[i] + d[i] * a) / h);
        step[i] = d[i] > 0 ? 1 : (d[i] < 0 ? -1 : 0);
        tDelta[i] = step[i] ? h / std::abs(d[i]) : INFINITY;
        double boundary = (double(cell[i]) + (step[i] > 0 ? 1 : 0)) * h;
        tNext[i] = step[i] ? (boundary - o[i]) / d[i] : INFINITY;
    }
    for (double t = a; t < b;) {
        int axis = tNext[0] < tNext[1] ? (tNext[0] < tNext[2] ? 0 : 2)
                                       : (tNext[1] < tNext[2] ? 1 : 2);
        double tExit = std::min(tNext[axis], b);
        if (tExit > t) {
            if (!visit(t, tExit, cell)) return false;
            t = tExit;
        }
        cell[axis] += step[axis];
        tNext[axis] += tDelta[axis];
    }
    return true;
}

}  // namespace mlt::optical
