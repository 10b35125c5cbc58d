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
        if (probability_[size_t(i)] > 0) mutations_[size_t(i)] = MakeMutation(MutationType(i));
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
    const Mutation& m = mutations_.Choose(rng_.Uniform());
    MutationCounts& counts = stats_.byType[size_t(m.Type())];
    ++counts.proposed;
    ++stats_.mutations;
    Sampler s{ctx_, rng_, stats_.rays};
    const uint64_t nonFinite = NonFiniteContributions();
    std::optional<Proposal> p = m.Propose(s, x_);
    stats_.bad += NonFiniteContributions() - nonFinite;
    double a = 0;
    if (p) {
        if (!p->y.color.IsFinite() || !std::isfinite(p->transitionForward) ||
            !std::isfinite(p->transitionReverse))
            ++stats_.bad;
        else
            a = Acceptance(x_, *p);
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
