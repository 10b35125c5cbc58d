// The scene of mlt-render --look (scene/look_scene.h): its rules, from grid summaries
// and from small .vdb files written here.

#include "mlt/scene/look_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mlt/core/error.h"
#include "mlt/media/vdb_fire.h"
#include "mlt/media/vdb_generate.h"
#include "mlt/scene/scene_parser.h"
#include "support/paths.h"

namespace mlt {
namespace {

/// A fog volume of `n`^3 voxels of size `voxel` from the origin, all at `value`.
VdbGridInfo Fog(const std::string& name, int n, float voxel, const std::string& role) {
    VdbGridInfo g;
    g.name = name;
    g.gridClass = VdbGridClass::FogVolume;
    g.valueType = "float";
    g.voxelSize = Vec3(voxel);
    g.activeVoxelCount = uint64_t(n) * n * n;
    g.worldBounds = AABB(Vec3(0.5f * voxel), Vec3((n - 0.5f) * voxel));
    g.role = role;
    return g;
}

VdbValueStats Stats(double mean, double max) {
    VdbValueStats s;
    s.count = 1;
    s.mean = mean;
    s.max = max;
    s.p95 = max;
    return s;
}

SceneDesc Parse(const LookScene& look) { return ParseSceneString(look.json, "look", ""); }

TEST(LookScene, DensityScaleGivesTheOpticalDepth) {
    LookGrids grids;
    grids.density = Fog("density", 10, 0.2f, "density");  // a 2-unit cube, full
    grids.densityStats = Stats(0.5, 1);
    const SceneDesc d = Parse(MakeLookScene("/x/a.vdb", grids, {}));
    ASSERT_EQ(d.media.size(), 1u);
    // tau = k v L f^(1/3) = k * 0.5 * 2 * 1 = 3
    EXPECT_NEAR(d.media[0].Vdb()->densityScale, kLookOpticalDepth / (0.5 * 2), 1e-5);
    // A grid filling an eighth of its box: the line through it is half as long.
    grids.density.activeVoxelCount /= 8;
    const SceneDesc sparse = Parse(MakeLookScene("/x/a.vdb", grids, {}));
    EXPECT_NEAR(sparse.media[0].Vdb()->densityScale, 2 * kLookOpticalDepth / (0.5 * 2),
                1e-5);
    EXPECT_EQ(d.media[0].Vdb()->file, "/x/a.vdb");
    EXPECT_EQ(d.media[0].Vdb()->density.name, std::optional<std::string>("density"));
}

TEST(LookScene, CameraFramesEveryCornerOfTheBox) {
    LookGrids grids;
    grids.density = Fog("smoke", 8, 0.25f, "");                        // [0, 2]^3
    grids.density.worldBounds = AABB(Vec3(-3, 1, 5), Vec3(-1, 7, 6));  // tall
    grids.densityStats = Stats(1, 1);
    LookOptions options;
    options.width = 300, options.height = 200;
    const SceneDesc d = Parse(MakeLookScene("a.vdb", grids, options));
    EXPECT_EQ(d.film.width, 300);
    EXPECT_EQ(d.film.height, 200);
    const Vec3 forward = Normalize(d.camera.lookAt - d.camera.eye);
    const Vec3 right = Normalize(Cross(forward, Vec3(0, 1, 0))),
               up = Cross(right, forward);
    const double tanV = std::tan(0.5 * d.camera.fovDegrees * M_PI / 180);
    const AABB box(grids.density.worldBounds.lo - Vec3(0.125f),
                   grids.density.worldBounds.hi + Vec3(0.125f));
    double widest = 0;
    for (int i = 0; i < 8; ++i) {
        const Vec3 c((i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y,
                     (i & 4) ? box.hi.z : box.lo.z);
        const Vec3 p = c - d.camera.eye;
        const double depth = Dot(p, forward);
        ASSERT_GT(depth, 0);
        const double v = std::abs(Dot(p, up)) / depth / tanV,
                     h = std::abs(Dot(p, right)) / depth / (tanV * 1.5);
        EXPECT_LE(v, 0.921);
        EXPECT_LE(h, 0.921);
        widest = std::max({widest, v, h});
    }
    EXPECT_GT(widest, 0.919);  // as close as the margin allows
    EXPECT_NEAR(d.camera.lookAt.y, 4, 1e-4);
    // The ground at the bottom of the box, under it.
    ASSERT_EQ(d.shapes.size(), 1u);
    EXPECT_EQ(d.shapes[0].type, "quad");
    EXPECT_NEAR(d.shapes[0].center.y, box.lo.y, 1e-5);
    EXPECT_GT(d.shapes[0].size.x, 10 * Length(box.Extent()));
    EXPECT_GT(d.camera.eye.y, box.Center().y);  // from above
}

TEST(LookScene, FireDimsTheSunAndSkyAndScalesTheGlow) {
    LookGrids grids;
    grids.density = Fog("density", 10, 0.1f, "density");  // a 1-unit cube
    grids.densityStats = Stats(0.5, 1);
    const SceneDesc cold = Parse(MakeLookScene("a.vdb", grids, {}));
    grids.temperature.push_back({Fog("temperature", 10, 0.1f, "temperature"),
                                 Stats(1, 2)});  // thousands of kelvin
    grids.flame.push_back({Fog("heat", 5, 0.2f, "flame"), Stats(0.2, 4)});
    const SceneDesc hot = Parse(MakeLookScene("a.vdb", grids, {}));
    ASSERT_EQ(cold.lights.size(), 2u);
    ASSERT_EQ(hot.lights.size(), 2u);
    EXPECT_NEAR(hot.lights[0].irradiance.r, kLookFireDim * cold.lights[0].irradiance.r,
                1e-6);
    EXPECT_NEAR(hot.lights[1].radiance.g, kLookFireDim * cold.lights[1].radiance.g, 1e-6);
    const VdbMediumDesc& m = *hot.media[0].Vdb();
    EXPECT_EQ(m.temperature.name, std::optional<std::string>("temperature"));
    EXPECT_EQ(m.flame.name, std::optional<std::string>("heat"));
    EXPECT_EQ(m.temperatureScale, 1000);
    // Half the glow each: 2000 K is 16 times 1000 K's luminance, across 1 unit.
    EXPECT_NEAR(m.blackbodyIntensity, 0.5 * kLookGlow / (16 * 1), 1e-5);
    const double luminance = 0.2126 * 1 + 0.7152 * 0.45 + 0.0722 * 0.12;
    EXPECT_NEAR(m.emissionScale, 0.5 * kLookGlow / (4 * 1 * luminance), 1e-4);
    // A grid in kelvin is taken as it is.
    grids.temperature[0].second = Stats(900, 1800);
    const SceneDesc kelvin = Parse(MakeLookScene("a.vdb", grids, {}));
    EXPECT_EQ(kelvin.media[0].Vdb()->temperatureScale, 1);
}

TEST(LookScene, LevelSetIsRenderedAsFogWithANote) {
    LookGrids grids;
    grids.density = Fog("ls_sphere", 20, 0.1f, "");
    grids.density.gridClass = VdbGridClass::LevelSet;
    const LookScene look = MakeLookScene("s.vdb", grids, {});
    const SceneDesc d = Parse(look);
    EXPECT_TRUE(d.media[0].Vdb()->levelSetToFog);
    EXPECT_NEAR(d.media[0].Vdb()->densityScale, kLookOpticalDepth / 2, 1e-5);
    ASSERT_EQ(look.notes.size(), 1u);
    EXPECT_NE(look.notes[0].find("level set"), std::string::npos) << look.notes[0];
    EXPECT_NE(look.summary.find("'ls_sphere' (level set)"), std::string::npos)
        << look.summary;
}

TEST(LookScene, TimeLimitOnlyWhenAsked) {
    LookGrids grids;
    grids.density = Fog("density", 4, 0.25f, "density");
    grids.densityStats = Stats(1, 1);
    LookOptions options;
    EXPECT_EQ(Parse(MakeLookScene("a.vdb", grids, options)).render.timeLimit, 30);
    options.timeLimit = 0;
    EXPECT_EQ(Parse(MakeLookScene("a.vdb", grids, options)).render.timeLimit, 0);
}

TEST(LookGridsRead, FindsTheRolesAndTheMean) {
    const std::string dir = test::TempDir("look_grids");
    const std::string path = dir + "/two.vdb";
    const Transform xform = Transform::Scale(Vec3(0.1f));
    WriteVdbFromFunctions(path, {10, 10, 10}, xform,
                          {{"smoke", [](int i, int, int) { return i < 5 ? 1.0f : 0.5f; }},
                           {"temp", [](int, int, int) { return 1.5f; }}});
    const LookGrids g = ReadLookGrids(path);
    EXPECT_EQ(g.density.name, "smoke");  // no grid is named for the density
    EXPECT_NEAR(g.densityStats.mean, 0.75, 1e-6);
    EXPECT_NEAR(g.densityStats.max, 1, 1e-6);
    EXPECT_NEAR(g.densityStats.p95, 1, 1e-3);
    EXPECT_EQ(g.densityStats.count, 1000u);
    ASSERT_EQ(g.temperature.size(), 1u);
    EXPECT_EQ(g.temperature[0].first.name, "temp");
    EXPECT_NEAR(g.temperature[0].second.max, 1.5, 1e-6);
    EXPECT_TRUE(g.flame.empty());
}

TEST(LookGridsRead, FireFileHasItsFourGrids) {
    const std::string path = test::TempDir("look_fire") + "/fire.vdb";
    WriteFireVolume(16, path);
    const LookGrids g = ReadLookGrids(path);
    EXPECT_EQ(g.density.name, "density");
    ASSERT_EQ(g.temperature.size(), 1u);
    ASSERT_EQ(g.flame.size(), 1u);
    // Different voxels: 2/N, 4/N and 1/N.
    EXPECT_FLOAT_EQ(g.density.voxelSize.x, 0.125f);
    EXPECT_FLOAT_EQ(g.temperature[0].first.voxelSize.x, 0.25f);
    EXPECT_FLOAT_EQ(g.flame[0].first.voxelSize.x, 0.0625f);
    EXPECT_GT(g.temperature[0].second.max, 1.5);  // thousands of kelvin
    EXPECT_LT(g.temperature[0].second.max, 2.2);
    EXPECT_LE(g.density.worldBounds.hi.y, 2.0f);
    EXPECT_GE(g.density.worldBounds.lo.y, 0.0f);
    const std::vector<VdbGridInfo> all = DescribeVdbFile(path);
    const auto cd = std::find_if(all.begin(), all.end(),
                                 [](const VdbGridInfo& i) { return i.name == "Cd"; });
    ASSERT_NE(cd, all.end());
    EXPECT_EQ(cd->valueType, "vec3s");
}

TEST(LookGridsRead, NoFloatGridIsAnError) {
    const std::string path = test::TempDir("look_vec3") + "/v.vdb";
    VdbGridSpec vel{"vel", [](int, int, int) { return 1.0f; }};
    vel.asVec3 = true;
    WriteVdbFromFunctions(path, {4, 4, 4}, Transform(), {vel});
    try {
        ReadLookGrids(path);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(e.message().find("no float grid"), std::string::npos) << e.what();
        EXPECT_NE(e.message().find("'vel' (vec3s"), std::string::npos) << e.what();
    }
}

TEST(LookGridsRead, GridOfZerosIsAnError) {
    const std::string path = test::TempDir("look_zeros") + "/z.vdb";
    WriteVdbVoxels(path, "density", {{{0, 0, 0}, 0.0f}, {{1, 0, 0}, 0.0f}});
    EXPECT_THROW(ReadLookGrids(path), InputError);
}

}  // namespace
}  // namespace mlt
