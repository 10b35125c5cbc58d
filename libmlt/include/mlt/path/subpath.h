#pragma once
/// Random walks that build the camera and light subpaths of bidirectional path tracing
/// (Veach 1997, ch. 10; pbrt-v3 16.3), through surfaces and media: free flights and
/// scattering exactly as the path tracer samples them (MediaSet::SampleFreeFlight,
/// SampleScatter, Bsdf::Sample), every vertex with its forward and reverse densities
/// (path/vertex.h).

#include <cstdint>
#include <optional>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/path/vertex.h"

namespace mlt {

/// The transmittance that densities use, per edge. With a marching strategy it is the
/// marcher's own estimate (the one the free flight or the connection produced), so the
/// densities are exactly what FreeFlight::pdf reports. Delta tracking has no density
/// of its distances: then a deterministic equidistant march of the same media, always
/// in the same direction along an edge, stands in for it, so MIS weights stay a
/// function of the path alone (and still sum to one). Thread-safe.
class PdfTransmittance {
public:
    explicit PdfTransmittance(const Scene& scene);
    /// For the edge a-b whose estimate, by the scene's marcher, is `estimate`.
    RGB Edge(const Vec3& a, const Vec3& b, const RGB& estimate) const;
    /// For the edge from `a` to infinity in the unit direction `w`.
    RGB ToInfinity(const Vec3& a, const Vec3& w, const RGB& estimate) const;
    bool Deterministic() const { return bool(march_); }

private:
    const Scene& scene_;
    std::optional<MediaSet> march_;  // set under delta tracking
};

/// What the walks of one sample share. Not thread-safe (the Rng).
struct WalkContext {
    const Scene& scene;
    const PdfTransmittance& pdfT;
    Rng& rng;
    uint64_t& rays;  ///< ray casts, closest-hit and occlusion
};

/// Camera subpath through the raster point `pRaster`: the eye, then at most
/// `maxVertices - 1` vertices; a ray that leaves the scene ends it with a light vertex
/// at infinity when the scene has infinite lights. Returns the number of vertices.
int CameraSubpath(const WalkContext& ctx, Vec2 pRaster, int maxVertices,
                  std::vector<Vertex>* path);
/// Light subpath: a light chosen in proportion to power, an emitted ray
/// (Light::SampleLe), then at most `maxVertices - 1` further vertices. Returns the
/// number of vertices (0 when the light emits nothing).
int LightSubpath(const WalkContext& ctx, int maxVertices, std::vector<Vertex>* path);

/// Fills Vertex::misSum along a subpath once its densities are final (both subpath
/// functions call it): with r_k = pdfRev_k / pdfFwd_k and c_k whether a connection
/// between vertex k and the one before it is possible (light subpaths: x0 counts as
/// non-singular, and k = 0 stands for hitting x0; the camera's k = 0 is the pinhole,
/// misSum 0), misSum_k = r_k^2 (c_k + misSum_{k-1}). The power heuristic of a
/// connection then costs O(1) instead of O(path length) (path/connect.cpp).
void AccumulateMisSums(bool cameraSubpath, std::vector<Vertex>* path);

/// The light subpath vertex x0 for a light sampled from `ref` (Light::SampleLi), as
/// next-event estimation picks it; its beta is Le / (pmf * solid-angle density), the
/// emission towards `ref` included. Empty when nothing arrives.
struct SampledLight {
    Vertex vertex;
    float distance = 0;  ///< to the light; infinity for infinite lights
    Vec3 wi;             ///< unit, from ref towards the light
};
std::optional<SampledLight> SampleLightVertex(const WalkContext& ctx, const Vertex& ref);

/// Russian roulette as the path tracer plays it, from the fourth bounce, on a walk's own
/// throughput (the product of its propagation and scattering weights, 1 at the start
/// for light subpaths too): continues with probability max(throughput), dividing both
/// throughput and beta by it. False when the walk ends.
bool SurvivesRoulette(int bounces, RGB* throughput, RGB* beta, Rng& rng);

/// After a vertex is appended to `path`: pdfFwd of the new vertex, and pdfRev of the one
/// two back (sampled from the middle one coming from the new one), using the edges'
/// Vertex::T. Singular scattering counts its lobe probability both ways, each with its
/// own Fresnel term (equal in exact arithmetic), the light side's through a refraction
/// times J (path/vertex.h: SingularLobeDensity).
void LinkDensities(const Scene& scene, TransportMode mode, std::vector<Vertex>* path);

}  // namespace mlt
