#include "mlt/integrators/mlt/medium_emission.h"

#include <cstdio>
#include <utility>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/integrators/mlt/direct.h"
#include "mlt/integrators/pixel_loop.h"
#include "mlt/path/subpath.h"

namespace mlt {
namespace {

constexpr uint64_t kEmissionTag = 0x6d6c742d6d656d69ULL;  // "mlt-memi"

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
    return scene.Media().AnyEmits() ? DirectSpp(scene) : 0;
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
    const int maxVertices = scene.Render().maxDepth + 2;
    const MarcherPropagation media(scene.Media());
    PixelLoopOptions options;
    options.spp = spp;
    options.seed = HashSeed(seed, kEmissionTag);
    options.stratify = true;
    options.minSpp = 2;  // every pixel an estimate with a variance
    RenderResult r = RenderPixels(
        scene, pool, stop,
        [&](Vec2 p, const PixelSampler& sampler, SampleCounters& counters) {
            return EmissionSample(WalkContext{scene, media, sampler, counters.rays}, p,
                                  maxVertices);
        },
        options);
    out.image = std::move(r.image);
    out.spp = spp;
    out.samples = r.stats.samples;
    out.rays = r.stats.rays;
    out.bad = r.stats.badSamples;
    out.interrupted = r.stats.interrupted;
    out.seconds = r.stats.seconds;
    return out;
}

}  // namespace mlt
