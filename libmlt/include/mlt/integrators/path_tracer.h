#pragma once
/// Unidirectional path tracer (`pt`): BSDF sampling, next-event estimation to every
/// light type, multiple importance sampling (power heuristic) between the two for area
/// and environment lights (and a sun with an angular radius), singular BSDFs, Russian
/// roulette, and `max_depth` scattering events.

#include "mlt/integrators/integrator.h"
#include "mlt/integrators/pixel_loop.h"

namespace mlt {

class PathTracer : public Integrator {
public:
    RenderResult Render(const Scene& scene, ThreadPool& pool,
                        const RenderControl& control) override;

    /// Radiance arriving at the origin of `ray` (unit direction), one sample.
    static RGB Li(const Scene& scene, Ray ray, Rng& rng, SampleCounters& counters);
};

}  // namespace mlt
