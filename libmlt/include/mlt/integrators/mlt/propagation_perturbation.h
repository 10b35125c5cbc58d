#pragma once
/// The propagation perturbation (Pauly et al. 2000, 5.2.2), the paper's mutation for
/// media: when x_k-1 is a medium vertex, move it along the line x_k-2 x_k-1 (either way,
/// with equal probability) by D, with density proportional to 1/D on [Dmin, Dmax] times
/// the length one pixel spans at x_k-1; join the new vertex to the eye with one shadow
/// ray (a second one only when the move goes beyond x_k-1, to check the extended edge).
/// Rejected when x_k-1 is not in a medium or y_k-1 falls outside the media.
///
/// Acceptance ratio. Only x_k-1 moves, along the ray from x_k-2 in the fixed unit
/// direction u. Write x_k-1 = x_k-2 + r u: in spherical coordinates about x_k-2 the
/// volume element is dV = r^2 dr dw. The move keeps w and changes r, so it is a
/// Metropolis step for the conditional target of r given w, whose density with respect
/// to dr is f(x) r^2 (the volume density f times the Jacobian of dV with respect to
/// dr dw). The proposal density in r is q(r -> r') = 1/2 p(|r' - r|; s(x)), so
///   a(x -> y) = min(1, f(y) r_y^2 q(r_y -> r_x) / (f(x) r_x^2 q(r_x -> r_y))).
/// Equivalently, relative to volume measure on the pencil of lines through x_k-2, the
/// proposal has density T(x -> y) = q(r_x -> r_y) / r_y^2: the density along the line
/// from x_k-2 carries r^2. The size law p(D; s) = 1 / (D ln(Dmax / Dmin)) on
/// [s Dmin, s Dmax] is scale free: for the same |r' - r| both directions have the same
/// q whenever the distance lies in both ranges (s depends on the path: the pixel
/// footprint at x_k-1), and the ratio reduces to f(y) r_y^2 / (f(x) r_x^2).

#include "mlt/integrators/mlt/mutation.h"

namespace mlt {

class PropagationPerturbation : public Mutation {
public:
    MutationType Type() const override { return MutationType::Propagation; }
    std::optional<MltPath> Propose(const Sampler& s, const MltPath& x) const override;
    bool AppliesTo(const MltPath& x) const override { return Applies(x); }
    /// q(r_x -> r_y) / r_y^2 (see above); 0 unless y is x with x_k-1 moved along the
    /// line from x_k-2.
    double Transition(const MltContext& ctx, const MltPath& x,
                      const MltPath& y) const override;

    /// Whether the perturbation applies: x_k-1 is a medium vertex, x_k-2 a point (not a
    /// light at infinity).
    static bool Applies(const MltPath& x);
    /// s(x): the world length one pixel spans at x_k-1 (the unit of D).
    static double Scale(const MltContext& ctx, const MltPath& x);
};

}  // namespace mlt
