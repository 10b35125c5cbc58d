#include "mlt/io/image_check.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "mlt/core/error.h"
#include "mlt/core/statistics.h"
#include "mlt/io/metrics.h"

namespace mlt {
namespace {

/// Sums of one tile: values and variances per channel, and the pixel count.
struct TileSums {
    double a[3] = {0, 0, 0}, b[3] = {0, 0, 0}, va[3] = {0, 0, 0}, vb[3] = {0, 0, 0};
    double n = 0;
};

std::vector<TileSums> SumTiles(const Image& a, const Image& b, int block, int tilesX,
                               int tilesY) {
    std::vector<TileSums> tiles(size_t(tilesX) * size_t(tilesY));
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            TileSums& t = tiles[size_t(y / block) * size_t(tilesX) + size_t(x / block)];
            const size_t i = size_t(y) * size_t(a.width) + size_t(x);
            for (int c = 0; c < 3; ++c) {
                t.a[c] += a.pixels[i][c];
                t.b[c] += b.pixels[i][c];
                t.va[c] += a.variance[i][c];
                t.vb[c] += b.variance[i][c];
            }
            t.n += 1;
        }
    }
    return tiles;
}

TileZ Compare(const TileSums& t, int c) {
    TileZ r;
    r.channel = c;
    r.meanA = t.a[c] / t.n;
    r.meanB = t.b[c] / t.n;
    const double var = (t.va[c] + t.vb[c]) / (t.n * t.n), d = r.meanA - r.meanB;
    if (!std::isfinite(d) || !std::isfinite(var))
        r.z = INFINITY;
    else if (var > 0)
        r.z = d / std::sqrt(var);
    else
        r.z = d == 0 ? 0 : INFINITY;
    return r;
}

void CheckSizes(const Image& a, const Image& b) {
    RequireSameSize(a, b);
    if (!a.HasVariance() || !b.HasVariance())
        throw InputError(
            "", "",
            std::string(a.HasVariance() ? "the reference" : "the test image") +
                " has no variance layer (mlt-render writes one with 2 or more "
                "samples per pixel)");
}

}  // namespace

ImageCheck CheckImages(const Image& test, const Image& reference,
                       const ImageCheckOptions& options) {
    MLT_CHECK(options.block > 0 && options.alpha > 0 && options.alpha < 1);
    CheckSizes(test, reference);
    ImageCheck r;
    const int block = options.block;
    r.tilesX = (test.width + block - 1) / block;
    r.tilesY = (test.height + block - 1) / block;
    const std::vector<TileSums> tiles =
        SumTiles(test, reference, block, r.tilesX, r.tilesY);
    r.comparisons = int(tiles.size()) * 3;
    r.critical = NormalTwoSidedCritical(SidakLevel(options.alpha, r.comparisons));
    r.tileZ.assign(tiles.size(), 0.0);
    std::vector<TileZ> all;
    for (size_t k = 0; k < tiles.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
            TileZ z = Compare(tiles[k], c);
            z.x0 = int(k % size_t(r.tilesX)) * block;
            z.y0 = int(k / size_t(r.tilesX)) * block;
            r.tileZ[k] = std::max(r.tileZ[k], std::abs(z.z));
            r.failed += std::abs(z.z) > r.critical;
            all.push_back(z);
        }
    }
    r.agree = r.failed == 0;
    const size_t keep = std::min<size_t>(10, all.size());
    std::partial_sort(
        all.begin(), all.begin() + std::ptrdiff_t(keep), all.end(),
        [](const TileZ& a, const TileZ& b) { return std::abs(a.z) > std::abs(b.z); });
    r.worst.assign(all.begin(), all.begin() + std::ptrdiff_t(keep));
    return r;
}

Image CheckHeatMap(const ImageCheck& check, int width, int height, int block) {
    Image map(width, height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const double t =
                check
                    .tileZ[size_t(y / block) * size_t(check.tilesX) + size_t(x / block)] /
                check.critical;
            map.at(x, y) = t <= 1 ? RGB(float(0.05 + 0.5 * t))
                                  : RGB(1, float(0.3 / std::min(t, 1e6)), 0);
        }
    }
    return map;
}

}  // namespace mlt
