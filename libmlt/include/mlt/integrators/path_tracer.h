#pragma once
/// Unidirectional path tracer (`pt`): BSDF sampling, next-event estimation to every
/// light type, multiple importance sampling (power heuristic) between the two for area
/// and environment lights (and a sun with an angular radius), singular BSDFs, Russian
/// roulette, and `max_depth` scattering events. In media, free-flight sampling, and
/// towards point and spot lights also equiangular distance sampling (MIS between the
/// two; path/equiangular.h).

#include "mlt/integrators/integrator.h"
#include "mlt/integrators/pixel_loop.h"

namespace mlt {

class PathTracer : public Integrator {
public:
    RenderResult Render(const Scene& scene, ThreadPool& pool,
                        const RenderControl& control) override;
};

}  // namespace mlt
