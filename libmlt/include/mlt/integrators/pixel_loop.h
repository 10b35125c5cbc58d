#pragma once
/// The progressive tile loop shared by the pixel-based integrators (pt, bdpt):
/// passes of a few samples per pixel over 16x16 tiles in parallel. The random numbers
/// of sample s of pixel p come from Rng(HashSeed(seed, p, s)) only, so the image is
/// bit-identical for any thread count. Stops between pixels on cancel or deadline;
/// pixels keep their own sample counts, so a partial pass is still a correct average.

#include <cstdint>
#include <functional>

#include "mlt/core/rng.h"
#include "mlt/integrators/integrator.h"
#include "mlt/scene/film.h"

namespace mlt {

/// Per-task counters, summed into RenderStats.
struct SampleCounters {
    uint64_t rays = 0;
    uint64_t bad = 0;
};

/// One camera sample: returns the radiance for the raster point it chooses itself
/// (from `rng`) inside pixel (x, y).
using PixelSampleFn = std::function<RGB(int x, int y, Rng& rng, SampleCounters& counters)>;

/// Runs `spp` samples per pixel of `fn` into a film and returns the resolved image
/// with stats. Non-finite or negative results are counted as bad and replaced by 0.
RenderResult RenderPixels(const Scene& scene, ThreadPool& pool, const RenderControl& control,
                          const PixelSampleFn& fn);

}  // namespace mlt
