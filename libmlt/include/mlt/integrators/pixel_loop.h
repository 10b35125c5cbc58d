#pragma once
/// The one pixel loop of the integrators (pt's and bdpt's images, mlt's direct and
/// medium-emission images; not mlt's chains): progressive passes of a few samples per
/// pixel over 16x16 tiles in parallel. The random numbers of sample s of pixel p come
/// from its PixelSampler (core/sampler.h) over Rng(HashSeed(seed, p, s)) only, with
/// `sobol` point s / G of group s mod G's sequences (G the sample groups,
/// sample_groups.h), so the image is bit-identical for any thread count and shard; the
/// loop draws the sample's raster point (GetPixel2D). Stops between
/// pixels when its Stop says so; pixels keep their own sample counts, so a partial pass
/// is still a correct average.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/sampler.h"
#include "mlt/integrators/integrator.h"
#include "mlt/integrators/stop.h"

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
    /// The sample group (sample_groups.h) of each splat, set by the loop, not by `fn`.
    std::vector<uint8_t> splatGroups;
};

/// How the tile loop runs. pt and bdpt take the scene's sample count and seed.
struct PixelLoopOptions {
    /// Tiles rendered between two merges of their splats into the film; bounds the
    /// memory splats take. 0 = a whole pass. Does not change the image.
    int tilesPerBatch = 0;
    /// Only these sample groups (integrator.h); not with probeCells, uncapped or a
    /// target error.
    Shard shard;
    /// Stop only between batches of whole tiles (2 per thread unless tilesPerBatch), and
    /// when stopped early put in the result's checkpoint the groups, the pass and the
    /// tiles of it done, so that `resume` continues it to the same image bit for bit.
    bool checkpoint = false;
    /// A checkpoint of this render (same scene, samples, seed and options) to continue.
    const RenderState* resume = nullptr;
    /// Samples per pixel; 0 = the scene's `spp`.
    int spp = 0;
    /// No cap: passes of 16 samples until the Stop or the target error (not with
    /// `stratify`, whose cells need the count).
    bool uncapped = false;
    /// Stop after the first whole pass (from 8 samples on) whose error figure is
    /// reliable and at most this; 0 = none.
    double targetError = 0;
    /// Called with the error figure after each whole pass from 8 samples on, when set.
    std::function<void(const ErrorFigure&)> figure;
    /// The seed of the sample streams; empty = the scene's `seed`.
    std::optional<uint64_t> seed;
    /// Sample s of a pixel in its own cell of a ceil(sqrt(spp))^2 grid over the pixel
    /// (the pixel's own rotation of a fixed order of the cells, so that each sample is
    /// uniform over the pixel whatever the stop); otherwise uniform over the pixel.
    bool stratify = false;
    /// Only these pixels (integrator.h); not with a shard, checkpoint, resume or
    /// probeCells.
    PixelSubset subset;
    /// Where the samples' numbers come from (core/sampler.h); pt and bdpt take the
    /// scene's render.sampler.
    SamplerKind sampler = SamplerKind::Independent;
    /// With `stratify` and a square spp: `fn` is (nearly) a function of the raster point
    /// alone (mlt's direct image), so that the sample groups would overstate the
    /// variance many times over; complete pixels whose samples differ take it from probes
    /// of their cells instead (sample_groups.h).
    bool probeCells = false;
    /// The passes up to this many samples a pixel run whole whatever the Stop: 1 so
    /// that every pixel is an estimate, 2 so that it has a variance too...
    int minSpp = 0;
    /// ... unless (when > 0) this many seconds have passed since the Stop's start, or it
    /// is cancelled.
    double minSppTimeLimit = 0;
    /// Called with the fraction of the samples taken after each whole row of a tile,
    /// from any thread; uncapped, with the larger of the time limit's fraction used
    /// and (target / figure)^2 after each pass.
    std::function<void(double)> progress;
};

/// The options of an integrator's own image (pt, bdpt): the scene's samples and
/// target error, `control`'s progress, error reports and cap.
PixelLoopOptions ImageOptions(const Scene& scene, const RenderControl& control);

/// One camera sample through the raster point `p` (in the pixel the loop is at), whose
/// random numbers come from `sampler` (the loop has drawn p from its GetPixel2D).
using PixelSampleFn =
    std::function<RGB(Vec2 p, const PixelSampler& sampler, SampleCounters& counters)>;

/// Runs the samples per pixel of `options` of `fn` into a film and returns the resolved
/// image with stats (interrupted: fewer samples than asked for). Non-finite or negative
/// results are counted as bad and replaced by 0. The image's variance layer comes from
/// independent groups of samples (sample_groups.h; none when a pixel has fewer than
/// two samples), its method in the metadata "error/method". With stratified samples the
/// groups are not independent and the layer overestimates the variance: it is about that
/// of as many unstratified samples. The stats' error figure is that of the image (from
/// 8 samples a pixel on, reliable or not: error_figure.h).
RenderResult RenderPixels(const Scene& scene, ThreadPool& pool, const Stop& stop,
                          const PixelSampleFn& fn, const PixelLoopOptions& options = {});

/// The tiles of the next batch when the stop is checked only between batches (a
/// checkpointed render): as many as fit in the `secondsLeft` of a time limit at the
/// last batch's wall seconds per tile and sample, `samples` a pixel each, within
/// [least, most]; `most` without a limit or before any batch (rate 0). So a render
/// ends within about one tile per thread of its limit, where a fixed batch of bdpt
/// (16 tiles of 16 samples) took up to 2.4 s on cloud-box at 128 x 128.
int64_t PacedBatch(double secondsLeft, double secondsPerTileSample, int samples,
                   int64_t least, int64_t most);

}  // namespace mlt
