#pragma once
/// Multiple importance sampling over the strategies of bidirectional path tracing
/// (Veach 1997, sec. 10.2), power heuristic. A full path x_0 (on a light) ... x_{n-1}
/// (the eye) can be sampled by n strategies: s = 0 .. n-1 vertices from the light
/// side, t = n - s >= 1 from the camera. Strategy s has the density
///
///   p_s = prod_{i < s} pL[i] * prod_{i >= s} pE[i]
///
/// with pL[i] (pE[i]) the density of x_i sampled from the light (camera) side, so
/// p_{s+1} / p_s = pL[s] / pE[s]. Zero densities are real zeros (a delta light cannot
/// be hit, the pinhole cannot be hit, a point outside an infinite light's emission disk
/// cannot be reached from it); singular scattering enters with its lobe probability
/// (path/vertex.h), and a strategy that would connect at a singular vertex is excluded.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mlt {

struct PathDensities {
    std::vector<double> pL, pE;
    std::vector<uint8_t> delta;  ///< 1 where x_i scatters by a singular lobe

    int Size() const { return int(pL.size()); }
    void Resize(int n) {
        pL.assign(size_t(n), 0.0);
        pE.assign(size_t(n), 0.0);
        delta.assign(size_t(n), 0);
    }
};

/// Whether strategy s can sample the path at all: 0 <= s < n and its connection joins
/// two non-singular vertices (x_{s-1}, x_s). Zero densities are not checked here.
bool StrategyPossible(const PathDensities& d, int s);
/// p_s' of every strategy s' = 0 .. n-1 (0 where impossible), from p_s of the sampled
/// strategy `s` (the plain product) and the ratio recurrence, as MisWeight uses them.
std::vector<double> StrategyDensities(const PathDensities& d, int s);
/// Power-heuristic weight p_s^2 / sum over possible s' of p_s'^2. Zero when p_s is 0.
double MisWeight(const PathDensities& d, int s);

}  // namespace mlt
