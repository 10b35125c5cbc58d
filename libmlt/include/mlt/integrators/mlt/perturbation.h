#pragma once
/// What the perturbations (sensor, light, propagation) share (docs/algorithm.md 5; Pauly
/// et al. 2000, 5.2): the size distribution p(D) proportional to 1/D on [Dmin, Dmax],
/// and the deterministic retrace of a path section with the same scattering modes and
/// characteristic: each singular vertex is found again on a singular surface and
/// scatters by the same lobe (reflection stays reflection), the last vertex is a
/// non-singular surface point again or, if it was in a medium, the point at the same
/// distance along the new ray.
///
/// A retrace maps a low-dimensional perturbation (a raster point, a direction) to the
/// regenerated vertices; its Jacobian, with respect to the path-space measure of the
/// regenerated vertices (delta factors dropped as path/vertex.h does), is the product
/// over them of |cos| / d^2 (1 / d^2 at a medium vertex, whose distance the retrace
/// keeps), GeometricDensity below, for a retrace from the eye; a retrace towards the
/// eye drops deltas in the camera-side directions, and its refractions take J each
/// (RefractionJacobians). No propagation or lobe probability enters: the retrace
/// samples neither.

#include <optional>
#include <vector>

#include "mlt/integrators/mlt/path_state.h"

namespace mlt {

/// D = dmin (dmax / dmin)^u, distributed with density 1 / (D ln(dmax / dmin)).
double SamplePerturbationSize(double dmin, double dmax, float u);
/// The density of SamplePerturbationSize at D (0 outside [dmin, dmax]).
double PerturbationSizePdf(double D, double dmin, double dmax);

/// Whether the singular vertex v of a path scatters by reflection between the two
/// unit directions (both on the same side of its surface).
bool Reflects(const Vertex& v, const Vec3& wa, const Vec3& wb);

/// The vertices to regenerate, in trace order, with what the retrace must reproduce.
struct RetraceStep {
    const Vertex* pattern;  ///< the vertex of x
    bool reflect = false;   ///< singular vertices: the lobe
    float distance = 0;     ///< medium vertex: distance from the previous vertex
};

struct Retraced {
    std::vector<Vertex> v;  ///< regenerated vertices, in trace order
    std::vector<RGB> T;     ///< T[i]: edge into v[i] from its predecessor
};

/// Follows the ray from `origin` along the unit direction `w` through `steps`, in
/// `mode` (Radiance when tracing from the eye). Empty when a vertex cannot be
/// reproduced (another kind of surface, a surface before a medium vertex's distance,
/// a medium vertex outside the media, a lobe that no longer exists).
std::optional<Retraced> Retrace(const Sampler& s, const Vertex& origin, Vec3 w,
                                const std::vector<RetraceStep>& steps,
                                TransportMode mode);

/// prod over the vertices v[first], v[first + step], ..., v[last] of |cos| / d^2 at
/// each, d the distance from its predecessor v[i - step] (step = +1 or -1).
double GeometricDensity(const std::vector<Vertex>& v, int first, int last, int step);

/// prod of RefractionJacobian (path/vertex.h) over the singular vertices among
/// v[first .. last] of a path ordered light to eye: what turns the density of a retrace
/// towards the eye (deltas in the camera-side directions) into f's measure (deltas in
/// the light-side directions). 1 without refractions.
double RefractionJacobians(const std::vector<Vertex>& v, int first, int last);

/// The retrace steps for x.v[first], x.v[first + step], ..., x.v[last], each reached
/// from x.v[i - step].
std::vector<RetraceStep> RetraceSteps(const MltPath& x, int first, int last, int step);

}  // namespace mlt
