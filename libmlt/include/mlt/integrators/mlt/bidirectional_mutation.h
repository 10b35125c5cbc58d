#pragma once
/// The bidirectional mutation (Veach 1997, 11.4.2; Pauly et al. 2000, 5.2), which
/// alone makes the chain ergodic. From x = x_0 ... x_k (x_k the eye, never deleted):
///
/// 1. delete a section: kd >= 1 edges, chosen with weights 1/4, 1/2, 2^-kd (kd >= 3)
///    over [1, k+1], then its place uniformly: the vertices x_l+1 .. x_m-1 go, m = l +
///    kd, l in [-1, k - kd] (l = -1 deletes the light vertex too; kd = 1 needs l >= 0);
/// 2. choose the added length ka (edges) with weight 1/2 for ka = kd and 0.15 * 2^-(j-1)
///    for |ka - kd| = j >= 1, keeping 3 to max_depth + 2 vertices (ka = kd = 1 would
///    reproduce x and is left out);
/// 3. choose how many of the ka - 1 new vertices grow from the light side, ls, uniformly
///    in [0, ka - 1] (ls = 0 when l = 0: a kept light vertex has no emission sampler of
///    its own point), and grow them by scattering and propagation events
///    (integrators/mlt/walk.h): from x_l (or from a new light sample when l = -1) and
///    from x_m (a camera ray for a uniform raster point when x_m is the eye);
/// 4. join the two ends by a shadow ray (s = l + 1 + ls light-side vertices; s = 0:
///    the eye side must end on an emitter).
///
/// T(x -> y) sums, over every way the mutation can produce y, the probability of the
/// discrete choices times the density of the added vertices, which for split ls is
/// prod_{l < i < s} pL[i] * prod_{s <= i < l + ka} pE[i] (FullPathDensities of y; zero
/// when strategy s cannot connect, at a singular vertex). The ways are the maximal
/// common prefix and suffix of x and y, and in addition l = -1 when x_0 = y_0 is a
/// delta-position light (regenerated, it lands on the same point).

#include "mlt/integrators/mlt/mutation.h"

namespace mlt {

class BidirectionalMutation : public Mutation {
public:
    MutationType Type() const override { return MutationType::Bidirectional; }
    std::optional<MltPath> Propose(const Sampler& s, const MltPath& x) const override;
    bool AppliesTo(const MltPath& x) const override { return x.Vertices() >= 3; }
    double Transition(const MltContext& ctx, const MltPath& x,
                      const MltPath& y) const override;

    /// The probability of deleting kd edges from a path of n vertices, and of then
    /// adding ka (maxVertices bounds the new length). Exposed for tests.
    static double DeletionProbability(int kd, int n);
    static double AdditionProbability(int ka, int kd, int n, int maxVertices);
    /// The number of places l for a deletion of kd edges from a path of k edges.
    static int DeletionPlaces(int kd, int k);
};

}  // namespace mlt
