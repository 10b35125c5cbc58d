#pragma once
/// The strategies (s, t) of bidirectional path tracing: join the first s vertices of a
/// light subpath to the first t of a camera subpath (path/subpath.h) and weight the
/// result by multiple importance sampling (path/mis.h).
///
/// - s = 0: the camera subpath ends on an emitter (an area light, or at infinity).
/// - s = 1: next-event estimation: a light vertex sampled afresh from x_{t-1}
///   (Light::SampleLi); with t = 1 that is from the eye, and the result is a splat.
/// - t = 1: light tracing: the light vertex x_{s-1} seen by the eye, a splat.
/// - otherwise a connection edge between two non-singular vertices.
///
/// Next-event estimation from a medium vertex also has a second technique
/// (ConnectEquiangular): the camera-side vertex sampled equiangularly towards the light
/// point on the ray the free flight went along (Kulla and Fajardo 2012), as pt does.
/// The two share strategy s = 1's weight by the power heuristic over their distance
/// densities (MediaSegment::NextEventShares): MIS nested in the strategy's, so that the
/// other strategies' weights need no segment. It takes the 1/r^2 of a point or spot
/// light off the paths that only s = 1 samples (a light seen through glass in fog).
///
/// The unweighted contribution is f(x) / p_{s,t}(x), made of the subpaths' throughputs
/// and the factors of path/measurement.h at the connection. Transmittance along the
/// connection edge is estimated by the propagation model that sampled the subpaths
/// (path/propagation.h).

#include <optional>
#include <vector>

#include "mlt/path/mis.h"
#include "mlt/path/subpath.h"

namespace mlt {

struct Contribution {
    RGB L;               ///< unweighted: f(x) / p_{s,t}(x)
    double weight = 0;   ///< MIS weight of the strategy for this path
    bool splat = false;  ///< t = 1: belongs at pRaster, not at the sample's pixel
    Vec2 pRaster;
    RGB Tconn{1};  ///< transmittance estimate of the connection edge
    /// The light vertex of s = 1 (sampled by the connection itself).
    std::optional<Vertex> sampledLight;
    /// ConnectEquiangular: the camera-side vertex it sampled (in place of camera[t-1]),
    /// its edge's transmittance from camera[t-2] in its T.
    std::optional<Vertex> cameraVertex;
    /// ConnectEquiangularLight: the light-side vertex it sampled (in place of
    /// light[s-1]), its edge's transmittance estimate from light[s-2] in its T.
    std::optional<Vertex> lightVertex;
};

/// Strategy (s, t) for light[0 .. s-1] and camera[0 .. t-1]. For s = 0 on a camera
/// vertex at infinity, `infiniteLight` names which infinite light (an index into
/// Scene::Lights()) is evaluated: each is a strategy of its own. Empty when the
/// strategy does not apply or carries nothing. `densities`, when given, receives the
/// full path's densities used for the weight.
std::optional<Contribution> Connect(const WalkContext& ctx,
                                    const std::vector<Vertex>& light, int s,
                                    const std::vector<Vertex>& camera, int t,
                                    int infiniteLight = -1,
                                    PathDensities* densities = nullptr);

/// Strategy s = 1 with the camera-side vertex sampled equiangularly on `ray` (one of
/// ctx.cameraRays) towards a light point sampled as next-event estimation samples it:
/// the path light, x, camera[ray.from .. 0], so t = ray.from + 2. Its weight is s = 1's
/// times its share against free flight. Empty without ctx.equiangular, or where
/// equiangular sampling does not aim. The numbers are those of bounce t - 1.
std::optional<Contribution> ConnectEquiangular(const WalkContext& ctx,
                                               const std::vector<Vertex>& camera,
                                               const WalkRay& ray,
                                               PathDensities* densities = nullptr);

/// Strategy (s, t) with the light-side vertex sampled equiangularly on `ray` (one of
/// ctx.lightRays) towards camera[t-1], then joined to it: the path light[0 ..
/// ray.from], x, camera[t-1 .. 0], so s = ray.from + 2; for t = 1 a splat, as light
/// tracing's (the eye's importance has the same 1/d^2). Its weight is (s, t)'s times
/// its share against free flight. Empty without ctx.equiangular, where equiangular
/// sampling does not aim, or when camera[t-1] cannot be joined. Its distance comes
/// from the propagation model's stream.
std::optional<Contribution> ConnectEquiangularLight(
    const WalkContext& ctx, const std::vector<Vertex>& light, const WalkRay& ray,
    const std::vector<Vertex>& camera, int t, PathDensities* densities = nullptr);

/// The densities of the full path of strategy (s, t) that joins qs = x_{s-1} (the
/// last of light[0 .. s-1], or a light vertex sampled for s = 1; null for s = 0) to
/// pt = x_s (the last of camera[0 .. t-1]): the subpaths' own pdfFwd and pdfRev, then
/// the four densities the connection changes (pbrt-v3 16.3.4), with `Tc` the
/// transmittance of the connection edge for densities (Propagation::DensityT).
void ConnectionDensities(const Scene& scene, const std::vector<Vertex>& light, int s,
                         const Vertex* qs, const std::vector<Vertex>& camera, int t,
                         const Vertex& pt, const RGB& Tc, PathDensities* d);

/// The full path of a strategy, light to camera (for tests, and MLT): light[0 .. s-1]
/// (or the contribution's sampled light when s = 1), then camera[t-1 .. 0] (the
/// contribution's camera and light vertices in place of camera[t-1] and light[s-1]
/// when it has them).
std::vector<Vertex> FullPath(const std::vector<Vertex>& light, int s,
                             const std::vector<Vertex>& camera, int t,
                             const Contribution& c);

}  // namespace mlt
