// bdpt against pt on small versions of the shipped scenes: the image means and every
// 16 x 16 block's mean agree, by Welch's t over independent runs (different seeds) of
// each integrator: pixels of one bdpt image are not independent (light-tracing splats
// land anywhere). 24 short runs a side (about 46 degrees of freedom); the relative
// difference of the image means is printed (standard errors 0.1-0.35%).
//
// False-alarm rate: 2e-6 per test (support/stat_rule.h), Sidak over the blocks, the
// centre share and the image mean. One more case compares bdpt with and without its
// equiangular technique where pt cannot go (a spot seen through glass).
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
#include "support/block_stats.h"
#include "support/paths.h"

namespace mlt {
namespace {

struct Case {
    std::string scene;  // file in scenes/
    int width, height;
    int sppPt, sppBdpt;
    int runs;
    std::function<void(SceneDesc*)> edit;  // makes the small version
};

using Make = std::function<std::unique_ptr<Integrator>()>;

test::RunSamples RenderRuns(const Case& c, const std::string& integrator, int spp,
                            double* seconds, const Make& make = nullptr) {
    SceneDesc desc = ParseSceneFile(test::SourcePath("scenes/" + c.scene));
    desc.film.width = c.width;
    desc.film.height = c.height;
    desc.render.spp = spp;
    desc.render.integrator = integrator;
    if (c.edit) c.edit(&desc);
    test::RunSamples samples;
    ThreadPool pool(0);
    auto start = std::chrono::steady_clock::now();
    for (int run = 0; run < c.runs; ++run) {
        desc.render.seed = test::Seed(1000 + uint64_t(run));
        std::unique_ptr<const Scene> scene = Scene::Build(desc);
        RenderResult r = (make ? make() : MakeIntegrator(integrator, "", ""))
                             ->Render(*scene, pool, {});
        EXPECT_EQ(r.stats.badSamples, 0u) << c.scene << " " << integrator;
        samples.Add(r.image);
    }
    *seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return samples;
}

void CheckAgreement(const Case& c) {
    double tPt, tBdpt;
    test::RunSamples pt = RenderRuns(c, "pt", c.sppPt, &tPt);
    test::RunSamples bd = RenderRuns(c, "bdpt", c.sppBdpt, &tBdpt);
    std::cout << "[agreement] " << c.scene << ": bdpt " << tBdpt << " s, pt " << tPt
              << " s\n";
    test::Family family(test::AgreementComparisons(c.width, c.height));
    test::ExpectAgreement(bd, pt, family, c.scene + " bdpt vs pt");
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

// Samples per pixel for pt, then for bdpt, and 24 runs of each (the work of the former 8
// runs, split): standard errors of the image means between 0.1% and 0.35%.
// bdpt against bdpt without equiangular sampling in next-event estimation, on
// volume-caustic: the spot seen through the glass sphere in fog, where s = 1 alone
// samples the fog vertex after the glass. The fog stops 0.1 below the spot and the point
// light is left out, so that free flights followed by next-event estimation have a
// finite variance (1/r^2 with r >= 0.1) and the t-test holds for both.
TEST(BdptAgreement, EquiangularThroughGlass) {
    const Case c{"volume-caustic.json", 32, 32, 24, 24, 24, [](SceneDesc* d) {
                     d->lights.pop_back();
                     d->media[0].bounds =
                         std::make_pair(Vec3(-2, 0, -2), Vec3(2, 2.85f, 2));
                 }};
    double tOn, tOff;
    test::RunSamples on = RenderRuns(c, "bdpt", c.sppBdpt, &tOn);
    test::RunSamples off = RenderRuns(c, "bdpt", c.sppPt, &tOff,
                                      [] { return std::make_unique<Bdpt>(false); });
    std::cout << "[agreement] equiangular: on " << tOn << " s, off " << tOff << " s\n";
    test::Family family(test::AgreementComparisons(c.width, c.height));
    test::ExpectAgreement(on, off, family, "bdpt with vs without equiangular");
}

TEST(BdptAgreement, Cornell) {
    CheckAgreement({"cornell.json", 32, 32, 22, 6, 24, nullptr});
}

TEST(BdptAgreement, FogRoom) {
    CheckAgreement({"fog-room.json", 32, 32, 11, 3, 24, nullptr});
}

TEST(BdptAgreement, CloudBox) {
    CheckAgreement({"cloud-box.json", 32, 32, 16, 1, 24, nullptr});
}

TEST(BdptAgreement, SpotFog) {
    // The scene's aspect ratio: a wider view would show the lights themselves, which
    // only bdpt sees (a point light covers a fraction of one pixel).
    CheckAgreement({"spot-fog.json", 44, 36, 43, 3, 24, nullptr});
}

// The glass sphere and the mirror in the cloud, lit by two area lights (above, and from
// the side) instead of the sun and the sky; a thinner cloud and at most 6 scattering
// events keep pt's caustics through the glass affordable.
TEST(BdptAgreement, GlassInFog) {
    CheckAgreement(
        {"glass-in-fog.json", 32, 32, 43, 11, 24, [](SceneDesc* d) {
             d->lights.clear();
             d->render.maxDepth = 6;
             d->media[0].Vdb()->densityScale = 2.5f;
             d->shapes.push_back(AreaLightQuad({0.6f, 3.4f, 0.9f}, {-0.2f, -1, -0.3f},
                                               {1, 0, 0}, 2.5f, RGB(1.6f), "ground"));
             d->shapes.push_back(AreaLightQuad({2.6f, 1.4f, 0.5f}, {-1, 0, 0}, {0, 0, 1},
                                               2.0f, RGB(1.0f), "ground"));
         }});
}

}  // namespace
}  // namespace mlt
