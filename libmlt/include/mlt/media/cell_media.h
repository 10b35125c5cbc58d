#pragma once
/// The participating media as Metropolis light transport sees them: a deterministic
/// model in which the measurement contribution f(x) and every proposal density are
/// exact functions of the path (the acceptance ratio needs both; a stochastic
/// transmittance estimate, or a marching lattice that starts where each ray enters the
/// media, would make them functions of the ray instead).
///
/// - Homogeneous media are exact: their coefficients at the point, their spans in
///   closed form.
/// - Grid (VDB) media are constant in each cell of a world-space lattice of spacing
///   `h = step * finest voxel size` (the scene's marcher step), anchored at the world
///   origin: sigma(p) = sigma(centre of the cell holding p). Along any segment the
///   optical depth is then an exact sum over the cells a 3D DDA crosses, the same from
///   either end, and free flights sample exactly the density avg_c(sigma_c T_c) that
///   path/vertex.h (PropagationDensity) states, with the coefficients of the vertex's
///   own cell. Consistent as the step goes to zero (docs/mlt.md discusses the bias).
///
/// Free flights of chromatic media pick one channel uniformly and sample its distance;
/// the density is the channel average (one-sample MIS), as MediaSet does. The spans
/// of the media, their coefficient sums and the optical-depth arithmetic are
/// MediaSet's own. Immutable and thread-safe. Emission is not modelled: the chains
/// never count it (medium emission is rendered outside them,
/// integrators/mlt/medium_emission.h).

#include <functional>
#include <vector>

#include "mlt/core/ray.h"
#include "mlt/media/media_set.h"

namespace mlt {

/// A free flight in the cell model.
struct CellFlight {
    bool scattered = false;  ///< an interaction before tMax
    float t = 0;             ///< its distance along the ray (tMax when not scattered)
    RGB T{1};                ///< transmittance from the ray origin to t
    /// Density of t (scattered: avg(sigma_t T)), or the probability avg(T) of passing.
    double pdf = 1;
    MediumPoint mp;  ///< coefficients of the interaction's cell
};

class CellMedia {
public:
    /// The media of `media`, with cells of `stepVoxels` times the finest voxel.
    CellMedia(const MediaSet& media, float stepVoxels);

    bool Empty() const { return set_.Empty(); }
    /// Cell spacing in world units (infinity when every medium is homogeneous).
    float CellSize() const { return h_; }
    /// Coefficients at the world point p: homogeneous media at p, grids at the centre
    /// of p's cell.
    MediumPoint At(const Vec3& p) const;
    /// Transmittance of the segment a-b (world), the same either way (it is always
    /// marched from the lexicographically smaller end).
    RGB Transmittance(const Vec3& a, const Vec3& b) const;
    /// Optical depth (per channel) of `ray` (unit direction) from 0 to tMax (infinity
    /// allowed: an unbounded medium then gives an infinite depth).
    RGB OpticalDepth(const Ray& ray, float tMax) const;
    /// Transmittance from a to infinity along the unit direction w.
    RGB TransmittanceToInfinity(const Vec3& a, const Vec3& w) const;
    /// Free flight along `ray` (unit direction) in [0, tMax]: `uChannel` picks the
    /// channel, `uDistance` the distance. `prefixDepth` is the optical depth already
    /// crossed before the ray origin (light from infinity entering at an emission
    /// disk): a collision there is no interaction at all (scattered false, pdf 0),
    /// and T and pdf include it.
    CellFlight SampleFreeFlight(const Ray& ray, float tMax, float uChannel,
                                float uDistance, const RGB& prefixDepth = RGB(0)) const;

    /// A piece of a ray on which the total sigma_t is constant.
    struct Piece {
        float t0, t1;
        RGB sigma_t;
        Vec3 cellCentre;  ///< where grid media were evaluated (p for homogeneous only)
    };
    /// The pieces of `ray` (unit direction) in [0, tMax] with non-zero media, in order.
    /// Exposed for tests.
    void Pieces(const Ray& ray, float tMax, std::vector<Piece>* out) const;
    /// Visits the pieces in order until `visit` returns false (streamed, so that an
    /// early stop skips the cells of the rest of the ray). `visit` must not re-enter.
    void ForEachPiece(const Ray& ray, float tMax,
                      const std::function<bool(const Piece&)>& visit) const;

private:
    Vec3 CellCentre(const Vec3& p) const;

    const MediaSet& set_;
    float h_;
};

}  // namespace mlt
