#pragma once
/// The progressive tile loop shared by the pixel-based integrators (pt, bdpt):
/// passes of a few samples per pixel over 16x16 tiles in parallel. The random numbers
/// of sample s of pixel p come from Rng(HashSeed(seed, p, s)) only, so the image is
/// bit-identical for any thread count. Stops between pixels on cancel or deadline (Stop);
/// pixels keep their own sample counts, so a partial pass is still a correct average.

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/integrators/integrator.h"
#include "mlt/integrators/stop.h"
#include "mlt/scene/film.h"

namespace mlt {

/// A contribution to the raster point `p` rather than to the sample's own pixel (the
/// light-tracing strategies of BDPT). Must be finite and non-negative.
struct Splat {
    Vec2 p;
    RGB value;
};

/// Per-task counters, summed into RenderStats, and the task's splats.
struct SampleCounters {
    uint64_t rays = 0;
    uint64_t bad = 0;
    /// Splats of this task's samples, in sample order. RenderPixels adds them to the film
    /// in tile order (so the image does not depend on the thread count) and scales them
    /// by (pixel count / samples taken): the splats of one sample estimate the whole
    /// image.
    std::vector<Splat> splats;
};

/// How the tile loop runs. Integrators without splats need none of it.
struct PixelLoopOptions {
    /// Tiles rendered between two merges of their splats into the film; bounds the
    /// memory splats take. 0 = a whole pass. Does not change the image.
    int tilesPerBatch = 0;
};

/// One camera sample: returns the radiance for the raster point it chooses itself
/// (from `rng`) inside pixel (x, y).
using PixelSampleFn =
    std::function<RGB(int x, int y, Rng& rng, SampleCounters& counters)>;

/// Runs `spp` samples per pixel of `fn` into a film and returns the resolved image
/// with stats. Non-finite or negative results are counted as bad and replaced by 0.
RenderResult RenderPixels(const Scene& scene, ThreadPool& pool,
                          const RenderControl& control, const PixelSampleFn& fn,
                          const PixelLoopOptions& options = {});

/// Sample ranges [first, end) of the passes over the image: 1, 1, 2, 4, ... up to 16
/// samples per pass, so that an early stop still covers the whole image evenly.
std::vector<std::pair<int, int>> MakePasses(int spp);

}  // namespace mlt
