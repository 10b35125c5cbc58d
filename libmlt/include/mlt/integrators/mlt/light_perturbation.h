#pragma once
/// The light perturbation (Pauly et al. 2000, 5.2.1; Veach's caustic perturbation):
/// for x = ... x_j S* x_k-1 x_k, where x_j is not singular (a surface or medium vertex,
/// or the light x_0), x_j+1 .. x_k-2 are singular and x_k-1 is not, rotate the
/// direction x_j -> x_j+1 by an angle theta in a uniformly random azimuth, theta with
/// density proportional to 1/theta on [Dmin, Dmax] times the angle of a pixel at the
/// image centre (the sensor perturbation's distribution, in angle); retrace towards the
/// eye with the same modes and characteristic (perturbation.h), and join y_k-1 to the
/// eye (a new image point).
///
/// Transition density, with respect to the measure of the regenerated vertices (area
/// at surfaces, area on the sphere of the kept distance at a medium vertex; at singular
/// vertices f's deltas in the light-side directions): the direction has solid-angle
/// density p(theta) / (2 pi sin theta), symmetric in x and y, and the retrace has
/// Jacobian GeometricDensity times J at each refraction (RefractionJacobians), so
///   T(x -> y) = p(theta) / (2 pi sin theta) * prod |cos| / d^2 (y_j+1 .. y_k-1)
///               * prod J (refractions among y_j+1 .. y_k-2).

#include "mlt/integrators/mlt/mutation.h"

namespace mlt {

class LightPerturbation : public Mutation {
public:
    MutationType Type() const override { return MutationType::Light; }
    std::optional<MltPath> Propose(const Sampler& s, const MltPath& x) const override;
    bool AppliesTo(const MltPath& x) const override { return PerturbedVertex(x) >= 0; }
    double Transition(const MltContext& ctx, const MltPath& x,
                      const MltPath& y) const override;

    /// j, the vertex whose outgoing direction is perturbed; -1 when the perturbation
    /// does not apply to x.
    static int PerturbedVertex(const MltPath& x);
};

}  // namespace mlt
