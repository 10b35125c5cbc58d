#pragma once
/// Metropolis light transport in path space, extended to participating media (`mlt`;
/// Pauly, Kollig and Keller 2000; Veach 1997 ch. 11; docs/algorithm.md sections 4-5).
///
/// 1. Paths of one edge (emitters seen directly) are ray traced (direct.h); paths
///    from emitting media are rendered by camera subpaths (medium_emission.h); both in
///    the pixel loop of integrators/pixel_loop.h.
/// 2. A bidirectional bootstrap estimates b and fills a pool of weighted paths
///    (integrators/mlt/bootstrap.h).
/// 3. Independent chains (`chains`, each with Rng(HashSeed(seed, tag, chain))) start
///    from pool paths drawn in proportion to weight and run their share of
///    `mutations_per_pixel * pixels` mutations (integrators/mlt/chain.h) in rounds of
///    4096: one ThreadPool task per chain and round, its splats in a small buffer that
///    is added to the one film in task order, so an image is bit-identical for any
///    thread count. The film is scaled by pixels * b / (mutations done).
/// 4. A time limit or cancellation (one Stop, integrators/stop.h) stops every phase
///    (the direct and emission images after two samples a pixel, so that each has a
///    variance layer); under a time limit the
///    direct image ends by an eighth of it, the medium emission by a quarter and the
///    bootstrap by a third (counted from the start), and the scale uses the mutations
///    done. The implementation: integrators/mlt/mlt_integrator.cpp.
///
/// The media are the cell model of media/cell_media.h (exact densities).
/// Lights: area, point, spot, sun and environment; emitting media outside the chains
/// (integrators/mlt/medium_emission.h). docs/mlt.md has the whole story.
/// The statistics of the run (b, chains, mutations per second, acceptance per mutation
/// type, rejected NaN/Inf contributions) go into the image metadata under "mlt/".

#include "mlt/integrators/integrator.h"

namespace mlt {

class Mlt : public Integrator {
public:
    RenderResult Render(const Scene& scene, ThreadPool& pool,
                        const RenderControl& control) override;
};

}  // namespace mlt
