#include "mlt/integrators/pixel_loop.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "mlt/core/error.h"
#include "mlt/core/math.h"
#include "mlt/integrators/sample_groups.h"

namespace mlt {
namespace {

constexpr int kTileSize = 16;
constexpr uint64_t kStrataTag = 0x6d6c742d73747261ULL;  // "mlt-stra"
constexpr uint64_t kProbeTag = 0x6d6c742d70726f62ULL;   // "mlt-prob"

struct Tile {
    int x0, y0, x1, y1;
};

std::vector<Tile> MakeTiles(int width, int height) {
    std::vector<Tile> tiles;
    for (int y = 0; y < height; y += kTileSize)
        for (int x = 0; x < width; x += kTileSize)
            tiles.push_back(
                {x, y, std::min(x + kTileSize, width), std::min(y + kTileSize, height)});
    return tiles;
}

/// The samples of pass k over the image: 1, 1, 2, 4, ... up to 16, so that an early
/// stop still covers the whole image evenly.
int PassSize(int k) { return k == 0 ? 1 : k > 5 ? 16 : 1 << (k - 1); }

/// The sample count that stands for "no cap" (an int: sample indices are ints).
constexpr int kUncappedSpp = std::numeric_limits<int>::max();

/// A step through the n cells of a pixel that visits each once (coprime to n) and
/// jumps far between consecutive samples (about 0.618 n).
int CellStride(int n) {
    if (n <= 2) return 1;
    int stride = std::max(1, int(std::lround(0.618 * n)));
    while (std::gcd(stride, n) != 1) ++stride;
    return stride % n;
}

/// The cells along each side of a pixel: ceil(sqrt(spp)) when stratified, else 1.
int CellsX(const PixelLoopOptions& o, int spp) {
    return o.stratify ? int(std::ceil(std::sqrt(double(spp)))) : 1;
}

/// The cells to probe (sample_groups.h): all spp of them when asked for, the samples
/// are stratified and fill the cells, else none.
int ProbedCells(const PixelLoopOptions& o, int spp) {
    const int cells = CellsX(o, spp) * CellsX(o, spp);
    return o.probeCells && cells > 1 && cells == spp ? cells : 0;
}

/// Probe pairs of a pixel of n cells: n / 4 (at least 2), so that the pairs that land in
/// the cells an edge crosses (about sqrt(n) of n) grow with the resolution.
int ProbePairs(int cells) { return std::max(2, cells / 4); }

/// The pixels the loop renders: the subset's, or all.
double RenderedPixels(const PixelLoopOptions& o, const SampleGroups& g) {
    const uint64_t pixels = uint64_t(g.Width()) * uint64_t(g.Height());
    return double(o.subset.Active() ? o.subset.Count(pixels) : pixels);
}

/// The samples a pixel of a complete render takes in `shard`'s groups.
double OwnedSamples(const Shard& shard, const SampleGroups& g, int spp) {
    const int groups = g.Groups();
    double n = 0;
    for (int k = 0; k < groups; ++k)
        if (shard.Owns(k)) n += double(spp / groups + (k < spp % groups ? 1 : 0));
    return n;
}

/// Everything the tasks of one render share.
struct Loop {
    Loop(const Scene& scene, const PixelSampleFn& f, const PixelLoopOptions& o,
         const Stop& st, SampleGroups& g, int samples)
        : fn(f),
          options(o),
          stop(st),
          groups(g),
          seed(o.seed.value_or(scene.Render().seed)),
          width(g.Width()),
          spp(samples),
          cellsX(CellsX(o, spp)),
          cells(cellsX * cellsX),
          stride(CellStride(cells)),
          probed(ProbedCells(o, spp) > 0),
          totalSamples(RenderedPixels(o, g) * OwnedSamples(o.shard, g, spp)) {}

    const PixelSampleFn& fn;
    const PixelLoopOptions& options;
    const Stop& stop;
    SampleGroups& groups;  // the image and its variance
    const uint64_t seed;
    const int width, spp;
    const int cellsX, cells, stride;  // stratification: cellsX^2 cells per pixel
    const bool probed;                // ProbeCells in the last pass
    const double totalSamples;
    double secondsPerTileSample = 0;  // the last batch's wall time (PacedBatch)
    std::atomic<uint64_t> samplesDone{0};
};

/// The cell of sample s0 of a pixel: (offset + s0 * stride) mod n, with the pixel's own
/// offset, uniform over the n cells, so that each sample's cell is uniform whatever s.
/// Sample s0 + 1 is in the next cell, NextCell.
int FirstCell(const Loop& loop, uint64_t pixel, int s0) {
    if (loop.cells <= 1) return 0;
    const uint64_t n = uint64_t(loop.cells);
    const uint64_t offset = HashSeed(loop.seed, kStrataTag, pixel) % n;
    return int((offset + uint64_t(s0) * uint64_t(loop.stride)) % n);
}

int NextCell(const Loop& loop, int k) {
    k += loop.stride;
    return k >= loop.cells ? k - loop.cells : k;
}

/// A raster point uniform in cell k of pixel (x, y) (the whole pixel without cells).
Vec2 RasterPoint(const Loop& loop, int x, int y, int k, const PixelSampler& sampler) {
    const Vec2 u = sampler.GetPixel2D();
    if (loop.cells <= 1) return Vec2(float(x) + u.x, float(y) + u.y);
    const int cy = k / loop.cellsX, cx = k - cy * loop.cellsX;
    const float n = float(loop.cellsX);
    return Vec2(float(x) + (float(cx) + u.x) / n, float(y) + (float(cy) + u.y) / n);
}

/// The probes of pixel (x, y) (sample_groups.h): ProbePairs pairs of samples, both of
/// a pair in one cell chosen uniformly, with streams of their own; their splats and bad
/// values are dropped (they are not in the image), their rays counted.
void ProbeCells(const Loop& loop, int x, int y, SampleCounters& counters) {
    const uint64_t pixel = uint64_t(y) * uint64_t(loop.width) + uint64_t(x);
    const uint64_t base = HashSeed(loop.seed, kProbeTag, pixel);
    const int pairs = ProbePairs(loop.cells);
    SampleCounters scratch;
    double spread[3] = {0, 0, 0};
    for (uint64_t j = 0; j < uint64_t(pairs); ++j) {
        const int k = int(HashSeed(base, j) % uint64_t(loop.cells));
        RGB v[2];
        for (uint64_t i = 0; i < 2; ++i) {
            Rng rng(HashSeed(base, j, i + 1));
            const PixelSampler sampler = PixelSampler::Independent(rng);
            v[i] = loop.fn(RasterPoint(loop, x, y, k, sampler), sampler, scratch);
            if (!v[i].IsFinite() || v[i].HasNegative()) v[i] = RGB(0);
        }
        for (int c = 0; c < 3; ++c) spread[c] += 0.5 * Sqr(double(v[0][c] - v[1][c]));
    }
    counters.rays += scratch.rays;
    loop.groups.SetProbes(size_t(pixel), spread[0] / pairs, spread[1] / pairs,
                          spread[2] / pairs);
}

/// The numbers of sample s of `pixel` (in `group`) over its stream `rng`: with `sobol`
/// point s / G of the group's own scrambled sequences (G groups: sample s is the
/// (s / G)-th of its group), so that each group is an independent randomised
/// (0,2)-sequence and a shard renders the same numbers as the whole render.
PixelSampler SampleSampler(const Loop& loop, uint64_t pixel, int s, int group, Rng& rng) {
    if (loop.options.sampler != SamplerKind::Sobol) return PixelSampler::Independent(rng);
    const uint32_t index = uint32_t(s / loop.groups.Groups());
    return PixelSampler::Sobol(PixelSampler::SobolScramble(loop.seed, pixel, group),
                               index, rng);
}

/// Samples [s0, s1) of pixel (x, y) into the film and their groups; each sample's
/// splats are tagged with its group. A stratified pixel's last pass probes its cells.
void RenderPixel(const Loop& loop, int x, int y, int s0, int s1,
                 SampleCounters& counters) {
    const uint64_t pixel = uint64_t(y) * uint64_t(loop.width) + uint64_t(x);
    if (!loop.options.subset.Contains(pixel)) return;
    for (int s = s0, k = FirstCell(loop, pixel, s0); s < s1; ++s, k = NextCell(loop, k)) {
        const int group = loop.groups.GroupOf(s);
        if (!loop.options.shard.Owns(group)) continue;
        Rng rng(HashSeed(loop.seed, pixel, uint64_t(s)));
        const PixelSampler sampler = SampleSampler(loop, pixel, s, group, rng);
        const Vec2 p = RasterPoint(loop, x, y, k, sampler);
        RGB L = loop.fn(p, sampler, counters);
        if (!L.IsFinite() || L.HasNegative()) {
            ++counters.bad;
            L = RGB(0);
        }
        loop.groups.AddSample(size_t(pixel), s, L);
        counters.splatGroups.resize(counters.splats.size(), uint8_t(group));
    }
    if (loop.probed && s1 == loop.spp && loop.groups.Varied(size_t(pixel)))
        ProbeCells(loop, x, y, counters);
}

/// Samples [s0, s1) of every pixel of tile t, row by row, until `stop` (when it may).
void RenderTile(Loop& loop, const Tile& t, int s0, int s1, const Stop* stop,
                SampleCounters& counters) {
    for (int y = t.y0; y < t.y1 && !(stop && stop->Stopped()); ++y) {
        int x = t.x0;
        for (; x < t.x1 && !(stop && (*stop)()); ++x)
            RenderPixel(loop, x, y, s0, s1, counters);
        // The row's pixel samples counted at once (one atomic add per row, not per
        // pixel); progress after each whole row.
        uint64_t rowPixels = uint64_t(x - t.x0);
        if (loop.options.subset.Active()) {
            rowPixels = 0;
            for (int i = t.x0; i < x; ++i)
                rowPixels += loop.options.subset.Contains(uint64_t(y) * loop.width + i);
        }
        const uint64_t rowSamples = rowPixels * uint64_t(s1 - s0);
        const uint64_t done = loop.samplesDone.fetch_add(rowSamples) + rowSamples;
        if (loop.options.progress && !loop.options.uncapped && x == t.x1)
            loop.options.progress(double(done) / loop.totalSamples);
    }
}

void AddCounters(SampleCounters&& from, SampleCounters* to) {
    to->rays += from.rays;
    to->bad += from.bad;
    if (to->splats.empty()) {
        to->splats = std::move(from.splats);
        to->splatGroups = std::move(from.splatGroups);
        return;
    }
    to->splats.insert(to->splats.end(), from.splats.begin(), from.splats.end());
    to->splatGroups.insert(to->splatGroups.end(), from.splatGroups.begin(),
                           from.splatGroups.end());
}

/// One pass, samples [s0, s1) of every pixel, from tile `first` on, in batches of
/// tiles; splats go to the film in tile order after each batch, whatever thread made
/// them. With `wholeTiles` the stop is checked before each batch only. Returns the end
/// of the tiles done whole.
int64_t RenderPass(Loop& loop, ThreadPool& pool, const std::vector<Tile>& tiles, int s0,
                   int s1, const Stop* stop, int64_t first, bool wholeTiles,
                   std::vector<SampleCounters>* tileCounters) {
    const int64_t n = int64_t(tiles.size());
    const int64_t batch = loop.options.tilesPerBatch > 0 ? loop.options.tilesPerBatch
                          : wholeTiles                   ? 2 * int64_t(pool.Threads())
                                                         : n;
    const Stop* tileStop = wholeTiles ? nullptr : stop;
    const int64_t least = std::min(batch, int64_t(pool.Threads()));
    int64_t b0 = first;
    for (int64_t b1; b0 < n; b0 = b1) {
        if (stop && (wholeTiles ? (*stop)() : stop->Stopped())) break;
        const int64_t size = wholeTiles && stop ? PacedBatch(stop->SecondsLeft(),
                                                             loop.secondsPerTileSample,
                                                             s1 - s0, least, batch)
                                                : batch;
        b1 = std::min(n, b0 + size);
        const auto start = std::chrono::steady_clock::now();
        pool.ParallelFor(b1 - b0, [&](int64_t bi) {
            // Counted in the task and added to the tile's at the end: the integrator
            // bumps `rays` on every ray, and neighbouring tiles' counters share a
            // cache line, which two threads would otherwise pass back and forth.
            SampleCounters counters;
            RenderTile(loop, tiles[size_t(b0 + bi)], s0, s1, tileStop, counters);
            AddCounters(std::move(counters), &(*tileCounters)[size_t(b0 + bi)]);
        });
        for (int64_t ti = b0; ti < b1; ++ti) {
            SampleCounters& c = (*tileCounters)[size_t(ti)];
            for (size_t j = 0; j < c.splats.size(); ++j)
                loop.groups.AddSplat(c.splatGroups[j], c.splats[j].p, c.splats[j].value);
            std::vector<Splat>().swap(c.splats);
            std::vector<uint8_t>().swap(c.splatGroups);
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                .count();
        loop.secondsPerTileSample = seconds / (double(b1 - b0) * double(s1 - s0));
        if (!wholeTiles && stop && stop->Stopped()) return b0;  // b0's batch is partial
    }
    return std::min(b0, n);
}

/// Where a render stands: pass `pass`, of which tiles [0, tile) are done, and what
/// earlier runs of it (before a checkpoint) counted.
struct Cursor {
    int pass = 0;
    int64_t tile = 0;
    uint64_t rays = 0, bad = 0;
    double seconds = 0;
};

/// The cursor and groups of `state` (a checkpoint of this loop); InputError naming
/// "checkpoint" when it does not fit.
Cursor ReadCheckpoint(const RenderState& state, size_t tiles, SampleGroups* groups) {
    auto num = [&](const char* key) {
        auto it = state.header.find(key);
        if (it == state.header.end())
            throw InputError("", "checkpoint", std::string("no ") + key);
        return std::stod(it->second);
    };
    Cursor c;
    c.pass = int(num("loop_pass"));
    c.tile = int64_t(num("loop_tile"));
    c.rays = uint64_t(num("loop_rays"));
    c.bad = uint64_t(num("loop_bad"));
    c.seconds = num("loop_seconds");
    auto it = state.parts.find("groups");
    if (it == state.parts.end()) throw InputError("", "checkpoint", "no sample groups");
    SampleGroups g = SampleGroups::Load(it->second, "checkpoint");
    if (g.Width() != groups->Width() || g.Height() != groups->Height() ||
        g.Groups() != groups->Groups() || c.pass < 0 || c.tile < 0 ||
        c.tile > int64_t(tiles))
        throw InputError("", "checkpoint", "does not fit this render");
    *groups = std::move(g);
    return c;
}

void WriteCheckpoint(const Cursor& c, const SampleGroups& groups, RenderState* state) {
    char buf[64];
    auto put = [&](const char* key, double v) {
        std::snprintf(buf, sizeof buf, "%.17g", v);
        state->header[key] = buf;
    };
    put("loop_pass", c.pass);
    put("loop_tile", double(c.tile));
    put("loop_rays", double(c.rays));
    put("loop_bad", double(c.bad));
    put("loop_seconds", c.seconds);
    state->parts["groups"] = groups.Save();
}

int SamplesPerPixel(const Scene& scene, const PixelLoopOptions& o) {
    MLT_CHECK(!(o.uncapped && o.stratify));
    return o.uncapped ? kUncappedSpp : o.spp > 0 ? o.spp : scene.Render().spp;
}

/// `v`'s values at the pixels of `subset` (all of them when it is not active).
std::vector<RGB> InSubset(std::vector<RGB> v, const PixelSubset& subset) {
    if (!subset.Active()) return v;
    size_t n = 0;
    for (size_t i = 0; i < v.size(); ++i)
        if (subset.Contains(i)) v[n++] = v[i];
    v.resize(n);
    return v;
}

/// The error figure of the groups' image (error_figure.h); confined to a subset, that
/// of its pixels in a whole render (SampleGroups::Confine).
ErrorFigure Figure(const Image& image, const SampleGroups& groups) {
    const PixelSubset& s = groups.Subset();
    if (!s.Active())
        return AssessError(image.pixels, image.variance, groups.Variance(GroupHalf::Even),
                           groups.Variance(GroupHalf::Odd));
    return AssessError(InSubset(image.pixels, s),
                       InSubset(groups.Variance(GroupHalf::All, true), s),
                       InSubset(groups.Variance(GroupHalf::Even, true), s),
                       InSubset(groups.Variance(GroupHalf::Odd, true), s));
}

/// After a whole pass ending at sample `end`: whether the target error is reached
/// (reporting the figure and, uncapped, the progress).
bool TargetReached(const Loop& loop, const SampleGroups& groups, int end) {
    const PixelLoopOptions& o = loop.options;
    if (end < SampleGroups::kMaxGroups || (!o.targetError && !o.figure)) return false;
    Image image = groups.Resolve();
    image.variance = groups.Variance();
    const ErrorFigure f = Figure(image, groups);
    if (o.figure) o.figure(f);
    if (o.progress && o.uncapped)
        o.progress(TargetProgress(f, o.targetError, loop.stop.TimeFraction()));
    return MeetsTarget(f, o.targetError);
}

}  // namespace

PixelLoopOptions ImageOptions(const Scene& scene, const RenderControl& control) {
    PixelLoopOptions o;
    o.uncapped = Uncapped(scene.Render(), control, false);
    o.sampler = ParseSamplerKind(scene.Render().sampler).value_or(SamplerKind::Sobol);
    o.targetError = scene.Render().targetError;
    o.progress = control.progress;
    o.figure = control.error;
    o.minSpp = control.minSpp;
    o.minSppTimeLimit = control.minSppTimeLimit;
    o.shard = control.shard;
    o.subset = control.subset;
    o.checkpoint = control.checkpoint;
    o.resume = control.resume;
    return o;
}

RenderResult RenderPixels(const Scene& scene, ThreadPool& pool, const Stop& stop,
                          const PixelSampleFn& fn, const PixelLoopOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const int width = scene.GetCamera().Width(), height = scene.GetCamera().Height();
    const int spp = SamplesPerPixel(scene, options);
    auto groups =
        std::make_unique<SampleGroups>(width, height, spp, ProbedCells(options, spp));
    MLT_CHECK(!options.subset.Active() ||
              (options.shard.count == 1 && !options.checkpoint && !options.resume &&
               !options.probeCells));
    if (options.subset.Active()) groups->Confine(options.subset);
    MLT_CHECK(options.shard.count <= groups->Groups() &&
              (options.shard.count == 1 ||
               (!options.probeCells && !options.uncapped && !options.targetError)));
    Loop loop(scene, fn, options, stop, *groups, spp);
    std::vector<Tile> tiles = MakeTiles(width, height);
    std::vector<SampleCounters> tileCounters(tiles.size());
    Cursor at;
    if (options.resume) at = ReadCheckpoint(*options.resume, tiles.size(), groups.get());
    const Cursor before = at;
    bool reached = false, stopped = false;
    // Passes below minSpp stop only by `early` (if any), the later ones by `stop`.
    const Stop early = stop.WithLimit(options.minSppTimeLimit);
    const Stop* earlyStop = options.minSppTimeLimit > 0 ? &early : nullptr;
    for (int k = 0, s0 = 0; s0 < spp && !reached; ++k) {
        const int s1 = spp - s0 > PassSize(k) ? s0 + PassSize(k) : spp;
        if (k < at.pass) {  // done before the checkpoint
            s0 = s1;
            continue;
        }
        const Stop* passStop = s0 >= options.minSpp ? &stop : earlyStop;
        if (passStop && (*passStop)()) {
            stopped = true;
            break;
        }
        const int64_t first = k == at.pass ? at.tile : 0;
        const int64_t done = RenderPass(loop, pool, tiles, s0, s1, passStop, first,
                                        options.checkpoint, &tileCounters);
        at.pass = k;
        at.tile = done;
        if (done < int64_t(tiles.size())) {
            stopped = true;
            break;
        }
        at = {k + 1, 0, at.rays, at.bad, at.seconds};
        reached = TargetReached(loop, *groups, s1);
        s0 = s1;
    }

    RenderResult result;
    const uint64_t taken = groups->TotalSamples();
    result.image = groups->Resolve();
    result.image.variance = groups->Variance();
    RenderStats& st = result.stats;
    st.rays = before.rays;
    st.badSamples = before.bad;
    for (const SampleCounters& c : tileCounters) {
        st.rays += c.rays;
        st.badSamples += c.bad;
    }
    st.samples = taken;
    st.sppDone = double(st.samples) / RenderedPixels(options, *groups);
    st.interrupted = !reached && (options.uncapped || double(taken) < loop.totalSamples);
    st.stoppedBy = reached ? StopReason::TargetError
                   : st.interrupted
                       ? (stop.Reason() == StopReason::Cancelled ? StopReason::Cancelled
                                                                 : StopReason::TimeLimit)
                       : StopReason::Done;
    st.error = Figure(result.image, *groups);
    result.image.metadata["error/method"] =
        result.image.HasVariance()
            ? "groups of samples (" + std::to_string(groups->Groups()) + ")" +
                  (options.subset.Active()
                       ? ", one pixel in " + std::to_string(options.subset.stride)
                       : "")
            : "none (fewer than 2 samples in a pixel)";
    st.seconds =
        before.seconds +
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.checkpoint && stopped && st.interrupted) {
        at.rays = st.rays;
        at.bad = st.badSamples;
        at.seconds = st.seconds;
        WriteCheckpoint(at, *groups, &result.checkpoint);
    }
    if (options.shard.active) result.shard.parts["groups"] = groups->Save();
    return result;
}

int64_t PacedBatch(double secondsLeft, double secondsPerTileSample, int samples,
                   int64_t least, int64_t most) {
    if (!(secondsPerTileSample > 0) || !(secondsLeft < 1e30)) return most;
    const double fit =
        secondsLeft / (secondsPerTileSample * double(std::max(1, samples)));
    if (!(fit < double(most))) return most;
    return std::max(least, int64_t(fit));
}

}  // namespace mlt
