#pragma once
/// Stage 3 of 3: integrators turn a Scene into an image. Implementations (listed in
/// integrators/integrators.h): PathTracer (`pt`), Bdpt (`bdpt`), Metropolis (`mlt`).

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "mlt/core/image.h"
#include "mlt/core/rng.h"
#include "mlt/integrators/error_figure.h"
#include "mlt/parallel/parallel.h"
#include "mlt/scene/scene.h"

namespace mlt {

/// How a render is steered from outside: cancellation (Ctrl-C), a time limit, and
/// progress reports. A cancelled or timed-out render still returns a valid image of
/// the work done. (The scene's render.target_error is the other stop condition.)
/// A render's state as named binary parts and header values (shard_file.h holds them on
/// disk): what a shard gives mlt-merge, or what a stopped render needs to resume.
struct RenderState {
    std::map<std::string, std::string> header, parts;
    bool Empty() const { return parts.empty(); }
};

/// Part `index` of `count` of a render (docs/farm.md): the sample groups of the pixel
/// loop (pt, bdpt) or the chain groups (mlt) g with g mod count = index. Merged, the
/// parts give the whole render's image bit for bit (mlt-merge).
struct Shard {
    int index = 0, count = 1;
    /// The render is a shard: it fills RenderResult::shard.
    bool active = false;
    bool Owns(int group) const { return group % count == index; }
};

/// About one pixel in `stride`, to which a pt or bdpt render may be confined: `auto`'s
/// pilots measure an integrator's error on a scene too slow for a whole image in their
/// share of the time (auto_select.h). Each pixel has a number u in [0, 1) and is in when
/// u < 1 / stride, so that a subset holds every larger stride's (two pilots compare
/// their images on the pixels both rendered). The pixels in runs of kRun (y * width + x)
/// are the run's kRun strata (j + jitter) / kRun in an order (an odd multiplier and an
/// offset mod kRun) and with a jitter hashed from the run and `seed`: every run holds
/// its share, so the subset follows the image's regions (a fixed hash of the pixel
/// alone put 11 to 15% more of door-slit's noisy pixels in its 1-in-8 and 1-in-12
/// subsets, every seed, and bdpt's pilot predicted that much too high), and another
/// seed draws other pixels.
struct PixelSubset {
    int stride = 1;
    uint64_t seed = 0;
    static constexpr uint64_t kRun = 64;
    bool Active() const { return stride > 1; }
    double U(uint64_t pixel) const {
        const uint64_t h = HashSeed(seed ^ 0x6d6c742d73756273ULL, pixel / kRun);
        const uint64_t j = pixel % kRun, odd = (h | 1) % kRun, offset = (h >> 8) % kRun;
        const double jitter = double((h >> 16) & 0xffff) / 65536.0;
        return (double((odd * j + offset) % kRun) + jitter) / double(kRun);
    }
    bool Contains(uint64_t pixel) const { return stride <= 1 || U(pixel) * stride < 1; }
    /// The pixels of an image of `pixels` pixels in the subset.
    uint64_t Count(uint64_t pixels) const {
        uint64_t n = 0;
        for (uint64_t i = 0; i < pixels; ++i) n += Contains(i) ? 1 : 0;
        return n;
    }
};

struct RenderControl {
    const std::atomic<bool>* cancel = nullptr;  ///< render stops soon after it turns true
    double timeLimit = 0;                       ///< seconds, 0 = none
    /// No cap on samples or mutations: the render runs until the time limit, the target
    /// error or cancel (the pilots of `auto`). Needs one of the first two.
    bool uncapped = false;
    /// Render only this part (not with a target error or uncapped).
    Shard shard;
    /// pt, bdpt: stop only between batches of whole tiles, and fill
    /// RenderResult::checkpoint when stopped early, so that `resume` can continue it
    /// (docs/farm.md).
    bool checkpoint = false;
    /// Continue the render whose checkpoint this is (same scene and settings).
    const RenderState* resume = nullptr;
    /// pt and bdpt: the time limit does not stop the render before every pixel has
    /// this many samples (whole passes), so that it has an error figure (`auto`'s
    /// pilots: 8, for the halves of the groups), unless `minSppTimeLimit` seconds
    /// (0 = none) have passed; cancel stops it in any case.
    int minSpp = 0;
    double minSppTimeLimit = 0;
    /// pt and bdpt: render only these pixels (not with a shard, a checkpoint or resume).
    /// The image and its variance layer are 0 elsewhere; the error figure is that of
    /// the subset's pixels in a whole render at the same samples a pixel (the splats'
    /// variance counted at the density a whole render would give them).
    PixelSubset subset;
    /// Called with the fraction of the work done, from any thread (must be thread-safe).
    std::function<void(double)> progress;
    /// Called with the error figure of the image so far after each whole-image round
    /// (a pass of pt or bdpt, a round of mlt's chains), from one thread at a time.
    std::function<void(const ErrorFigure&)> error;
};

/// Why a render ended.
enum class StopReason { Done, TargetError, TimeLimit, Cancelled };
const char* ToString(StopReason r);

/// Whether a render of `rd` has no sample (`mlt`: mutation) cap: asked for by
/// `control`, or a target error with no render.spp (mutations_per_pixel) given.
bool Uncapped(const RenderDesc& rd, const RenderControl& control, bool mlt);

/// What a render did, for the log and the EXR metadata.
struct RenderStats {
    uint64_t samples = 0;     ///< camera samples (pt, bdpt) or mutations (mlt)
    uint64_t rays = 0;        ///< ray casts, closest-hit and occlusion
    uint64_t badSamples = 0;  ///< NaN, Inf or negative contributions, dropped
    double seconds = 0;
    bool interrupted = false;  ///< stopped by the time limit or cancellation
    double sppDone = 0;        ///< mean samples per pixel actually taken
    StopReason stoppedBy = StopReason::Done;
    ErrorFigure error;  ///< of the image returned (error_figure.h)
};

/// The image carries its variance layer when the integrator could estimate it (two or
/// more samples in every pixel, two or more chain groups), and in its metadata
/// "error/method" how it was estimated or why not (docs/accuracy.md).
struct RenderResult {
    Image image;
    RenderStats stats;
    /// A shard's state for mlt-merge; empty unless RenderControl::shard is active.
    RenderState shard;
    /// With RenderControl::checkpoint, a render stopped early: what resumes it.
    RenderState checkpoint;
};

class Integrator {
public:
    virtual ~Integrator() = default;
    /// Renders `scene` with its own render settings. Thread-safe only in the sense that
    /// it uses `pool` for its threads; one Render at a time per Integrator.
    virtual RenderResult Render(const Scene& scene, ThreadPool& pool,
                                const RenderControl& control) = 0;
};

/// The integrator named `name` ("pt"); throws InputError naming `field` otherwise.
std::unique_ptr<Integrator> MakeIntegrator(const std::string& name,
                                           const std::string& file,
                                           const std::string& field);

}  // namespace mlt
