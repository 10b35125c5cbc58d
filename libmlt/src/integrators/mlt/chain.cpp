#include "mlt/integrators/mlt/chain.h"

#include <cmath>

#include "mlt/core/error.h"
#include "mlt/integrators/mlt/mutations.h"

namespace mlt {

MutationSet::MutationSet(const MutationWeights& weights) {
    double total = 0;
    for (double w : weights) total += std::max(0.0, w);
    MLT_CHECK(total > 0);
    for (int i = 0; i < kMutationTypes; ++i) {
        probability_[size_t(i)] = std::max(0.0, weights[size_t(i)]) / total;
        if (probability_[size_t(i)] > 0)
            mutations_[size_t(i)] = MakeMutation(MutationType(i));
    }
}

const Mutation& MutationSet::Choose(float u) const {
    double acc = 0;
    int last = 0;
    for (int i = 0; i < kMutationTypes; ++i) {
        if (!mutations_[size_t(i)]) continue;
        acc += probability_[size_t(i)];
        last = i;
        if (double(u) < acc) return *mutations_[size_t(i)];
    }
    return *mutations_[size_t(last)];
}

const Mutation* MutationSet::Choose(float u, const MltPath& x) const {
    double total = 0;
    for (int i = 0; i < kMutationTypes; ++i)
        if (mutations_[size_t(i)] && mutations_[size_t(i)]->AppliesTo(x))
            total += probability_[size_t(i)];
    double acc = 0;
    const Mutation* last = nullptr;
    for (int i = 0; i < kMutationTypes; ++i) {
        const Mutation* m = mutations_[size_t(i)].get();
        if (!m || !m->AppliesTo(x)) continue;
        acc += probability_[size_t(i)];
        last = m;
        if (double(u) * total < acc) return m;
    }
    return last;
}

double MutationSet::Probability(MutationType t, const MltPath& x) const {
    const Mutation* chosen = mutations_[size_t(t)].get();
    if (!chosen || !chosen->AppliesTo(x)) return 0;
    double total = 0;
    for (int i = 0; i < kMutationTypes; ++i)
        if (mutations_[size_t(i)] && mutations_[size_t(i)]->AppliesTo(x))
            total += probability_[size_t(i)];
    return probability_[size_t(t)] / total;
}

void ChainStats::Add(const ChainStats& o) {
    for (size_t i = 0; i < byType.size(); ++i) {
        byType[i].proposed += o.byType[i].proposed;
        byType[i].accepted += o.byType[i].accepted;
        byType[i].acceptanceSum += o.byType[i].acceptanceSum;
    }
    mutations += o.mutations;
    bad += o.bad;
    rays += o.rays;
}

Chain::Chain(const MltContext& ctx, const MutationSet& mutations, MltPath start, Rng rng)
    : ctx_(ctx), mutations_(mutations), x_(std::move(start)), rng_(rng) {}

void Chain::Splat(const MltPath& p, double weight, SplatBuffer* splats) {
    if (!splats || !(weight > 0)) return;
    RGB v = p.color * float(weight);
    if (!v.IsFinite() || v.HasNegative()) {
        ++stats_.bad;
        return;
    }
    splats->Add(p.pRaster, v);
}

void Chain::Step(SplatBuffer* splats) {
    const Mutation* chosen = mutations_.Choose(rng_.Uniform(), x_);
    ++stats_.mutations;
    if (!chosen) {  // no mutation with a positive weight can move x: the chain stays
        Splat(x_, 1, splats);
        return;
    }
    const Mutation& m = *chosen;
    MutationCounts& counts = stats_.byType[size_t(m.Type())];
    ++counts.proposed;
    Sampler s{ctx_, rng_, stats_.rays};
    const uint64_t nonFinite = NonFiniteContributions();
    std::optional<Proposal> p = ProposeAndEvaluate(m, s, x_);
    stats_.bad += NonFiniteContributions() - nonFinite;
    double a = 0;
    if (p) {
        if (!p->y.color.IsFinite() || !std::isfinite(p->transitionForward) ||
            !std::isfinite(p->transitionReverse))
            ++stats_.bad;
        else {
            // The choice of mutation depends on the path (only those that apply), so
            // its probability at either end enters the ratio with T (as in Mitsuba's
            // MLT): a = min(1, f(y) P(m | y) T(y -> x) / (f(x) P(m | x) T(x -> y))).
            p->transitionForward *= mutations_.Probability(m.Type(), x_);
            p->transitionReverse *= mutations_.Probability(m.Type(), p->y);
            a = Acceptance(x_, *p);
        }
    }
    counts.acceptanceSum += a;
    Splat(x_, 1 - a, splats);
    if (a > 0) Splat(p->y, a, splats);
    if (a > 0 && rng_.Uniform() < a) {
        x_ = std::move(p->y);
        ++counts.accepted;
    }
}

}  // namespace mlt
