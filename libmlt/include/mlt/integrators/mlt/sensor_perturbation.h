#pragma once
/// The sensor perturbation (Pauly et al. 2000, 5.2.1; Veach's lens perturbation): for
/// x = ... x_j-1 x_j S* x_k, where x_k is the eye, x_j+1 .. x_k-1 are singular and x_j
/// is not (a surface or medium vertex; or x_0 itself, an area light seen through the
/// singular chain), move the image point by D in a uniformly random direction, D with
/// density proportional to 1/D on [Dmin, Dmax] pixels; retrace from the eye with the
/// same modes and characteristic (perturbation.h) and reconnect y_j to x_j-1 with a
/// shadow ray.
///
/// Transition density, with respect to the measure of the regenerated vertices (area
/// at surfaces; at a medium vertex, area on the sphere of the distance the retrace
/// keeps): the raster displacement has density q(D) = p(D) / (2 pi D) per pixel^2,
/// and the raster-to-path map has Jacobian W H * DirectionPdf(w) (pixel^2 per
/// steradian, camera.h) times GeometricDensity of the retraced vertices, so
///   T(x -> y) = q(|y_raster - x_raster|) * W H * DirectionPdf(w_y) * prod |cos|/d^2 (y).
/// q is symmetric, so T(y -> x) / T(x -> y) is the ratio of the two Jacobians.

#include "mlt/integrators/mlt/mutation.h"

namespace mlt {

class SensorPerturbation : public Mutation {
public:
    MutationType Type() const override { return MutationType::Sensor; }
    std::optional<MltPath> Propose(const Sampler& s, const MltPath& x) const override;
    bool AppliesTo(const MltPath& x) const override { return ReconnectionVertex(x) >= 0; }
    double Transition(const MltContext& ctx, const MltPath& x,
                      const MltPath& y) const override;

    /// j, the vertex where the perturbed section meets the kept one; -1 when the
    /// perturbation does not apply to x.
    static int ReconnectionVertex(const MltPath& x);
};

}  // namespace mlt
