#pragma once
/// The start-up of Metropolis light transport (docs/algorithm.md section 4; Veach 1997,
/// 11.3): n bidirectional samples (every strategy (s, t) of one camera and one light
/// subpath, power-heuristic MIS: bdpt's subpaths and strategies, path/subpath.h and
/// path/connect.h, with the cell model of the media as the propagation model,
/// path/propagation.h) estimate the image
/// power b = integral of f over paths of two or more edges, and form a pool of full
/// paths with their weights w_i = MIS weight * f / p (luminance). A chain's first path
/// is drawn from the pool in proportion to w_i, so that averaged over runs the image
/// is unbiased (the pool is a sampling-importance-resampling of f / b).
///
/// The pool keeps one entry per sample that contributes (its index and the running sum
/// of the sample weights W_i = sum of its strategies' w): a chain picks sample i with
/// probability W_i / W, replays its random numbers (Rng(HashSeed(seed, tag, i))) and
/// picks strategy k with probability w_ik / W_i, so strategy k of sample i is chosen
/// with probability w_ik / W, as from a pool of all paths. 12 bytes per sample (1.2 MB
/// for the default 100000), and the result does not depend on the thread count.
///
/// Paths of one edge (a light seen directly) are left out and rendered by ray tracing
/// (direct.h: RenderDirect).

#include <cstdint>
#include <optional>
#include <vector>

#include "mlt/core/image.h"
#include "mlt/integrators/mlt/path_state.h"
#include "mlt/integrators/stop.h"
#include "mlt/parallel/parallel.h"

namespace mlt {

struct Bootstrap {
    double b = 0;  ///< estimate of the image power (mean luminance, chains' part)
    /// The estimated variance of b: the sample variance of the samples' weights W_i
    /// (zero for samples without a contribution) over `samples`. Stratified samples
    /// make it an overestimate (it ignores the stratification over the pixels).
    double bVariance = 0;
    uint64_t samples = 0;  ///< bootstrap samples taken
    uint64_t rays = 0;
    uint64_t bad = 0;            ///< NaN or infinite contributions left out
    std::vector<uint32_t> pool;  ///< the samples with a positive weight, in order
    std::vector<double> cdf;     ///< running sums of their weights
};

/// Runs `samples` bootstrap samples in parallel (stops early when `stop` returns true;
/// b is then the mean over the samples taken, cut to whole rounds of the image when
/// stratified). The first `minSamples` are taken whatever `stop` says, unless `render`
/// (the render's own condition, of which `stop` is a phase) stops. With
/// MltSettings::stratifyBootstrap, sample i's camera subpath starts in pixel
/// i mod (width * height), which removes the image's spatial variance from b; `samples`
/// must then be a whole number of rounds of the image (the integrator rounds it up when
/// it has at least that many).
Bootstrap RunBootstrap(const MltContext& ctx, uint64_t seed, uint64_t samples,
                       ThreadPool& pool, const Stop& stop, uint64_t minSamples = 0,
                       const Stop* render = nullptr);

/// The contribution of every strategy of bootstrap sample `sample`, in a fixed order.
struct StrategyResult {
    int s, t;
    int infiniteLight;  ///< s = 0 on an escaped camera vertex: which light; else -1
    bool equiangular;   ///< s = 1's equiangular technique (path/connect.h)
    RGB L;              ///< f / p (Russian roulette included)
    double weight;      ///< power-heuristic MIS weight
};
std::vector<StrategyResult> BootstrapSample(const MltContext& ctx, uint64_t seed,
                                            uint64_t sample, uint64_t* rays);

/// Rebuilds the full path of the strategy `which` (its s, t, infiniteLight and
/// equiangular) of bootstrap sample `sample`. Empty when the strategy does not apply
/// (it does for every pool entry).
std::optional<MltPath> ReplayStrategy(const MltContext& ctx, uint64_t seed,
                                      uint64_t sample, const StrategyResult& which,
                                      uint64_t* rays);

/// A chain's first path: a pool sample chosen in proportion to its weight by u1 in
/// [0, 1), then one of its strategies in proportion to weight by u2. Empty only if the
/// pool is empty.
std::optional<MltPath> StartPath(const MltContext& ctx, const Bootstrap& bs,
                                 uint64_t seed, double u1, double u2, uint64_t* rays);

/// The weight of one strategy in b and in the pool: MIS weight * luminance(f / p); 0
/// for a non-finite or non-positive one.
double PoolWeight(const StrategyResult& r);

}  // namespace mlt
