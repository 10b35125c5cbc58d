#include "mlt/integrators/mlt/mutation.h"

#include <algorithm>
#include <cmath>

namespace mlt {

std::optional<Proposal> ProposeAndEvaluate(const Mutation& m, const Sampler& s,
                                           const MltPath& x) {
    std::optional<MltPath> y = m.Propose(s, x);
    if (!y) return std::nullopt;
    EvaluatePath(s.ctx.scene, &*y);
    if (!(y->luminance > 0)) return std::nullopt;
    Proposal p;
    if (SamePath(x, *y)) {
        p.transitionForward = p.transitionReverse = 1;
    } else {
        p.transitionForward = m.Transition(s.ctx, x, *y);
        p.transitionReverse = m.Transition(s.ctx, *y, x);
        if (!(p.transitionForward > 0)) return std::nullopt;
    }
    p.y = std::move(*y);
    return p;
}

double Acceptance(const MltPath& x, const Proposal& p) {
    if (!(p.y.luminance > 0) || !(p.transitionForward > 0)) return 0;
    if (!(x.luminance > 0)) return 1;
    // A product of two ratios: each of f and T may be far from 1 (f scales like
    // length^-2 per surface vertex), and their products could overflow.
    double r = (double(p.y.luminance) / double(x.luminance)) *
               (p.transitionReverse / p.transitionForward);
    if (std::isnan(r)) return 0;
    return std::min(1.0, r);
}

bool SamePath(const MltPath& x, const MltPath& y) {
    if (x.v.size() != y.v.size()) return false;
    for (size_t i = 0; i < x.v.size(); ++i)
        if (!SameVertex(x.v[i], y.v[i])) return false;
    return true;
}

}  // namespace mlt
