// bdpt against pt on small versions of the shipped scenes: the image means agree within
// 1%, and every 16 x 16 block's mean within four standard errors. The standard errors
// come from independent runs (different seeds) of each integrator: pixels of one bdpt
// image are not independent (light-tracing splats land anywhere).
//
// pt cannot sample a caustic of a delta light (a point or spot seen through glass or a
// mirror, a delta sun focused by glass): the versions of scenes with singular surfaces
// light them with small area lights instead, which both integrators sample.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>

#include "mlt/integrators/integrators.h"
#include "mlt/scene/scene_parser.h"
#include "support/paths.h"

namespace mlt {
namespace {

constexpr int kBlock = 16;

struct Case {
    std::string scene;  // file in scenes/
    int width, height;
    int sppPt, sppBdpt;
    int runs;
    std::function<void(SceneDesc*)> edit;  // makes the small version
};

struct RunStats {
    std::vector<double> sum, sum2;  // per block, then the image, over runs
    int runs = 0;
    void Add(const std::vector<double>& v) {
        if (sum.empty()) sum.assign(v.size(), 0), sum2.assign(v.size(), 0);
        for (size_t i = 0; i < v.size(); ++i) sum[i] += v[i], sum2[i] += v[i] * v[i];
        ++runs;
    }
    double Mean(size_t i) const { return sum[i] / runs; }
    double StdErr(size_t i) const {
        double var = (sum2[i] - sum[i] * sum[i] / runs) / (runs - 1);
        return std::sqrt(std::max(0.0, var) / runs);
    }
};

/// Luminance means of the 16 x 16 blocks, then of the whole image.
std::vector<double> BlockMeans(const Image& img) {
    std::vector<double> means;
    double total = 0;
    for (int by = 0; by < img.height; by += kBlock)
        for (int bx = 0; bx < img.width; bx += kBlock) {
            double s = 0;
            int n = 0;
            for (int y = by; y < std::min(img.height, by + kBlock); ++y)
                for (int x = bx; x < std::min(img.width, bx + kBlock); ++x, ++n)
                    s += img.pixels[size_t(y) * img.width + x].Luminance();
            means.push_back(s / n);
            total += s;
        }
    means.push_back(total / (double(img.width) * img.height));
    return means;
}

RunStats RenderRuns(const Case& c, const std::string& integrator, int spp,
                    double* seconds) {
    SceneDesc desc = ParseSceneFile(test::SourcePath("scenes/" + c.scene));
    desc.film.width = c.width;
    desc.film.height = c.height;
    desc.render.spp = spp;
    desc.render.integrator = integrator;
    if (c.edit) c.edit(&desc);
    RunStats stats;
    ThreadPool pool(0);
    auto start = std::chrono::steady_clock::now();
    for (int run = 0; run < c.runs; ++run) {
        desc.render.seed = 1000 + uint64_t(run);
        std::unique_ptr<const Scene> scene = Scene::Build(desc);
        RenderResult r = MakeIntegrator(integrator, "", "")->Render(*scene, pool, {});
        EXPECT_EQ(r.stats.badSamples, 0u) << c.scene << " " << integrator;
        stats.Add(BlockMeans(r.image));
    }
    *seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

void CheckAgreement(const Case& c) {
    double tPt, tBdpt;
    RunStats pt = RenderRuns(c, "pt", c.sppPt, &tPt);
    RunStats bd = RenderRuns(c, "bdpt", c.sppBdpt, &tBdpt);
    const size_t image = pt.sum.size() - 1;
    double maxZ = 0;
    for (size_t b = 0; b < image; ++b) {
        double se = std::hypot(pt.StdErr(b), bd.StdErr(b));
        double z = se > 0 ? (bd.Mean(b) - pt.Mean(b)) / se : 0;
        maxZ = std::max(maxZ, std::abs(z));
        EXPECT_LT(std::abs(z), 4)
            << c.scene << " block " << b << ": bdpt " << bd.Mean(b) << " pt "
            << pt.Mean(b) << " (standard error " << se << ")";
    }
    double rel = bd.Mean(image) / pt.Mean(image) - 1;
    double zImage = (bd.Mean(image) - pt.Mean(image)) /
                    std::hypot(pt.StdErr(image), bd.StdErr(image));
    std::cout << "[agreement] " << c.scene << ": bdpt " << bd.Mean(image) << " +- "
              << bd.StdErr(image) << " (" << tBdpt << " s), pt " << pt.Mean(image)
              << " +- " << pt.StdErr(image) << " (" << tPt << " s); relative difference "
              << rel << ", z " << zImage << "; max |z| over " << image << " blocks "
              << maxZ << "\n";
    EXPECT_LT(std::abs(rel), 0.01) << c.scene;
}

/// An emissive quad (an area light) of the given size facing `normal`.
ShapeDesc AreaLightQuad(const Vec3& center, const Vec3& normal, const Vec3& u, float size,
                        const RGB& radiance, const std::string& material) {
    ShapeDesc s;
    s.type = "quad";
    s.center = center;
    s.normal = Normalize(normal);
    s.axisU = Normalize(u - s.normal * Dot(u, s.normal));
    s.axisV = Cross(s.normal, s.axisU);
    s.u = s.axisU;
    s.size = Vec2(size, size);
    s.material = material;
    s.emission = radiance;
    return s;
}

// Samples per pixel for pt, then for bdpt, and 8 runs of each: about 18 s in all on 2
// cores, with standard errors of the image means between 0.1% and 0.35%.
TEST(BdptAgreement, Cornell) {
    CheckAgreement({"cornell.json", 32, 32, 64, 16, 8, nullptr});
}

TEST(BdptAgreement, FogRoom) {
    CheckAgreement({"fog-room.json", 32, 32, 32, 8, 8, nullptr});
}

TEST(BdptAgreement, CloudBox) {
    CheckAgreement({"cloud-box.json", 32, 32, 48, 2, 8, nullptr});
}

TEST(BdptAgreement, SpotFog) {
    // The scene's aspect ratio: a wider view would show the lights themselves, which
    // only bdpt sees (a point light covers a fraction of one pixel).
    CheckAgreement({"spot-fog.json", 44, 36, 128, 8, 8, nullptr});
}

// The glass sphere and the mirror in the cloud, lit by two area lights (above, and from
// the side) instead of the sun and the sky; a thinner cloud and at most 6 scattering
// events keep pt's caustics through the glass affordable.
TEST(BdptAgreement, GlassInFog) {
    CheckAgreement(
        {"glass-in-fog.json", 32, 32, 128, 32, 8, [](SceneDesc* d) {
             d->lights.clear();
             d->render.maxDepth = 6;
             d->media[0].densityScale = 2.5f;
             d->shapes.push_back(AreaLightQuad({0.6f, 3.4f, 0.9f}, {-0.2f, -1, -0.3f},
                                               {1, 0, 0}, 2.5f, RGB(1.6f), "ground"));
             d->shapes.push_back(AreaLightQuad({2.6f, 1.4f, 0.5f}, {-1, 0, 0}, {0, 0, 1},
                                               2.0f, RGB(1.0f), "ground"));
         }});
}

}  // namespace
}  // namespace mlt
