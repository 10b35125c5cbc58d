// scenes/fire.json (a room lit only by the fire of vdb_assets/fire.vdb: blackbody and
// flame emission, grids of three voxel sizes) renders the same mean with pt, bdpt and
// mlt: 12 independent runs each (32 x 32; pt and bdpt 16 samples per pixel, mlt 128
// mutations per pixel and so 16 emission subpaths), every integrator its own seeds,
// image means compared pairwise by Welch's t. False-alarm rate 2e-6 for the case,
// Sidak over the 3 comparisons (support/stat_rule.h).
#include <gtest/gtest.h>

#include "mlt/integrators/integrators.h"
#include "mlt/scene/scene_parser.h"
#include "support/paths.h"
#include "support/render.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

constexpr int kRuns = 12;

/// The mean luminance of one small render of the fire scene.
double RenderMean(const std::string& integrator, uint64_t seed) {
    const std::vector<SceneOverride> overrides = {
        {"/film/width", "32", "--width"},
        {"/film/height", "32", "--height"},
        {"/render/integrator", "\"" + integrator + "\"", "--integrator"},
        {"/render/seed", std::to_string(seed), "--seed"},
        {"/render/spp", "16", "--spp"},
        {"/render/mutations_per_pixel", "128", "--mutations-per-pixel"},
        {"/render/bootstrap_samples", "4096", "--bootstrap-samples"}};
    SceneDesc desc = ParseSceneFile(test::SourcePath("scenes/fire.json"), overrides);
    std::unique_ptr<const Scene> scene = Scene::Build(desc);
    auto render = MakeIntegrator(integrator, desc.file, "/render/integrator");
    ThreadPool pool(0);
    const RenderResult r = render->Render(*scene, pool, RenderControl());
    EXPECT_EQ(r.stats.badSamples, 0u) << integrator;
    return test::MeanOverPixels(r.image).mean;
}

test::SampleMean Runs(const std::string& integrator, uint64_t base) {
    std::vector<double> means;
    for (int i = 0; i < kRuns; ++i)
        means.push_back(RenderMean(integrator, test::Seed(base + i)));
    return test::MeanOf(means);
}

TEST(FireAgreement, PtBdptAndMltAgreeInMean) {
    const test::SampleMean pt = Runs("pt", 7100), bdpt = Runs("bdpt", 7200),
                           mlt = Runs("mlt", 7300);
    EXPECT_GT(pt.mean, 0.01);  // the fire lights the room
    test::Family family(3);
    const std::pair<const char*, std::pair<test::SampleMean, test::SampleMean>> pairs[] =
        {{"pt - bdpt", {pt, bdpt}}, {"pt - mlt", {pt, mlt}}, {"bdpt - mlt", {bdpt, mlt}}};
    for (const auto& [name, p] : pairs) {
        const test::TStat t = test::Welch(p.first, p.second);
        EXPECT_TRUE(family.Check(t))
            << name << ": " << p.first.mean << " +- " << p.first.stdErr << " against "
            << p.second.mean << " +- " << p.second.stdErr << ", " << family.Describe(t);
    }
    std::printf("fire means: pt %.5f +- %.5f, bdpt %.5f +- %.5f, mlt %.5f +- %.5f\n",
                pt.mean, pt.stdErr, bdpt.mean, bdpt.stdErr, mlt.mean, mlt.stdErr);
}

}  // namespace
}  // namespace mlt
