#pragma once
/// Path vertices of every kind (camera, light, surface, medium) with what the path
/// integral needs (docs/algorithm.md section 2), and the densities of sampling one vertex
/// from another in area measure (surfaces) or volume measure (media); a light vertex at
/// infinity is a direction, measured in solid angle.
///
/// Densities include propagation: reaching a medium vertex along an edge of
/// transmittance T has density avg(sigma_t T), reaching a surface (or passing to
/// infinity) has probability avg(T), channel averages as MediaSet's free flights use
/// (FreeFlight::pdf of the marching strategies). Singular (delta) scattering contributes
/// its lobe probability as its directional density, against a delta in the light-side
/// direction w_L as f(x) has it (path/measurement.h): a light-side walk samples the
/// camera-side direction w_E, so its density through a refraction is the lobe
/// probability times J = dw_L / dw_E (SingularLobeDensity). Reflections need no factor.

#include <cstdint>
#include <ostream>

#include "mlt/core/frame.h"
#include "mlt/core/spectrum.h"
#include "mlt/materials/bsdf.h"
#include "mlt/media/media_set.h"
#include "mlt/scene/scene.h"

namespace mlt {

enum class VertexType : uint8_t { Camera, Light, Surface, Medium };

struct Vertex {
    VertexType type = VertexType::Surface;
    Vec3 p;       ///< world position (a far point for a light at infinity)
    Vec3 ng;      ///< unit geometric normal on surfaces and area lights; zero
                  ///< in a medium, at the eye, point lights and at infinity
    Frame frame;  ///< surfaces: shading frame (z = ng); camera: n = forward
    const Bsdf* bsdf = nullptr;
    MediumPoint mp;                ///< medium vertices: the coefficients there
    const Light* light = nullptr;  ///< light vertices, and surface vertices on an emitter
    int lightIndex = -1;
    bool infinite =
        false;           ///< a light vertex at infinity (sun, environment, escaped ray)
    Vec3 wInf;           ///< at infinity: unit direction in which the light travels
    bool delta = false;  ///< scattered by a singular lobe: no connection here
    /// Delta vertices: the lobe's BsdfSample::f in the mode of the walk that sampled it
    /// (importance sense on light subpaths; diagnostics only: f(x) evaluates the lobe
    /// in radiance mode from the vertex's directions, path/measurement.h).
    RGB fDelta;
    float deltaPdf = 0;  ///< delta vertices: the lobe's probability
    RGB beta;            ///< subpath throughput up to this vertex (its own density in)
    RGB T{1};            ///< transmittance, for densities, of the edge from the
                         ///< previous vertex of its subpath
    double pdfFwd = 0;   ///< density of this vertex as its subpath sampled it
    double pdfRev = 0;   ///< density of this vertex sampled from the other side
    /// The subpath's partial MIS sum up to this vertex (AccumulateMisSums in
    /// path/subpath.h): what the strategies that move this vertex and those before it
    /// to the other side add to the power heuristic's denominator, relative to p_s.
    double misSum = 0;

    bool IsOnSurface() const {
        return type == VertexType::Surface || LengthSquared(ng) > 0;
    }
    /// A delta light (point, spot, delta sun): never hit by a ray.
    bool IsDeltaLight() const {
        return type == VertexType::Light && light && light->IsDelta();
    }
};

std::ostream& operator<<(std::ostream& os, const Vertex& v);

/// Surface vertex for a ray hit.
Vertex SurfaceVertex(const SurfaceInteraction& si, const RGB& beta);
/// Medium vertex at `p`.
Vertex MediumVertex(const Vec3& p, const MediumPoint& mp, const RGB& beta);
/// The eye, with beta 1 and density 1 (the pinhole's position is a delta).
Vertex CameraVertex(const Camera& camera);

/// Unit direction from a to b (towards the light for an infinite b: -b.wInf).
Vec3 DirectionTo(const Vertex& a, const Vertex& b);
/// |cos| between the normal of `v` and the unit direction `w`: 1 in a medium and at
/// point lights, the angle to the view axis at the eye.
float CosAt(const Vertex& v, const Vec3& w);
/// Density of reaching `to` along an edge of transmittance `T`: avg(sigma_t T) at a
/// medium vertex, avg(T) elsewhere.
double PropagationDensity(const Vertex& to, const RGB& T);
/// Solid-angle density `pdfDir` at `from` to a density of `to`: |cos_to| / d^2 times
/// the propagation density (solid angle times avg(T) when `to` is at infinity). Zero
/// when `to` is a delta light.
double ConvertDensity(double pdfDir, const Vertex& from, const Vertex& to, const RGB& T);

/// The singular lobe of the surface vertex `v` that scatters the unit world direction
/// wo into wi (the lobe on wi's side), as Bsdf::Sample gives it in `mode`; empty when
/// no lobe goes that way.
std::optional<BsdfSample> SingularLobe(const Vertex& v, const Vec3& wo, const Vec3& wi,
                                       TransportMode mode);
/// Probability of that lobe: Fresnel reflectance or transmittance for glass, 1 for a
/// mirror; 0 when no lobe goes that way.
float SingularLobePdf(const Vertex& v, const Vec3& wo, const Vec3& wi,
                      TransportMode mode);
/// J = (eta_E / eta_L)^2 |cos_E| / |cos_L| = dw_L / dw_E at a singular refraction
/// between the unit directions towards the light (w_L) and the camera (w_E), the eta
/// ratio from the lobe's values in radiance and importance mode for the same w_E;
/// exactly 1 for a reflection. A delta in w_E is J deltas in w_L (docs/mlt.md).
double RefractionJacobian(const Vertex& v, const Vec3& towardLight,
                          const Vec3& towardCamera);
/// The directional density of the singular lobe from wo into wi in f's measure (a
/// delta in the light-side direction, path/measurement.h): SingularLobePdf in radiance
/// mode; in importance mode (wo towards the light) times RefractionJacobian.
double SingularLobeDensity(const Vertex& v, const Vec3& wo, const Vec3& wi,
                           TransportMode mode);
/// Density with which `v` (reached from `prev`; null for the first vertex of a
/// subpath) samples `next` through an edge of transmittance T: the camera's ray
/// density, a light's emission density, a BSDF or phase density; `mode` says which
/// subpath samples (Radiance: the camera's). `v` must not be a delta vertex.
double PdfTo(const Scene& scene, const Vertex& v, const Vertex* prev, const Vertex& next,
             const RGB& T, TransportMode mode);
/// Density of `lightVertex` itself as light subpaths sample it: light pmf times the
/// area density of its origin (1 for a point), or times its direction density for an
/// infinite light.
double LightOriginDensity(const Scene& scene, const Vertex& lightVertex);
/// Density of `next` sampled by light emission from `lightVertex` (a light vertex or
/// an emissive surface) through an edge of transmittance T.
double LightDensityOfNext(const Scene& scene, const Vertex& lightVertex,
                          const Vertex& next, const RGB& T);

}  // namespace mlt
