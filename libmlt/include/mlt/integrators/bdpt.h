#pragma once
/// Bidirectional path tracing (`bdpt`, Veach 1997 ch. 10) with multiple importance
/// sampling (power heuristic) over all strategies (s, t), through surfaces and
/// participating media: light subpaths from every light type, camera subpaths, light
/// tracing onto the film (t = 1), emitters hit (s = 0), next-event estimation (s = 1)
/// and inner connections. The pieces live in path/: vertices and densities
/// (vertex.h), f(x) (measurement.h), random walks (subpath.h), strategies (connect.h),
/// weights (mis.h).
///
/// Each camera sample traces one camera and one light subpath and evaluates every
/// strategy whose path has at most `max_depth` scattering events. Light-tracing splats
/// are merged in tile order (integrators/pixel_loop.h), so images are bit-identical
/// for any thread count. The media are the scene's marcher (path/propagation.h:
/// MarcherPropagation); with `--marcher delta` the MIS densities use the deterministic
/// cell model of the same media (media/cell_media.h).
/// Emission of media is collected where camera subpaths scatter, as pt does (no other
/// strategy samples it). On rays that leave glass or a mirror into media, next-event
/// estimation and the connections add equiangular distance sampling (towards the
/// light, or towards the camera vertex joined: path/connect.h, ConnectEquiangular and
/// ConnectEquiangularLight; docs/bdpt.md).

#include "mlt/integrators/integrator.h"
#include "mlt/integrators/pixel_loop.h"
#include "mlt/path/media_segment.h"
#include "mlt/path/subpath.h"

namespace mlt {

class Bdpt : public Integrator {
public:
    /// `equiangular` false leaves equiangular sampling out (tests and benchmarks
    /// compare the two).
    explicit Bdpt(bool equiangular = true) : equiangular_(equiangular) {}
    RenderResult Render(const Scene& scene, ThreadPool& pool,
                        const RenderControl& control) override;

    /// One camera sample through raster point p: returns what goes to p's pixel and
    /// appends the light-tracing splats to `counters.splats`, with equiangular sampling
    /// towards `equiangular`'s targets when given. Its numbers come from `sampler`
    /// (core/sampler.h).
    static RGB SamplePixel(const Scene& scene, const Propagation& media, Vec2 p,
                           const PixelSampler& sampler, SampleCounters& counters,
                           const EquiangularTargets* equiangular = nullptr);

private:
    bool equiangular_;
};

}  // namespace mlt
