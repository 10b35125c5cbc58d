#include "mlt/integrators/mlt/medium_emission.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/integrators/pixel_loop.h"
#include "mlt/path/subpath.h"

namespace mlt {
namespace {

constexpr uint64_t kEmissionTag = 0x6d6c742d6d656d69ULL;  // "mlt-memi"

/// A step through the n strata of a pixel that visits each once (coprime to n) and
/// jumps far between consecutive samples (about 0.618 n).
int StrataStride(int n) {
    if (n <= 2) return 1;
    int stride = std::max(1, int(std::lround(0.618 * n)));
    while (std::gcd(stride, n) != 1) ++stride;
    return stride % n;
}

/// Emission of the media at the medium vertices of one camera subpath through the
/// raster point p (bdpt's estimator: integrators/bdpt.cpp, SamplePixel).
RGB EmissionSample(const WalkContext& ctx, Vec2 p, int maxVertices) {
    thread_local std::vector<Vertex> camera;
    CameraSubpath(ctx, p, maxVertices, &camera);
    RGB L(0);
    for (size_t j = 1; j < camera.size(); ++j)
        if (camera[j].type == VertexType::Medium) L += camera[j].beta * camera[j].mp.Le;
    return L;
}

}  // namespace

int MediumEmissionSpp(const Scene& scene) {
    if (!scene.Media().AnyEmits()) return 0;
    const int spp = std::clamp(int(scene.Render().mutationsPerPixel / 8), 16, 256);
    const int strata = int(std::ceil(std::sqrt(double(spp))));
    return strata * strata;
}

void MediumEmission::AddMetadata(Image* img) const {
    const double pixels = image.pixels.empty() ? 1.0 : double(image.pixels.size());
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", double(samples) / pixels);
    img->metadata["mlt/medium_emission_spp"] = buf;
    std::snprintf(buf, sizeof buf, "%.9g", seconds);
    img->metadata["mlt/medium_emission_seconds"] = buf;
}

MediumEmission RenderMediumEmission(const Scene& scene, uint64_t seed, int spp,
                                    ThreadPool& pool, const Stop& stop) {
    MediumEmission out;
    if (spp <= 0 || !scene.Media().AnyEmits()) return out;
    const auto start = std::chrono::steady_clock::now();
    const Camera& camera = scene.GetCamera();
    const int width = camera.Width(), height = camera.Height();
    const int strata = std::max(1, int(std::ceil(std::sqrt(double(spp)))));
    const int n = strata * strata;  // samples per pixel, one per stratum
    const int stride = StrataStride(n);
    const int maxVertices = scene.Render().maxDepth + 2;
    out.spp = n;
    out.image = Image(width, height);
    std::vector<uint16_t> count(size_t(width) * size_t(height), 0);
    struct RowCounters {
        uint64_t rays = 0, bad = 0, samples = 0;
    };
    std::vector<RowCounters> rows(static_cast<size_t>(height));
    const PdfTransmittance pdfT(scene);
    std::atomic<bool> stopped{false};
    bool first = true;
    for (auto [s0, s1] : MakePasses(n)) {
        pool.ParallelFor(height, [&](int64_t y) {
            RowCounters& rc = rows[size_t(y)];
            uint64_t rays = 0;
            for (int x = 0; x < width; ++x) {
                if (!first && (stopped.load(std::memory_order_relaxed) || stop())) {
                    stopped = true;
                    break;
                }
                const size_t pixel = size_t(y) * size_t(width) + size_t(x);
                const uint64_t base = HashSeed(seed, kEmissionTag, pixel);
                const int offset = int(base % uint64_t(n));
                RGB sum(0);
                for (int s = s0; s < s1; ++s) {
                    Rng rng(HashSeed(base, uint64_t(s)));
                    WalkContext ctx{scene, pdfT, rng, rays};
                    const int k =
                        int((uint64_t(offset) + uint64_t(s) * uint64_t(stride)) %
                            uint64_t(n));
                    Vec2 u = rng.Uniform2();
                    Vec2 p(float(x) + (float(k % strata) + u.x) / float(strata),
                           float(y) + (float(k / strata) + u.y) / float(strata));
                    RGB L = EmissionSample(ctx, p, maxVertices);
                    if (!L.IsFinite() || L.HasNegative()) {
                        ++rc.bad;
                        L = RGB(0);
                    }
                    sum += L;
                }
                out.image.pixels[pixel] += sum;
                count[pixel] = uint16_t(count[pixel] + (s1 - s0));
                rc.samples += uint64_t(s1 - s0);
            }
            rc.rays += rays;
        });
        first = false;
        if (stopped) break;
    }
    for (size_t i = 0; i < count.size(); ++i)
        if (count[i] > 0) out.image.pixels[i] = out.image.pixels[i] / float(count[i]);
    for (const RowCounters& rc : rows) {
        out.rays += rc.rays;
        out.bad += rc.bad;
        out.samples += rc.samples;
    }
    out.interrupted = stopped.load();
    out.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

}  // namespace mlt
