#pragma once
/// The paths of one edge for Metropolis light transport: the emitters and infinite
/// lights the eye sees directly, attenuated by the media (the cell model the chains
/// use). They are not in the chains or in b (bootstrap.h); this image is added to the
/// chains' one.

#include <cstdint>

#include "mlt/integrators/integrator.h"
#include "mlt/integrators/mlt/path_state.h"
#include "mlt/integrators/stop.h"
#include "mlt/parallel/parallel.h"

namespace mlt {

/// The camera samples per pixel of the direct image of `scene`: mutations_per_pixel / 8
/// clamped to [16, 256] and rounded up to a square.
int DirectSpp(const Scene& scene);

/// Ray traces the paths of one edge with `spp` samples per pixel, stratified, in the
/// one pixel loop (pixel_loop.h, streams from HashSeed(seed, tag)). The first sample
/// of every pixel is always taken; after it `stop` ends the render between pixels.
RenderResult RenderDirect(const MltContext& ctx, uint64_t seed, int spp, ThreadPool& pool,
                          const Stop& stop);

}  // namespace mlt
