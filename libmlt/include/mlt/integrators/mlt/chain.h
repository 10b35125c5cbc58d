#pragma once
/// One Markov chain of Metropolis light transport (docs/algorithm.md, 4): mutations
/// chosen by constant weights, accepted with a(x -> y), and expected-value splatting
/// (Veach 1997, 11.5): each step deposits (1 - a) at x's image point and a at y's, each
/// as f / luminance(f), so that the film sums to the number of steps; the integrator
/// scales it by b / (number of steps). Not thread-safe: one chain per task.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "mlt/integrators/mlt/mutation.h"
#include "mlt/integrators/mlt/splat_buffer.h"

namespace mlt {

/// The mutations of a render and the probabilities of choosing each. Immutable.
class MutationSet {
public:
    /// The mutations with a positive weight (at least one).
    explicit MutationSet(const MutationWeights& weights);
    /// The mutation for a uniform `u` in [0, 1).
    const Mutation& Choose(float u) const;
    double Probability(MutationType t) const { return probability_[size_t(t)]; }
    /// The mutation for `u` among those that apply to x (Mutation::AppliesTo), chosen
    /// in proportion to their weights; null when none applies.
    const Mutation* Choose(float u, const MltPath& x) const;
    /// The probability that Choose(u, x) picks type t: its weight over the weights of
    /// the mutations that apply to x (0 when t does not apply).
    double Probability(MutationType t, const MltPath& x) const;

private:
    std::array<std::unique_ptr<Mutation>, kMutationTypes> mutations_;
    std::array<double, kMutationTypes> probability_{};
};

/// Per mutation type: how often proposed (chosen), and accepted.
struct MutationCounts {
    uint64_t proposed = 0, accepted = 0;
    double acceptanceSum = 0;  ///< sum of a over the proposals (0 for failed ones)
};

struct ChainStats {
    std::array<MutationCounts, kMutationTypes> byType{};
    uint64_t mutations = 0;
    uint64_t bad = 0;  ///< NaN or infinite contributions rejected
    uint64_t rays = 0;
    void Add(const ChainStats& o);
};

class Chain {
public:
    Chain(const MltContext& ctx, const MutationSet& mutations, MltPath start, Rng rng);
    /// One mutation; splats into `splats` when it is not null.
    void Step(SplatBuffer* splats);
    const MltPath& Current() const { return x_; }
    const Rng& Random() const { return rng_; }
    const ChainStats& Stats() const { return stats_; }
    /// The statistics since the last call (or the start), and resets them.
    ChainStats TakeStats() {
        ChainStats s = stats_;
        stats_ = ChainStats{};
        return s;
    }

private:
    void Splat(const MltPath& p, double weight, SplatBuffer* splats);

    const MltContext& ctx_;
    const MutationSet& mutations_;
    MltPath x_;
    Rng rng_;
    ChainStats stats_;
};

}  // namespace mlt
