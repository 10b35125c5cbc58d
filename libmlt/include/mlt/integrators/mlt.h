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
///    variance layer); under a time limit the phases before the chains end at the
///    shares of MltStartup (counted from the start), and the scale uses the mutations
///    done. The implementation: integrators/mlt/mlt_integrator.cpp.
///
/// The media are the cell model of media/cell_media.h (exact densities).
/// Lights: area, point, spot, sun and environment; emitting media outside the chains
/// (integrators/mlt/medium_emission.h). docs/mlt.md has the whole story.
/// The statistics of the run (b, chains, mutations per second, acceptance per mutation
/// type, rejected NaN/Inf contributions) go into the image metadata under "mlt/".

#include <cstdint>

#include "mlt/integrators/integrator.h"
#include "mlt/scene/scene_desc.h"

namespace mlt {

/// Under a time limit, the start-up takes about a tenth of it: the phases before the
/// chains end at these fractions of the limit, counted from the start (each after one
/// whole pass over the image, the bootstrap after one whole round, unless that takes
/// half the limit); the bootstrap's batches running at its end finish after it.
struct MltStartup {
    static constexpr double kDirect = 0.02;     ///< the directly seen emitters
    static constexpr double kEmission = 0.04;   ///< the light of emitting media
    static constexpr double kBootstrap = 0.09;  ///< b and the chains' start pool
    static constexpr double kFirstRound = 0.5;
};

/// The bootstrap samples of a render of `pixels` pixels: `bootstrap_samples` when
/// given, else mutations / 200 within [4096, 100000] (a bootstrap sample costs 5 to 25
/// mutations on the shipped scenes, so this is 2.5% to 12% of the chains' time); when
/// at least one a pixel, rounded up to whole rounds of the image (stratified).
uint64_t MltBootstrapSamples(const RenderDesc& rd, uint64_t pixels);

class Mlt : public Integrator {
public:
    RenderResult Render(const Scene& scene, ThreadPool& pool,
                        const RenderControl& control) override;
};

}  // namespace mlt
