#pragma once
/// The mutation interface of Metropolis light transport (docs/algorithm.md section 5).
/// Implementations, one file each: BidirectionalMutation, SensorPerturbation,
/// LightPerturbation, PropagationPerturbation (integrators/mlt/mutations.h lists them).
///
/// A mutation proposes y from the chain's current path x and states its transition
/// density T(x -> y); the chain accepts with a(x -> y) = min(1, f(y) T(y -> x) /
/// (f(x) T(x -> y))). Transition densities are with respect to the measure the move
/// lives in: the path-space measure of the regenerated vertices (area or volume, delta
/// factors dropped as path/vertex.h does) for the bidirectional mutation; for the
/// perturbations, which move the path on a lower-dimensional family (a raster point, a
/// direction, a distance along a line), the measure of that family, written out in
/// each file. Only the ratio T(y -> x) / T(x -> y) enters the acceptance, and a
/// mutation's Transition is the same function whichever way it is called, so detailed
/// balance holds by construction once the stated T is the density of the proposals
/// (the tests histogram them).
///
/// Mutations are immutable and thread-safe; the Sampler carries the chain's Rng.

#include <optional>

#include "mlt/integrators/mlt/path_state.h"
#include "mlt/scene/mutation_kinds.h"

namespace mlt {

struct Proposal {
    MltPath y;
    double transitionForward = 0;  ///< T(x -> y)
    double transitionReverse = 0;  ///< T(y -> x)
};

class Mutation {
public:
    virtual ~Mutation() = default;
    virtual MutationType Type() const = 0;
    /// Proposes y from x: its vertices and edge transmittances, not yet evaluated
    /// (ProposeAndEvaluate does that once for every mutation); empty when the mutation
    /// does not apply to x or the proposal fails (the chain counts both as rejections).
    virtual std::optional<MltPath> Propose(const Sampler& s, const MltPath& x) const = 0;
    /// T(x -> y), as Propose samples y from x; 0 when it cannot produce y from x.
    virtual double Transition(const MltContext& ctx, const MltPath& x,
                              const MltPath& y) const = 0;
    /// Whether x has the structure the mutation needs (a medium vertex to move, a
    /// vertex to rotate about, ...): a property of x alone, which the chain uses to
    /// choose only among the mutations that can move x.
    virtual bool AppliesTo(const MltPath& x) const = 0;
};

/// y proposed by `m` from x, evaluated (f, luminance, image point), with T(x -> y) and
/// T(y -> x) from m.Transition: empty when f(y) = 0 or T(x -> y) = 0. A y that repeats
/// x exactly (a mutation may regenerate the only point light) gets T = 1 both ways.
std::optional<Proposal> ProposeAndEvaluate(const Mutation& m, const Sampler& s,
                                           const MltPath& x);

/// a(x -> y) = min(1, f(y) T(y -> x) / (f(x) T(x -> y))), with f the luminance.
double Acceptance(const MltPath& x, const Proposal& p);

/// Whether two paths have the same vertices (a proposal may reproduce x exactly, e.g.
/// by regenerating the only point light; it is then accepted).
bool SamePath(const MltPath& x, const MltPath& y);

}  // namespace mlt
