// The furnace scenes with mlt: inside a closed emitting sphere of Lambert albedo a and
// emission Le every pixel sees Le / (1 - a); in a closed box of black walls emitting Le
// filled with a non-absorbing medium (homogeneous, or a VDB grid) every pixel sees Le.
// The image mean of mlt is b plus the directly seen walls, so these check the
// bootstrap's b through long paths in media; the 16 x 16 block means check that the
// chains spread it evenly. A chain's pixels are correlated, so each check renders
// kRuns independent images (seeds Seed(base + run)) that split the mutations and
// bootstrap samples of the single render of before (same work), and t-tests the image
// mean and each block mean over runs (kRuns - 1 dof), asserting that the budget
// resolves a stated bound. Before: one render per scene, 1% for the image mean and
// 5% for the blocks (8% in the VDB box), "about four spreads over three seeds". Over
// 32 runs the critical t times the standard error is, for the image and the blocks:
// albedo 0.5 0.2% and 3.3%, albedo 0.8 1.0% and 7.7%, the homogeneous box 1.4% and
// 7.3%, the VDB box 2.6% and 18% (its chains are short, 16 per run); the bounds are
// now 1.5 times those (the 5% and 8% of before were about 3 true standard errors).
// False-alarm rate: 2e-6 per test (Sidak over 5 comparisons: the image and 4 blocks).
#include <gtest/gtest.h>

#include <functional>

#include "support/block_stats.h"
#include "support/furnace_scenes.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

constexpr int kRuns = 32;

/// The render block of run `run`: 1024 mutations per pixel and 65536 bootstrap samples
/// (512 in the VDB box) split over kRuns.
std::string Render(int run, int mpp = 1024) {
    std::string r = R"("integrator": "mlt", "mutations_per_pixel": {MPP},
    "bootstrap_samples": 2048, "chains": 16, "max_depth": 200, "seed": {SEED})";
    r = test::Fill(r, "MPP", std::to_string(mpp / kRuns));
    return test::Fill(r, "SEED", std::to_string(test::Seed(7000 + uint64_t(run))));
}

/// t-tests of the image mean and the block means of kRuns renders of scene(run).
void CheckUniform(const std::function<std::string(int run)>& scene, double expected,
                  const std::string& what, double imageTolerance, double blockTolerance) {
    std::vector<double> means;
    std::vector<std::vector<double>> blocks;
    for (int run = 0; run < kRuns; ++run) {
        RenderResult r = test::RenderSceneJson(scene(run));
        EXPECT_EQ(r.stats.badSamples, 0u) << what << " run " << run;
        means.push_back(test::MeanOverPixels(r.image).mean);
        std::vector<double> b = test::BlockMeans(r.image);
        blocks.resize(b.size());
        for (size_t i = 0; i < b.size(); ++i) blocks[i].push_back(b[i]);
    }
    ASSERT_EQ(blocks.size(), 4u);
    test::Family family(5);
    test::ExpectClosedForm(family, test::MeanOf(means), expected, imageTolerance,
                           what + " image");
    for (size_t i = 0; i < blocks.size(); ++i)
        test::ExpectClosedForm(family, test::MeanOf(blocks[i]), expected, blockTolerance,
                               what + " block " + std::to_string(i));
}

void CheckSphere(float albedo, float emission, double imageTolerance,
                 double blockTolerance) {
    CheckUniform(
        [&](int run) {
            return test::SphereFurnaceScene(albedo, emission, 32, Render(run));
        },
        emission / (1 - albedo), "albedo " + std::to_string(albedo), imageTolerance,
        blockTolerance);
}

TEST(MltFurnace, AlbedoHalf) { CheckSphere(0.5f, 1.0f, 0.01, 0.05); }
TEST(MltFurnace, AlbedoPoint8) { CheckSphere(0.8f, 0.5f, 0.015, 0.12); }
TEST(MltFurnace, BlackWalls) { CheckSphere(0.0f, 2.0f, 0.01, 0.05); }

std::string BoxFurnace(const std::string& medium, const std::string& render) {
    return std::string(R"({
      "camera": { "eye": [0.1, 0.2, -0.1], "look_at": [1, 0.3, 0.5], "up": [0, 1, 0], "fov": 70 },
      "film": { "width": 32, "height": 32 },
      "render": { )") +
           render + R"( },
      "materials": { "black": { "type": "lambert", "albedo": 0 } },
      "shapes": [ { "type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "flip_normals": true,
                    "material": "black", "emission": 0.75 } ],
      "media": [ )" +
           medium + R"( ]
    })";
}

TEST(MltFurnace, ThinHomogeneousMedium) {
    const std::string medium =
        R"({ "type": "homogeneous", "sigma_s": 0.5, "phase": { "type": "hg", "g": 0.6 } })";
    CheckUniform([&](int run) { return BoxFurnace(medium, Render(run)); }, 0.75,
                 "homogeneous", 0.02, 0.11);
}

TEST(MltFurnace, VdbGrid) {
    const std::string medium = test::NoiseVdbMedium(test::TempDir("mlt-vdb-furnace"), 3);
    // Paths of tens of scattering events: 512 mutations per pixel in all.
    CheckUniform([&](int run) { return BoxFurnace(medium, Render(run, 512)); }, 0.75,
                 "vdb", 0.04, 0.27);
}

}  // namespace
}  // namespace mlt
