#include "mlt/integrators/pixel_loop.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

namespace mlt {
namespace {

constexpr int kTileSize = 16;
constexpr uint64_t kStrataTag = 0x6d6c742d73747261ULL;  // "mlt-stra"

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

/// Sample ranges [first, end) of the passes over the image: 1, 1, 2, 4, ... up to 16
/// samples per pass, so that an early stop still covers the whole image evenly.
std::vector<std::pair<int, int>> MakePasses(int spp) {
    std::vector<std::pair<int, int>> passes;
    int s = 0, size = 1;
    while (s < spp) {
        int e = std::min(spp, s + size);
        passes.push_back({s, e});
        s = e;
        if (passes.size() > 1) size = std::min(16, size * 2);
    }
    return passes;
}

/// A step through the n cells of a pixel that visits each once (coprime to n) and
/// jumps far between consecutive samples (about 0.618 n).
int CellStride(int n) {
    if (n <= 2) return 1;
    int stride = std::max(1, int(std::lround(0.618 * n)));
    while (std::gcd(stride, n) != 1) ++stride;
    return stride % n;
}

/// Everything the tasks of one render share.
struct Loop {
    Loop(const Scene& scene, const PixelSampleFn& f, const PixelLoopOptions& o,
         const Stop& st, Film& fm)
        : fn(f),
          options(o),
          stop(st),
          film(fm),
          seed(o.seed.value_or(scene.Render().seed)),
          width(fm.Width()),
          spp(o.spp > 0 ? o.spp : scene.Render().spp),
          cellsX(o.stratify ? int(std::ceil(std::sqrt(double(spp)))) : 1),
          cells(cellsX * cellsX),
          stride(CellStride(cells)),
          totalSamples(double(fm.Width()) * fm.Height() * spp) {}

    const PixelSampleFn& fn;
    const PixelLoopOptions& options;
    const Stop& stop;
    Film& film;
    const uint64_t seed;
    const int width, spp;
    const int cellsX, cells, stride;  // stratification: cellsX^2 cells per pixel
    const double totalSamples;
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
Vec2 RasterPoint(const Loop& loop, int x, int y, int k, Rng& rng) {
    const Vec2 u = rng.Uniform2();
    if (loop.cells <= 1) return Vec2(float(x) + u.x, float(y) + u.y);
    const int cy = k / loop.cellsX, cx = k - cy * loop.cellsX;
    const float n = float(loop.cellsX);
    return Vec2(float(x) + (float(cx) + u.x) / n, float(y) + (float(cy) + u.y) / n);
}

/// Samples [s0, s1) of pixel (x, y) into the film.
void RenderPixel(const Loop& loop, int x, int y, int s0, int s1,
                 SampleCounters& counters) {
    const uint64_t pixel = uint64_t(y) * uint64_t(loop.width) + uint64_t(x);
    for (int s = s0, k = FirstCell(loop, pixel, s0); s < s1; ++s, k = NextCell(loop, k)) {
        Rng rng(HashSeed(loop.seed, pixel, uint64_t(s)));
        const Vec2 p = RasterPoint(loop, x, y, k, rng);
        RGB L = loop.fn(p, rng, counters);
        if (!L.IsFinite() || L.HasNegative()) {
            ++counters.bad;
            L = RGB(0);
        }
        loop.film.AddSample(x, y, L);
    }
}

/// Samples [s0, s1) of every pixel of tile t, row by row, until `stop` (when it may).
void RenderTile(Loop& loop, const Tile& t, int s0, int s1, bool mayStop,
                SampleCounters& counters) {
    for (int y = t.y0; y < t.y1 && !(mayStop && loop.stop.Stopped()); ++y) {
        int x = t.x0;
        for (; x < t.x1 && !(mayStop && loop.stop()); ++x)
            RenderPixel(loop, x, y, s0, s1, counters);
        // The row's pixel samples counted at once (one atomic add per row, not per
        // pixel); progress after each whole row.
        const uint64_t rowSamples = uint64_t(x - t.x0) * uint64_t(s1 - s0);
        const uint64_t done = loop.samplesDone.fetch_add(rowSamples) + rowSamples;
        if (loop.options.progress && x == t.x1)
            loop.options.progress(double(done) / loop.totalSamples);
    }
}

void AddCounters(SampleCounters&& from, SampleCounters* to) {
    to->rays += from.rays;
    to->bad += from.bad;
    if (to->splats.empty())
        to->splats = std::move(from.splats);
    else
        to->splats.insert(to->splats.end(), from.splats.begin(), from.splats.end());
}

/// One pass, samples [s0, s1) of every pixel, in batches of tiles; splats go to the
/// film in tile order after each batch, whatever thread made them.
void RenderPass(Loop& loop, ThreadPool& pool, const std::vector<Tile>& tiles, int s0,
                int s1, bool mayStop, std::vector<SampleCounters>* tileCounters) {
    const int64_t n = int64_t(tiles.size());
    const int64_t batch = loop.options.tilesPerBatch > 0 ? loop.options.tilesPerBatch : n;
    for (int64_t b0 = 0; b0 < n && !(mayStop && loop.stop.Stopped()); b0 += batch) {
        const int64_t b1 = std::min(n, b0 + batch);
        pool.ParallelFor(b1 - b0, [&](int64_t bi) {
            // Counted in the task and added to the tile's at the end: the integrator
            // bumps `rays` on every ray, and neighbouring tiles' counters share a
            // cache line, which two threads would otherwise pass back and forth.
            SampleCounters counters;
            RenderTile(loop, tiles[size_t(b0 + bi)], s0, s1, mayStop, counters);
            AddCounters(std::move(counters), &(*tileCounters)[size_t(b0 + bi)]);
        });
        for (int64_t ti = b0; ti < b1; ++ti) {
            for (const Splat& sp : (*tileCounters)[size_t(ti)].splats)
                loop.film.AddSplat(sp.p, sp.value);
            std::vector<Splat>().swap((*tileCounters)[size_t(ti)].splats);
        }
    }
}

}  // namespace

RenderResult RenderPixels(const Scene& scene, ThreadPool& pool, const Stop& stop,
                          const PixelSampleFn& fn, const PixelLoopOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const int width = scene.GetCamera().Width(), height = scene.GetCamera().Height();
    Film film(width, height);
    Loop loop(scene, fn, options, stop, film);
    std::vector<Tile> tiles = MakeTiles(width, height);
    std::vector<SampleCounters> tileCounters(tiles.size());
    bool first = true;
    for (auto [s0, s1] : MakePasses(loop.spp)) {
        const bool mayStop = !(first && options.completeFirstPass);
        RenderPass(loop, pool, tiles, s0, s1, mayStop, &tileCounters);
        first = false;
        if (stop.Stopped()) break;
    }

    RenderResult result;
    const uint64_t taken = film.TotalSamples();
    result.image = film.Resolve(taken ? double(width) * height / double(taken) : 0.0);
    RenderStats& st = result.stats;
    for (const SampleCounters& c : tileCounters) {
        st.rays += c.rays;
        st.badSamples += c.bad;
    }
    st.samples = taken;
    st.sppDone = double(st.samples) / (double(width) * height);
    st.interrupted = double(taken) < loop.totalSamples;
    st.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace mlt
