#pragma once
/// Random walks that build the camera and light subpaths of bidirectional path tracing
/// (Veach 1997, ch. 10; pbrt-v3 16.3), through surfaces and media: free flights and
/// scattering as the propagation model (path/propagation.h: the scene's marcher for
/// bdpt, the cell model for mlt's bootstrap) and MediaSet::SampleScatter, Bsdf::Sample
/// sample them, every vertex with its forward and reverse densities (path/vertex.h).

#include <cstdint>
#include <optional>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/sampler.h"
#include "mlt/path/propagation.h"
#include "mlt/path/vertex.h"

namespace mlt {

class EquiangularTargets;

/// A ray a walk cast from its vertex `from` (its index on the subpath), kept for
/// equiangular sampling on it (path/connect.h: ConnectEquiangular) whatever the
/// flight along it gave: a vertex, an absorption, or the ray leaving the scene.
struct WalkRay {
    int from = 0;
    Ray ray;   ///< as spawned at the vertex, unit direction; tMax: the surface it met
    RGB beta;  ///< the walk's throughput along it, before the flight's factor
    /// Whether equiangular sampling applies on it: the ray leaves a singular vertex
    /// (glass, a mirror), after which one strategy alone samples a medium vertex on
    /// it (next-event estimation on a camera ray, the connection on a light ray).
    /// From other vertices other strategies sample the fog next to a point light
    /// too, and the extra shadow ray did not pay
    /// (128 x 96, 6 s, 4 seeds: spot-fog's RMSE 0.0126 -> 0.0138, fog-room 0.0139 ->
    /// 0.0138; volume-caustic 0.0104 against 0.0125 when every ray had it).
    bool equiangular = false;
};

/// What the walks of one sample share. Not thread-safe (the Rng).
struct WalkContext {
    /// Every number from `rng` (mlt's walks).
    WalkContext(const Scene& s, const Propagation& m, Rng& r, uint64_t& n)
        : scene(s), media(m), sampler(PixelSampler::Independent(r)), rng(r), rays(n) {}
    /// The walks' numbers from `p` (the dimensions of core/sampler.h), the media's from
    /// its stream (bdpt's samples).
    WalkContext(const Scene& s, const Propagation& m, const PixelSampler& p, uint64_t& n)
        : scene(s), media(m), sampler(p), rng(p.Stream()), rays(n) {}

    const Scene& scene;
    const Propagation& media;  ///< the propagation model (path/propagation.h)
    PixelSampler sampler;      ///< the scattering, light and roulette numbers
    Rng& rng;                  ///< the propagation model's numbers (a variable count)
    uint64_t& rays;            ///< ray casts, closest-hit and occlusion
    /// With equiangular sampling in next-event estimation (path/connect.h): the
    /// targets, and the rays of the camera subpath the strategies join (CameraSubpath).
    const EquiangularTargets* equiangular = nullptr;
    const std::vector<WalkRay>* cameraRays = nullptr;
    const std::vector<WalkRay>* lightRays = nullptr;  ///< the same for LightSubpath
};

/// The next vertex of a walk that leaves `from` along `ray` (spawned at from, unit
/// direction): a medium interaction of the propagation model before the surface the
/// ray hits, that surface, or, with `escape` and infinite lights in the scene, the
/// light vertex at infinity the ray reaches (no light assigned: strategies pick one).
/// Its T is the edge's transmittance for densities; beta and densities are unset.
/// Empty when the ray leaves the scene otherwise or the flight is absorbed. One ray;
/// `tSurface`, when given, receives the distance of the surface it met (infinity: none).
struct Hop {
    Vertex v;
    RGB weight;  ///< the flight's throughput factor (Flight::weight)
    RGB prefix;  ///< Flight::prefix
    RGB T;       ///< the flight's transmittance estimate
};
std::optional<Hop> NextVertex(const WalkContext& ctx, const Vertex& from, const Ray& ray,
                              bool escape, float* tSurface = nullptr);

/// The ray that leaves vertex v in the unit direction w (offset off surfaces).
Ray SpawnFrom(const Vertex& v, const Vec3& w);

/// A direction sampled at a vertex.
struct ScatterSample {
    Vec3 wi;     ///< unit, world
    RGB weight;  ///< f |cos| / pdf (surfaces), sigma_s f_p / pdf (media)
};
/// Scattering event at `v` (a surface or medium vertex) for the unit direction `wo`
/// pointing back along the walk (BSDF or phase-function sampling); sets v's
/// singular-lobe fields (delta, fDelta, deltaPdf). `mode` is Importance on the light
/// side. Draws three numbers, those of `bounce` (the vertex's index on its subpath,
/// less one) and its side.
std::optional<ScatterSample> SampleScatter(const WalkContext& ctx, Vertex* v,
                                           const Vec3& wo, TransportMode mode,
                                           int bounce = 0);

/// A light vertex as light subpaths start: a light chosen in proportion to power, a
/// point and an emitted direction (Light::SampleLe). Draws six numbers.
struct LightStart {
    Vertex v;  ///< at infinity for infinite lights (p on the emission disk); beta unset
    Ray ray;   ///< the emitted ray (from p; unit direction)
    RGB Le;    ///< what the light emits along it
    float pmf = 0;     ///< probability of the light
    float pdfPos = 0;  ///< area density of the point (disk point), without pmf
    float pdfDir = 0;  ///< solid-angle density of the direction
    /// LightOriginDensity of v: pmf * pdfPos, or pmf * pdfDir at infinity.
    double OriginDensity() const;
};
std::optional<LightStart> SampleLightStart(const WalkContext& ctx);

/// Camera subpath through the raster point `pRaster`: the eye, then at most
/// `maxVertices - 1` vertices; a ray that leaves the scene ends it with a light vertex
/// at infinity when the scene has infinite lights. Returns the number of vertices.
/// `rays`, when given, receives every ray the walk cast through a scene with media, in
/// order (WalkRay).
int CameraSubpath(const WalkContext& ctx, Vec2 pRaster, int maxVertices,
                  std::vector<Vertex>* path, std::vector<WalkRay>* rays = nullptr);
/// Light subpath: a light chosen in proportion to power, an emitted ray
/// (Light::SampleLe), then at most `maxVertices - 1` further vertices. Returns the
/// number of vertices (0 when the light emits nothing). `rays` as for CameraSubpath.
int LightSubpath(const WalkContext& ctx, int maxVertices, std::vector<Vertex>* path,
                 std::vector<WalkRay>* rays = nullptr);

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
/// Its numbers are those of next-event estimation at bounce `bounce` (bdpt: ref's
/// index on the camera subpath).
std::optional<SampledLight> SampleLightVertex(const WalkContext& ctx, const Vertex& ref,
                                              int bounce = 0);
/// The same vertex for light `lightIndex` chosen with probability `pmf`, from its
/// sample `ls` (Light::SampleLi from some ref).
std::optional<SampledLight> LightVertexOf(const Scene& scene, int lightIndex,
                                          const LightLiSample& ls);

/// After a vertex is appended to `path`: pdfFwd of the new vertex, and pdfRev of the one
/// two back (sampled from the middle one coming from the new one), using the edges'
/// Vertex::T. Singular scattering counts its lobe probability both ways, each with its
/// own Fresnel term (equal in exact arithmetic), the light side's through a refraction
/// times J (path/vertex.h: SingularLobeDensity).
void LinkDensities(const Scene& scene, TransportMode mode, std::vector<Vertex>* path);
/// LinkDensities' reverse half: pdfRev of `back`, sampled from `mid` for what arrives
/// at mid from `ahead` (only its direction from mid counts).
void LinkReverse(const Scene& scene, TransportMode mode, const Vertex& mid,
                 const Vertex& ahead, Vertex* back);
/// The pdfFwd LinkDensities gives `v` sampled from `mid` (reached from `back`; null
/// for a subpath's first vertex), leaving the vertices as they are.
double ForwardDensity(const Scene& scene, TransportMode mode, const Vertex* back,
                      const Vertex& mid, const Vertex& v);

}  // namespace mlt
