#pragma once
/// Russian roulette, as every walk of the renderer plays it (the path tracer, bdpt's
/// and mlt's subpaths).

#include <algorithm>

#include "mlt/core/rng.h"
#include "mlt/core/sampler.h"
#include "mlt/core/spectrum.h"

namespace mlt {

/// From the fourth bounce (bounces >= 3) a walk continues with probability
/// P = min(1, max channel of its throughput) (the product of its propagation and
/// scattering weights, 1 at its start). Returns 1 / P, the factor by which the
/// survivor's weights grow, or 0 when the walk ends; draws a number only when P < 1.
/// A walk that still carries full throughput (albedo-1 media, white walls) is never
/// killed: a fixed minimum kill rate would weight the survivors of long random walks in
/// dense media by 1 / 0.95^n.
template <typename Draw>
float RouletteFactorWith(int bounces, const RGB& throughput, Draw&& uniform) {
    if (bounces < 3) return 1;
    const float q = std::max(0.0f, 1 - throughput.MaxComponent());
    if (q == 0) return 1;
    if (uniform() < q) return 0;
    return 1 / (1 - q);
}
inline float RouletteFactor(int bounces, const RGB& throughput, Rng& rng) {
    return RouletteFactorWith(bounces, throughput, [&] { return rng.Uniform(); });
}
/// The same with the number of dimension `dim` of `sampler` (core/sampler.h).
inline float RouletteFactor(int bounces, const RGB& throughput,
                            const PixelSampler& sampler, uint32_t dim) {
    return RouletteFactorWith(bounces, throughput, [&] { return sampler.Get1D(dim); });
}

}  // namespace mlt
