// The furnace scenes of furnace_test.cpp and medium_furnace_test.cpp, rendered by
// bdpt: every strategy must add up to the closed form.
// - a closed emitting Lambert sphere of albedo a shows Le / (1 - a);
// - a closed box of black emitting walls around a non-absorbing medium shows Le;
// - an absorbing slab shows Le exp(-tau), an emitting one Le_V (1 - exp(-tau)) / sigma_a.
// bdpt's light-tracing splats land anywhere, so pixels are not independent samples:
// each check renders kRuns independent images (seeds Seed(base + run)) and t-tests the
// mean of their image means at kRuns - 1 dof, asserting that the budget resolves 1% of
// the answer (support/furnace_scenes.h). The runs split the samples of the single
// render each check made before (same total work).
// False-alarm rate: 2e-6 per test (Sidak over the marchers of a test: 4 for the VDB
// grid, 1 elsewhere).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "support/furnace_scenes.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

constexpr int kRuns = 32;

/// The image means of kRuns renders of scene(run).
test::SampleMean OverRuns(const std::function<std::string(int run)>& scene) {
    std::vector<double> means;
    for (int run = 0; run < kRuns; ++run) {
        RenderResult r = test::RenderSceneJson(scene(run));
        EXPECT_EQ(r.stats.badSamples, 0u) << "run " << run;
        means.push_back(test::MeanOverPixels(r.image).mean);
    }
    return test::MeanOf(means);
}

/// 32 runs of 16 x 16 pixels at spp samples (one 32 x 32 render at 8 before: spp 1 is
/// the same work).
void CheckSphereFurnace(float albedo, float emission, int spp, double tolerance) {
    test::SampleMean m = OverRuns([&](int run) {
        return test::SphereFurnaceScene(
            albedo, emission, 16,
            R"("integrator": "bdpt", "spp": )" + std::to_string(spp) +
                R"(, "max_depth": 200, "seed": )" +
                std::to_string(test::Seed(7000 + uint64_t(run))));
    });
    test::Family family(1);
    test::ExpectClosedForm(family, m, emission / (1 - albedo), tolerance,
                           "sphere albedo " + std::to_string(albedo));
}

// Resolutions over runs (critical t times the standard error): 0.6% for albedo 0.5;
// albedo 0.8 resolves 2.7% at the old work (its 1% bound, tested against the spread of
// pixels, was about two true standard errors), 1.35% at four times it, checked at 2%.
TEST(BdptFurnace, SphereAlbedoHalf) { CheckSphereFurnace(0.5f, 1.0f, 1, 0.01); }
TEST(BdptFurnace, SphereAlbedoPoint8) { CheckSphereFurnace(0.8f, 0.5f, 4, 0.02); }
TEST(BdptFurnace, SphereBlackWalls) { CheckSphereFurnace(0.0f, 2.0f, 1, 0.01); }

/// kRuns renders at size x size pixels and spp samples each.
void CheckMediumFurnace(test::Family& family, const std::string& medium,
                        const std::string& method, int size, int spp, double tolerance) {
    test::SampleMean m = OverRuns([&](int run) {
        return test::BoxFurnaceScene("bdpt", size, spp, medium, method,
                                     3000 + uint64_t(run));
    });
    test::ExpectClosedForm(family, m, 0.75, tolerance,
                           medium.substr(0, 40) + " " + method);
}

// 32 runs of 12 x 12 pixels at 4 spp (24 x 24 at 8 before, which resolves 1.0% only).
TEST(BdptFurnace, ThinHomogeneousMedium) {
    test::Family family(1);
    CheckMediumFurnace(
        family,
        R"({ "type": "homogeneous", "sigma_s": 0.1, "phase": { "type": "hg", "g": 0.6 } })",
        "random_offset", 12, 4, 0.01);
}

// medium_furnace_test's dense case has optical radius 30 and albedo 1: subpaths of
// a thousand vertices and more, all pairs connected; bdpt's per-sample standard
// deviation is then about 12 times its mean (pt's is far below 1) at 50 ms a sample,
// beyond any bounded test. Optical radius 2 keeps hundreds of strategies per sample.
// 32 runs of 32 x 32 pixels at 8 spp (64 x 64 at 64 before, the same work): this
// resolves 1.6%, checked at 2.5% (1% would take 2.6 times the 7 s).
TEST(BdptFurnace, DenserHomogeneousMediumAlbedoOne) {
    test::Family family(1);
    CheckMediumFurnace(
        family,
        R"({ "type": "homogeneous", "sigma_s": 2, "phase": { "type": "hg", "g": -0.3 } })",
        "random_offset", 32, 8, 0.025);
}

// Here bdpt's per-sample deviation is about five times the mean, with a heavy tail (rare
// light-tracing splats): the one 16 x 16 render at 2 spp of before passed its 1% bound
// on its seed's luck (such renders scatter from 0.60 to 0.91 over seeds; the spread of
// pixels hid it). 32 runs of 8 x 8 at 2 spp (four times its work) resolve about 35%,
// checked at 60%: a gross-error check only, stated as such.
TEST(BdptFurnace, DenseForwardSchlickMixWithDeltaTracking) {
    test::Family family(1);
    CheckMediumFurnace(family, R"({ "type": "homogeneous", "sigma_s": 10,
        "phase": { "type": "schlick_mix", "lobes": [ { "k": 0.95, "weight": 0.8 },
                                                     { "k": -0.5, "weight": 0.2 } ] } })",
                       "delta", 8, 2, 0.6);
}

// Density scale 2 (pt's test has 6, where bdpt's per-sample deviation is three times
// larger and a 1% check would take a minute). 32 runs of 16 x 16 at 8 spp per marcher
// (64 x 64 at 16 before, the same work): these resolve 1.4 to 2.8% over MLT_TEST_SEED
// 0 to 5 (the standard error over 32 runs is itself noisy), checked at 4%.
TEST(BdptFurnace, VdbGridWithEveryStrategy) {
    const std::string medium = test::NoiseVdbMedium(test::TempDir("bdpt-vdb-furnace"), 2);
    test::Family family(4);
    for (const char* method : {"equidistant", "stratified", "random_offset", "delta"})
        CheckMediumFurnace(family, medium, method, 16, 8, 0.04);
}

/// kRuns slab renders at 16 x 16 pixels and spp samples; the slack of 0.2% is the
/// spread of the camera paths' lengths through the slab about kSlabPath.
void CheckSlab(test::SlabSetup s, double expected, double tolerance,
               const std::string& what) {
    s.integrator = "bdpt";
    test::SampleMean m = OverRuns([&](int run) {
        test::SlabSetup r = s;
        r.seed = 1100 + uint64_t(run);
        return test::SlabScene(r);
    });
    test::Family family(1);
    test::ExpectClosedForm(family, m, expected, tolerance, what, 0.002 * expected);
}

// 32 runs at 64 spp (one render at 256 before, which resolves 2.8%): about 1.1%,
// checked at 2%.
TEST(BdptFurnace, AbsorbingSlab) {
    test::SlabSetup s;
    s.spp = 64;
    s.sigmaA = 1.2;
    s.behind = 2;
    CheckSlab(s, 2 * std::exp(-1.2 * test::kSlabPath), 0.02, "absorbing slab");
}

// 32 runs at 128 spp (one render at 1024 before, which resolves 1.3%): about 0.75%,
// checked at 1.25%.
TEST(BdptFurnace, EmittingSlab) {
    test::SlabSetup s;
    s.spp = 128;
    s.sigmaA = 0.7;
    s.Le = 3;
    CheckSlab(s, 3 * (1 - std::exp(-0.7 * test::kSlabPath)) / 0.7, 0.0125,
              "emitting slab");
}

}  // namespace
}  // namespace mlt
