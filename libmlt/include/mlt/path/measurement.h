#pragma once
/// The measurement contribution f(x) of a whole path (docs/algorithm.md section 2):
///
///   f(x) = Le(x0 -> x1) prod_i G(x_i <-> x_i+1) T(x_i <-> x_i+1)
///          prod_{0<i<k} f(x_i-1 -> x_i -> x_i+1) We(x_k-1 -> x_k)
///
/// with the generalised geometry term (cosine 1 at medium vertices, no distance factor
/// towards a light at infinity), sigma_s f_p at medium vertices and transmittance on
/// every edge. Vertices are ordered from the light (x0) to the camera (x_k).
/// Singular vertices contribute their lobe's value in radiance mode, a delta in the
/// light-side direction w_L, evaluated from the vertex's directions (whichever walk made
/// the vertex): f is a function of the path alone, in one measure. The densities of
/// path/vertex.h are in that measure (light-side ones through refractions times J), so
/// f(x) / p(x) equals either subpath's throughput (docs/mlt.md, "Refraction"). BDPT's
/// connections are made of the same factors (path/connect.h).

#include <functional>
#include <vector>

#include "mlt/path/vertex.h"

namespace mlt {

/// Transmittance of the edge between two path vertices (either may be at infinity).
using EdgeTransmittance = std::function<RGB(const Vertex& a, const Vertex& b)>;

/// Le(x0 -> x1): what `light` (a light vertex or an emissive surface) emits towards
/// `next`.
RGB EmissionFactor(const Vertex& light, const Vertex& next);
/// The scattering factor at `v` in the radiance sense: light arrives from `towardLight`
/// and leaves towards `towardCamera`. f_s on surfaces, sigma_s f_p in media, the
/// radiance-mode lobe value (BsdfSample::f) at singular vertices.
RGB ScatterFactor(const Scene& scene, const Vertex& v, const Vertex& towardLight,
                  const Vertex& towardCamera);
/// We(x_k-1 -> x_k): the importance the eye receives from `prev`.
RGB ImportanceFactor(const Scene& scene, const Vertex& eye, const Vertex& prev);
/// G(a <-> b) T for an edge of transmittance T (visibility is the caller's).
RGB EdgeFactor(const Vertex& a, const Vertex& b, const RGB& T);

/// f(x) of `path` (light to camera, at least two vertices, the last one the eye),
/// with the transmittance of each edge from `T`. Visibility is assumed.
RGB MeasurementContribution(const Scene& scene, const std::vector<Vertex>& path,
                            const EdgeTransmittance& T);

}  // namespace mlt
