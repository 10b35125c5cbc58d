// VdbMedium and DescribeVdbFile on real files nobody on the project made
// (../shared/assets, see its README.md). Skipped when ../shared is absent.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "mlt/core/error.h"
#include "mlt/core/rng.h"
#include "mlt/media/isotropic_phase.h"
#include "mlt/media/vdb_file.h"
#include "mlt/media/vdb_medium.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

#define MLT_REQUIRE_SHARED(rel)                                                        \
    if (!test::SharedAvailable(rel))                                                   \
    GTEST_SKIP() << test::SharedPath(rel)                                              \
                 << " is absent: the real VDB assets live in ../shared/assets beside " \
                    "the source tree and are not shipped with the project"

VdbMediumParams Params(const std::string& rel) {
    VdbMediumParams p;
    p.file = test::SharedPath(rel);
    p.phase = std::make_shared<IsotropicPhase>();
    p.sceneFile = "scene.json";
    p.jsonPath = "/media/0";
    return p;
}

Vec3 RandomPoint(Rng& rng, const AABB& box) {
    return box.lo + Vec3(rng.Uniform(), rng.Uniform(), rng.Uniform()) * box.Extent();
}

TEST(VdbRealAssets, SmokeIsDescribedAsInTheReadme) {
    MLT_REQUIRE_SHARED("assets/smoke.vdb");
    const std::vector<VdbGridInfo> grids =
        DescribeVdbFile(test::SharedPath("assets/smoke.vdb"));
    ASSERT_EQ(grids.size(), 1u);
    const VdbGridInfo& g = grids[0];
    EXPECT_EQ(g.name, "density");
    EXPECT_EQ(g.gridClass, VdbGridClass::FogVolume);
    EXPECT_EQ(g.valueType, "float");  // saved as half, read as float
    EXPECT_NEAR(g.voxelSize.x, 0.476f, 0.001f);
    EXPECT_NEAR(double(g.activeVoxelCount), 1.05e6, 0.01e6);
    EXPECT_EQ(g.indexMin, (std::array<int, 3>{1, 2, 1}));
    EXPECT_EQ(g.indexMax, (std::array<int, 3>{111, 223, 112}));
    EXPECT_NEAR(g.worldBounds.lo.x, -33.6f, 0.06f);
    EXPECT_NEAR(g.worldBounds.hi.x, 18.8f, 0.06f);
    EXPECT_NEAR(g.worldBounds.lo.y, -12.1f, 0.06f);
    EXPECT_NEAR(g.worldBounds.hi.y, 93.1f, 0.06f);
    EXPECT_NEAR(g.worldBounds.lo.z, -26.0f, 0.06f);
    EXPECT_NEAR(g.worldBounds.hi.z, 26.9f, 0.06f);
    ASSERT_TRUE(g.valueRange.has_value());
    EXPECT_GE((*g.valueRange)[0], 0.0);
    EXPECT_NEAR((*g.valueRange)[1], 5.7, 0.05);
}

TEST(VdbRealAssets, SmokeLoadsWithFiniteValuesAndValidSpans) {
    MLT_REQUIRE_SHARED("assets/smoke.vdb");
    const auto m = VdbMedium::Load(Params("assets/smoke.vdb"));
    EXPECT_NEAR(m->VoxelSize(), 0.476f, 0.001f);
    // The support is one voxel wider than the voxel-centre box of the README.
    EXPECT_NEAR(m->Bounds().lo.x, -33.6f - 0.476f, 0.07f);
    EXPECT_NEAR(m->Bounds().hi.y, 93.1f + 0.476f, 0.07f);
    Rng rng(test::Seed(3));
    float maxSigma = 0;
    for (int n = 0; n < 100000; ++n) {
        const MediumCoefficients c = m->At(RandomPoint(rng, m->Bounds()));
        ASSERT_TRUE(c.sigma_s.IsFinite() && !c.sigma_s.HasNegative());
        maxSigma = std::max(maxSigma, c.SigmaT().MaxComponent());
    }
    EXPECT_GT(maxSigma, 0.5f);
    EXPECT_LE(maxSigma, 5.72f);
    // Majorants bound the real data along random rays.
    for (int r = 0; r < 100; ++r) {
        const Ray ray(RandomPoint(rng, m->Bounds()),
                      RandomPoint(rng, m->Bounds()) - RandomPoint(rng, m->Bounds()));
        std::vector<MediumSpan> spans;
        m->AppendSpans(ray, 0, 1, &spans);
        for (int i = 0; i <= 2000; ++i) {
            const float t = i / 2000.0f;
            const float sigma = m->At(ray(t)).SigmaT().MaxComponent();
            if (sigma == 0) continue;
            float majorant = -1;
            for (const MediumSpan& s : spans)
                if (t >= s.t0 && t <= s.t1) majorant = s.majorant;
            ASSERT_GE(majorant, sigma) << "t " << t << " " << ray;
        }
    }
}

TEST(VdbRealAssets, SphereIsALevelSetAndConvertsBehindTheOption) {
    MLT_REQUIRE_SHARED("assets/sphere.vdb");
    VdbMediumParams p = Params("assets/sphere.vdb");
    p.density.name = "ls_sphere";
    try {
        VdbMedium::Load(p);
        ADD_FAILURE() << "a level set loaded as a density";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "/media/0/grid");
        EXPECT_NE(e.message().find("is a level set (signed distance), not a density"),
                  std::string::npos)
            << e.what();
    }
    p.levelSetToFog = true;
    const auto m = VdbMedium::Load(p);
    EXPECT_NEAR(m->At(Vec3(0.0f)).SigmaT().r, 1.0f, 1e-6);
    EXPECT_NEAR(m->At(Vec3(1.0f, -1.2f, 0.5f)).SigmaT().r, 1.0f, 1e-6);
    EXPECT_EQ(m->At(Vec3(3.5f, 0, 0)).SigmaT().r, 0);
    EXPECT_NEAR(m->Bounds().hi.x, 3.0f, 0.1f);
}

TEST(VdbRealAssets, SphereGridMissingByDefaultNameListsIt) {
    MLT_REQUIRE_SHARED("assets/sphere.vdb");
    try {
        VdbMedium::Load(Params("assets/sphere.vdb"));
        ADD_FAILURE() << "loaded a grid that is not there";
    } catch (const InputError& e) {
        EXPECT_NE(e.message().find("'ls_sphere' (float, level set)"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace mlt
