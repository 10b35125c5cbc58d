#pragma once
/// The start-up of Metropolis light transport (paper-notes.md section 4; Veach 1997,
/// 11.3): n bidirectional samples (every strategy (s, t) of one camera and one light
/// subpath, power-heuristic MIS, in the cell model of the media) estimate the image
/// power b = integral of f over paths of two or more edges, and form a pool of full
/// paths with their weights w_i = MIS weight * f / p (luminance). A chain's first path
/// is drawn from the pool in proportion to w_i, so that averaged over runs the image
/// is unbiased (the pool is a sampling-importance-resampling of f / b).
///
/// The pool keeps only (sample, s, t, weight); a chosen path is rebuilt by replaying
/// its sample's random numbers (Rng(HashSeed(seed, tag, sample))), so memory stays small
/// and the result does not depend on the thread count.
///
/// Paths of one edge (a light seen directly) are left out and rendered by ray tracing
/// (RenderDirect).

#include <cstdint>
#include <optional>
#include <vector>

#include "mlt/core/image.h"
#include "mlt/integrators/mlt/path_state.h"
#include "mlt/parallel/parallel.h"

namespace mlt {

/// One weighted path of the pool.
struct PoolEntry {
    uint32_t sample;
    uint8_t s, t;           ///< light and camera vertices of the strategy
    int16_t infiniteLight;  ///< s = 0 on an escaped camera vertex: which light; else -1
    double weight;          ///< MIS weight * luminance(f) / p
};

struct Bootstrap {
    double b = 0;            ///< estimate of the image power (mean luminance, chains' part)
    uint64_t samples = 0;    ///< bootstrap samples taken
    uint64_t rays = 0;
    uint64_t bad = 0;        ///< NaN or infinite contributions left out
    std::vector<PoolEntry> pool;
    std::vector<double> cdf; ///< running sums of pool weights
};

/// Runs `samples` bootstrap samples in parallel (stops early when `stop` returns true;
/// b is then the mean over the samples taken). With MltSettings::stratifyBootstrap,
/// sample i's camera subpath starts in pixel i mod (width * height), which removes the
/// image's spatial variance from b; `samples` must then be a whole number of rounds
/// of the image (the integrator rounds it up when it has at least that many).
Bootstrap RunBootstrap(const MltContext& ctx, uint64_t seed, uint64_t samples,
                       ThreadPool& pool, const std::function<bool()>& stop);

/// The contribution of every strategy of bootstrap sample `sample`, in a fixed order.
struct StrategyResult {
    int s, t;
    int infiniteLight;  ///< as in PoolEntry
    RGB L;          ///< f / p (Russian roulette included)
    double weight;  ///< power-heuristic MIS weight
};
std::vector<StrategyResult> BootstrapSample(const MltContext& ctx, uint64_t seed,
                                            uint64_t sample, uint64_t* rays);

/// Rebuilds the full path of strategy (s, t) of bootstrap sample `sample`. Empty when
/// the strategy does not apply (it does for every pool entry).
std::optional<MltPath> ReplayStrategy(const MltContext& ctx, uint64_t seed,
                                      uint64_t sample, int s, int t, int infiniteLight,
                                      uint64_t* rays);

/// A pool entry chosen in proportion to weight by u in [0, 1).
const PoolEntry& ChoosePoolEntry(const Bootstrap& bs, double u);

/// The paths of one edge: the emitters the eye sees, attenuated by the media, with
/// about `spp` stratified samples per pixel (rounded up to a square; jitter from
/// Rng(HashSeed(seed, tag, pixel))).
Image RenderDirect(const MltContext& ctx, uint64_t seed, int spp, ThreadPool& pool,
                   uint64_t* rays);

}  // namespace mlt
