#include "mlt/integrators/pixel_loop.h"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <vector>

namespace mlt {
namespace {

constexpr int kTileSize = 16;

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

}  // namespace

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

RenderResult RenderPixels(const Scene& scene, ThreadPool& pool,
                          const RenderControl& control, const PixelSampleFn& fn,
                          const PixelLoopOptions& options) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const RenderDesc& rd = scene.Render();
    const int width = scene.GetCamera().Width(), height = scene.GetCamera().Height();
    const Stop shouldStop(control, start);

    Film film(width, height);
    std::vector<Tile> tiles = MakeTiles(width, height);
    std::vector<SampleCounters> tileCounters(tiles.size());
    std::atomic<uint64_t> pixelSamplesDone{0};
    const double totalPixelSamples = double(width) * height * rd.spp;
    auto stop = [&] { return shouldStop.Stopped(); };

    const int64_t batch =
        options.tilesPerBatch > 0 ? options.tilesPerBatch : int64_t(tiles.size());
    for (auto [s0, s1] : MakePasses(rd.spp)) {
        for (int64_t b0 = 0; b0 < int64_t(tiles.size()) && !stop(); b0 += batch) {
            const int64_t b1 = std::min(int64_t(tiles.size()), b0 + batch);
            pool.ParallelFor(b1 - b0, [&](int64_t bi) {
                const int64_t ti = b0 + bi;
                const Tile& t = tiles[ti];
                // Counted in the task and added to the tile's at the end: the integrator
                // bumps `rays` on every ray, and neighbouring tiles' counters share a
                // cache line, which two threads would otherwise pass back and forth.
                SampleCounters counters;
                for (int y = t.y0; y < t.y1 && !stop(); ++y) {
                    int x = t.x0;
                    for (; x < t.x1 && !shouldStop(); ++x) {
                        uint64_t pixel = uint64_t(y) * width + x;
                        for (int s = s0; s < s1; ++s) {
                            Rng rng(HashSeed(rd.seed, pixel, uint64_t(s)));
                            RGB L = fn(x, y, rng, counters);
                            if (!L.IsFinite() || L.HasNegative()) {
                                ++counters.bad;
                                L = RGB(0);
                            }
                            film.AddSample(x, y, L);
                        }
                    }
                    // The row's pixel samples counted at once (one atomic add per row,
                    // not per pixel); progress after each whole row, as before.
                    uint64_t rowSamples = uint64_t(x - t.x0) * uint64_t(s1 - s0);
                    uint64_t done = pixelSamplesDone.fetch_add(rowSamples) + rowSamples;
                    if (control.progress && x == t.x1)
                        control.progress(double(done) / totalPixelSamples);
                }
                SampleCounters& tile = tileCounters[ti];
                tile.rays += counters.rays;
                tile.bad += counters.bad;
                if (tile.splats.empty())
                    tile.splats = std::move(counters.splats);
                else
                    tile.splats.insert(tile.splats.end(), counters.splats.begin(),
                                       counters.splats.end());
            });
            // Splats in tile order, whatever thread made them.
            for (int64_t ti = b0; ti < b1; ++ti) {
                for (const Splat& sp : tileCounters[ti].splats)
                    film.AddSplat(sp.p, sp.value);
                std::vector<Splat>().swap(tileCounters[ti].splats);
            }
        }
        if (stop()) break;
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
    st.interrupted = stop();
    st.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
}

}  // namespace mlt
