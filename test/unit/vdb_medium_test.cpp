#include "mlt/media/vdb_medium.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "mlt/core/blackbody.h"
#include "mlt/core/error.h"
#include "mlt/core/rng.h"
#include "mlt/media/vdb_file.h"
#include "mlt/media/vdb_generate.h"
#include "support/media.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

using VoxelFn = std::function<float(int, int, int)>;

/// A grid written by WriteVdbFromFunction, with what an independent reference needs.
struct TestGrid {
    std::array<int, 3> dims;
    Transform gridTransform;  ///< index -> grid world
    VoxelFn value;            ///< voxel values inside dims (zero outside)

    float Voxel(int i, int j, int k) const {
        if (i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2])
            return 0;
        return value(i, j, k);
    }
};

std::string WriteGrid(const TestGrid& g, const std::string& dirName,
                      const std::string& gridName = "density") {
    const std::string path = test::TempDir(dirName) + "/grid.vdb";
    WriteVdbFromFunction(path, gridName, g.dims, g.gridTransform, g.value);
    return path;
}

using test::VdbParams;

/// Own trilinear interpolation of the voxel values at the world point p, given
/// worldFromIndex (double precision, voxel centres at integer index coordinates).
float ReferenceDensity(const TestGrid& g, const Transform& worldFromIndex,
                       const Vec3& p) {
    const Transform inv = worldFromIndex.Inverse();
    double x[3];
    for (int r = 0; r < 3; ++r)
        x[r] = inv.m(r, 0) * p.x + inv.m(r, 1) * p.y + inv.m(r, 2) * p.z + inv.m(r, 3);
    const int i = int(std::floor(x[0])), j = int(std::floor(x[1])),
              k = int(std::floor(x[2]));
    const double u = x[0] - i, v = x[1] - j, w = x[2] - k;
    double sum = 0;
    for (int c = 0; c < 8; ++c) {
        const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
        sum += g.Voxel(i + di, j + dj, k + dk) * (di ? u : 1 - u) * (dj ? v : 1 - v) *
               (dk ? w : 1 - w);
    }
    return float(sum);
}

Vec3 RandomPoint(Rng& rng, const AABB& box) {
    return box.lo + Vec3(rng.Uniform(), rng.Uniform(), rng.Uniform()) * box.Extent();
}

AABB Grown(const AABB& b, float f) {
    const Vec3 e = b.Extent() * f;
    return AABB(b.lo - e, b.hi + e);
}

/// A smooth positive field with zero regions: two blobs far apart.
float TwoBlobs(int i, int j, int k) {
    auto blob = [](double x, double y, double z, double r) {
        const double d2 = x * x + y * y + z * z;
        return d2 < r * r ? 1.5 * (1 - d2 / (r * r)) : 0.0;
    };
    return float(blob(i - 10, j - 12, k - 9, 7) + blob(i - 40, j - 38, k - 36, 9));
}

void ExpectTrilinearMatches(const TestGrid& g, const Transform& sceneTransform,
                            const std::string& dirName) {
    VdbMediumParams p = VdbParams(WriteGrid(g, dirName));
    p.sceneTransform = sceneTransform;
    p.densityScale = 2;
    p.sigmaAMul = RGB(0.1f, 0.2f, 0.3f);
    p.sigmaSMul = RGB(0.9f, 0.8f, 0.7f);
    const auto m = VdbMedium::Load(p);
    const Transform worldFromIndex = sceneTransform * g.gridTransform;
    Rng rng(test::Seed(7));
    int nonZero = 0;
    for (int n = 0; n < 4000; ++n) {
        const Vec3 x = RandomPoint(rng, Grown(m->Bounds(), 0.1f));
        const float ref = ReferenceDensity(g, worldFromIndex, x);
        const MediumCoefficients c = m->At(x);
        const float tol = 1e-4f * (1 + ref);
        ASSERT_NEAR(c.sigma_a.r, 2 * 0.1f * ref, tol) << x;
        ASSERT_NEAR(c.sigma_s.g, 2 * 0.8f * ref, tol) << x;
        ASSERT_NEAR(c.sigma_a.b, 2 * 0.3f * ref, tol) << x;
        EXPECT_TRUE(c.Le.IsBlack());
        nonZero += ref > 0;
    }
    EXPECT_GT(nonZero, 400);  // the test looked at the grid, not only around it
}

TEST(VdbMedium, TrilinearMatchesReferenceForNonUnitVoxels) {
    TestGrid g{
        {20, 16, 12},
        Transform::Translate(Vec3(0.3f, -0.2f, 1)) *
            Transform::Scale(Vec3(0.2f, 0.3f, 0.25f)),
        [](int i, int j, int k) {
            return float(0.6 + 0.5 * std::sin(0.7 * i) * std::cos(0.3 * j) + 0.1 * k);
        }};
    ExpectTrilinearMatches(g, Transform(), "vdb_trilinear_scaled");
    const auto m = VdbMedium::Load(VdbParams(WriteGrid(g, "vdb_voxel_size")));
    EXPECT_NEAR(m->VoxelSize(), std::cbrt(0.2 * 0.3 * 0.25), 1e-6);
}

TEST(VdbMedium, TrilinearMatchesReferenceForRotatedGridAndScene) {
    TestGrid g{{24, 20, 18},
               Transform::Translate(Vec3(1, 2, 3)) * Transform::RotateAxis(1, 30) *
                   Transform::Scale(Vec3(0.1f)),
               [](int i, int j, int k) {
                   return float(1 + std::sin(0.5 * i + 0.2 * j) * std::cos(0.4 * k));
               }};
    const Transform scene = Transform::Translate(Vec3(-2, 0, 1)) *
                            Transform::RotateAxis(2, 45) * Transform::RotateAxis(0, 20) *
                            Transform::Scale(Vec3(1.5f));
    ExpectTrilinearMatches(g, scene, "vdb_trilinear_rotated");
}

TEST(VdbMedium, BoundsAreTheSupportOneVoxelWide) {
    TestGrid g{{10, 8, 6},
               Transform::Translate(Vec3(1, 0, 0)) * Transform::Scale(Vec3(0.5f)),
               [](int, int, int) { return 1.0f; }};
    VdbMediumParams p = VdbParams(WriteGrid(g, "vdb_bounds"));
    const auto m = VdbMedium::Load(p);
    // Voxel centres 0..9 (index) -> support (-1, 10) -> world 1 + 0.5 * [-1, 10].
    EXPECT_NEAR(m->Bounds().lo.x, 0.5f, 1e-5);
    EXPECT_NEAR(m->Bounds().hi.x, 6.0f, 1e-5);
    EXPECT_NEAR(m->Bounds().lo.y, -0.5f, 1e-5);
    EXPECT_NEAR(m->Bounds().hi.z, 3.0f, 1e-5);
    p.clipBounds = AABB(Vec3(-10, 0, -10), Vec3(2, 10, 10));
    const auto clipped = VdbMedium::Load(p);
    EXPECT_NEAR(clipped->Bounds().lo.y, 0.0f, 1e-6);
    EXPECT_NEAR(clipped->Bounds().hi.x, 2.0f, 1e-6);
    EXPECT_EQ(clipped->At(Vec3(2.5f, 1, 1)).SigmaT().MaxComponent(), 0);
    EXPECT_GT(clipped->At(Vec3(1.5f, 1, 1)).SigmaT().MaxComponent(), 0);
}

/// Checks the span contract along `ray` on [tMin, tMax]: sorted, disjoint, inside
/// the interval; every densely sampled point with sigma_t > 0 lies in a span whose
/// majorant bounds it. Returns the number of spans.
size_t CheckSpans(const Medium& m, const Ray& ray, float tMin, float tMax) {
    std::vector<MediumSpan> spans;
    m.AppendSpans(ray, tMin, tMax, &spans);
    for (size_t s = 0; s < spans.size(); ++s) {
        EXPECT_LT(spans[s].t0, spans[s].t1) << ray;
        EXPECT_GE(spans[s].t0, tMin) << ray;
        EXPECT_LE(spans[s].t1, tMax) << ray;
        if (s > 0) {
            EXPECT_LE(spans[s - 1].t1, spans[s].t0) << ray;
        }
    }
    const int n = 3000;
    for (int i = 0; i <= n; ++i) {
        const float t = std::min(tMax, tMin + (tMax - tMin) * i / n);
        const float sigma = m.At(ray(t)).SigmaT().MaxComponent();
        if (sigma == 0) continue;
        const MediumSpan* in = nullptr;
        for (const MediumSpan& s : spans)
            if (t >= s.t0 && t <= s.t1) in = &s;
        if (in == nullptr) {
            std::ostringstream os;
            for (const MediumSpan& s : spans)
                os << " [" << s.t0 << ", " << s.t1 << "] " << s.majorant;
            ADD_FAILURE() << "sigma_t " << sigma << " at t " << t << " outside all spans "
                          << ray << " on [" << tMin << ", " << tMax << "]; spans"
                          << os.str();
            return spans.size();
        }
        if (sigma > in->majorant) {
            ADD_FAILURE() << "sigma_t " << sigma << " > majorant " << in->majorant
                          << " at t " << t << " " << ray;
            return spans.size();
        }
    }
    return spans.size();
}

/// Random rays through (and around) the medium, non-unit directions.
void CheckRandomRays(const Medium& m, uint64_t seed, int rays) {
    Rng rng(test::Seed(seed));
    const AABB box = Grown(m.Bounds(), 0.3f);
    for (int r = 0; r < rays; ++r) {
        const Vec3 o = RandomPoint(rng, box), target = RandomPoint(rng, m.Bounds());
        const Vec3 d = (target - o) * (0.3f + 3 * rng.Uniform());
        const float tMin = 0.2f * rng.Uniform(), tMax = 1 + 2 * rng.Uniform();
        CheckSpans(m, Ray(o, d), tMin, tMax);
        if (::testing::Test::HasFailure()) return;
    }
}

TEST(VdbMedium, SpansCoverTheMediumAndMajorantsBoundIt) {
    TestGrid g{{52, 50, 48},
               Transform::Translate(Vec3(-1, 0.5f, 0)) * Transform::RotateAxis(0, 25) *
                   Transform::Scale(Vec3(0.04f)),
               TwoBlobs};
    VdbMediumParams p = VdbParams(WriteGrid(g, "vdb_spans"));
    p.sceneTransform = Transform::RotateAxis(1, -40) * Transform::Scale(Vec3(1.3f));
    p.densityScale = 3;
    p.sigmaAMul = RGB(0.2f, 0.1f, 0.5f);
    p.sigmaSMul = RGB(0.8f, 0.5f, 0.6f);
    CheckRandomRays(*VdbMedium::Load(p), 11, 300);
    p.clipBounds = AABB(Vec3(-1, 0, -1), Vec3(0.5f, 3, 0.5f));
    CheckRandomRays(*VdbMedium::Load(p), 12, 300);
}

TEST(VdbMedium, EmptyRegionGivesNoSpan) {
    TestGrid g{{52, 50, 48}, Transform::Scale(Vec3(0.1f)), TwoBlobs};
    const auto m = VdbMedium::Load(VdbParams(WriteGrid(g, "vdb_empty_region")));
    std::vector<MediumSpan> spans;
    // Through the middle of the bounding box, far from both blobs (index (10, 40, z)).
    m->AppendSpans(Ray(Vec3(1.0f, 4.0f, -5), Vec3(0, 0, 1)), 0, 20, &spans);
    EXPECT_TRUE(spans.empty()) << spans.size() << " spans, first [" << spans[0].t0 << ", "
                               << spans[0].t1 << "]";
    // Missing the box altogether, and a ray along an axis with zero components.
    m->AppendSpans(Ray(Vec3(-3, 4, 2), Vec3(0, 1, 0)), 0, 100, &spans);
    EXPECT_TRUE(spans.empty());
    // Through the first blob's centre: spans, with the centre inside one.
    m->AppendSpans(Ray(Vec3(1.0f, 1.2f, -5), Vec3(0, 0, 2)), 0, 20, &spans);
    ASSERT_FALSE(spans.empty());
    EXPECT_LT(spans.size(), 4u);  // majorant cells merged when equal
    EXPECT_LE(spans.front().t0, 2.95f);
    EXPECT_GE(spans.back().t1, 2.95f);
}

TEST(VdbMedium, MajorantGridIsLeafAligned) {
    TestGrid g{{52, 50, 48}, Transform::Scale(Vec3(0.1f)), TwoBlobs};
    const auto m = VdbMedium::Load(VdbParams(WriteGrid(g, "vdb_macro")));
    EXPECT_EQ(m->MacroCellVoxels(), 8);
    // Non-zero voxels span index [3, 49] x [5, 47] x [2, 45]: 7 to 8 cells per axis.
    EXPECT_LE(m->MacroCellCount(), 8u * 8u * 8u);
}

// Emission is counted only where sigma_t > 0, so the spans (and the bounds) follow
// the density alone; At still gives the flame's Le everywhere.
TEST(VdbMedium, FlameGridGivesLeAndSpansFollowTheDensity) {
    const std::string path = test::TempDir("vdb_emission") + "/grid.vdb";
    const std::array<int, 3> dims{40, 20, 20};
    WriteVdbFromFunctions(path, dims, Transform::Scale(Vec3(0.1f)),
                          {{"density", [](int i, int, int) { return i < 20 ? 1.0f : 0; }},
                           {"heat", [](int i, int, int) { return i >= 10 ? 2.0f : 0; }}});
    VdbMediumParams p = VdbParams(path);
    p.flame = {"heat", "/emission_grid"};
    p.emissionScale = 3;
    p.emissionColor = RGB(1, 0.5f, 0.25f);
    const auto m = VdbMedium::Load(p);
    EXPECT_TRUE(m->Emits());
    const MediumCoefficients c = m->At(Vec3(1.5f, 1, 1));  // index (15, 10, 10)
    EXPECT_NEAR(c.Le.r, 6, 1e-5);
    EXPECT_NEAR(c.Le.b, 1.5f, 1e-5);
    // Where the density is 0 the medium emits nothing (index (30, 10, 10)).
    const MediumCoefficients outside = m->At(Vec3(3.0f, 1, 1));
    EXPECT_EQ(outside.SigmaT().MaxComponent(), 0);
    EXPECT_EQ(outside.Le, RGB(0));
    std::vector<MediumSpan> spans;
    m->AppendSpans(Ray(Vec3(-1, 1, 1), Vec3(1, 0, 0)), 0, 10, &spans);
    ASSERT_FALSE(spans.empty());
    EXPECT_LE(spans.front().t0, 1.0f);
    // The density reaches index 19, its support index 20: world x = 2, t = 3.
    EXPECT_NEAR(spans.back().t1, 3.0f, 1e-4f);
    EXPECT_NEAR(m->Bounds().hi.x, 2.0f, 1e-5f);
    // Found by its name without "emission_grid"; "" names none.
    const auto found = VdbMedium::Load(VdbParams(path));
    EXPECT_EQ(found->FlameGrid(), "heat");
    EXPECT_TRUE(found->Emits());
    VdbMediumParams none = VdbParams(path);
    none.flame.name = "";
    EXPECT_FALSE(VdbMedium::Load(none)->Emits());
    // A zero scale emits nothing, so nothing is paid for emission. (A grid of zeros
    // is refused when it loads.)
    p.emissionScale = 0;
    EXPECT_FALSE(VdbMedium::Load(p)->Emits());
}

//////////////////////////////////////// Errors

using test::ExpectVdbLoadError;
using test::VdbLoadError;

TEST(VdbMediumErrors, MissingFile) {
    const InputError e = VdbLoadError(VdbParams("/nonexistent/cloud.vdb"));
    EXPECT_EQ(e.file(), "scene.json");
    EXPECT_EQ(e.field(), "/media/0/file");
    EXPECT_NE(e.message().find("/nonexistent/cloud.vdb"), std::string::npos) << e.what();
}

TEST(VdbMediumErrors, NotAVdbFile) {
    const std::string path = test::TempDir("vdb_junk") + "/junk.vdb";
    std::ofstream(path) << "not a vdb file";
    const InputError e = VdbLoadError(VdbParams(path));
    EXPECT_EQ(e.field(), "/media/0/file");
}

TEST(VdbMediumErrors, MissingGridListsTheGrids) {
    TestGrid g{{8, 8, 8}, Transform(), [](int, int, int) { return 1.0f; }};
    VdbMediumParams p = VdbParams(WriteGrid(g, "vdb_missing_grid", "smoke"));
    InputError e = VdbLoadError(p);
    EXPECT_EQ(e.field(), "/media/0/grid");
    EXPECT_NE(e.message().find("no density grid"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("'smoke' (float, fog volume)"), std::string::npos)
        << e.what();
    p.density.name = "densty";
    e = VdbLoadError(p);
    EXPECT_EQ(e.field(), "/media/0/grid");
    EXPECT_NE(e.message().find("no grid named 'densty'"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("'smoke' (float, fog volume)"), std::string::npos)
        << e.what();
}

TEST(VdbMediumErrors, LevelSetIsRefusedWithAHint) {
    const std::string path = test::TempDir("vdb_level_set") + "/ls.vdb";
    WriteVdbFromFunction(
        path, "density", {16, 16, 16}, Transform::Scale(Vec3(0.1f)),
        [](int i, int j, int k) {
            return float(0.1 * std::hypot(i - 8, j - 8, k - 8) - 0.5);
        },
        /*asLevelSet=*/true);
    const InputError e = VdbLoadError(VdbParams(path));
    EXPECT_EQ(e.field(), "/media/0/grid");
    EXPECT_NE(e.message().find("is a level set (signed distance), not a density"),
              std::string::npos)
        << e.what();
    EXPECT_NE(e.message().find("\"level_set_to_fog\": true"), std::string::npos)
        << e.what();
}

TEST(VdbMediumErrors, NanVoxelsAreCounted) {
    TestGrid g{{8, 8, 8}, Transform(), [](int i, int j, int k) {
                   return i == 2 && k < 3 && j == 1 ? std::nanf("") : 1.0f;
               }};
    const InputError e = VdbLoadError(VdbParams(WriteGrid(g, "vdb_nan")));
    EXPECT_EQ(e.field(), "/media/0/grid");
    EXPECT_NE(e.message().find("3 NaN or infinite voxel values"), std::string::npos)
        << e.what();
}

TEST(VdbMediumErrors, NegativeVoxelsAreCounted) {
    TestGrid g{
        {8, 8, 8}, Transform(), [](int i, int, int) { return i < 2 ? -0.5f : 1.0f; }};
    const InputError e = VdbLoadError(VdbParams(WriteGrid(g, "vdb_negative")));
    EXPECT_EQ(e.field(), "/media/0/grid");
    EXPECT_NE(e.message().find("128 negative voxel values"), std::string::npos)
        << e.what();
}

TEST(VdbMediumErrors, EmptyGrid) {
    TestGrid g{{8, 8, 8}, Transform(), [](int, int, int) { return 0.0f; }};
    const InputError e = VdbLoadError(VdbParams(WriteGrid(g, "vdb_empty")));
    EXPECT_EQ(e.field(), "/media/0/grid");
    EXPECT_NE(e.message().find("empty"), std::string::npos) << e.what();
}

TEST(VdbMediumErrors, MissingEmissionGrid) {
    TestGrid g{{8, 8, 8}, Transform(), [](int, int, int) { return 1.0f; }};
    VdbMediumParams p = VdbParams(WriteGrid(g, "vdb_no_emission"));
    p.flame = {"temperature", "/emission_grid"};
    EXPECT_EQ(VdbLoadError(p).field(), "/media/0/emission_grid");
}

//////////////////////////////////////// Level set conversion

TEST(VdbMedium, LevelSetToFogFillsTheInterior) {
    // A sphere of radius 0.8 (40 voxels of 0.02): the interior becomes tiles of 1.
    const std::string path = test::TempDir("vdb_ls_fog") + "/ls.vdb";
    WriteVdbFromFunction(
        path, "density", {100, 100, 100},
        Transform::Translate(Vec3(-1)) * Transform::Scale(Vec3(0.02f)),
        [](int i, int j, int k) {
            return float(0.02 * std::hypot(i - 50, j - 50, k - 50) - 0.8);
        },
        /*asLevelSet=*/true);
    VdbMediumParams p = VdbParams(path);
    p.levelSetToFog = true;
    const auto m = VdbMedium::Load(p);
    EXPECT_NEAR(m->At(Vec3(0.0f)).SigmaT().r, 1.0f, 1e-6);
    EXPECT_NEAR(m->At(Vec3(0.3f, -0.4f, 0.2f)).SigmaT().r, 1.0f, 1e-6);
    EXPECT_EQ(m->At(Vec3(0.9f, 0, 0)).SigmaT().r, 0);
    EXPECT_NEAR(m->Bounds().hi.x, 0.8f, 0.05f);
    CheckRandomRays(*m, 21, 100);
}

//////////////////////////////////////// Threads and lifetime

TEST(VdbMedium, ManyMediaAndThreadsAgree) {
    TestGrid a{{20, 20, 20}, Transform::Scale(Vec3(0.1f)), [](int i, int, int) {
                   return 1.0f + i;
               }};
    TestGrid b{{20, 20, 20}, Transform::Scale(Vec3(0.1f)), [](int, int j, int) {
                   return 2.0f + j;
               }};
    const std::string pathA = WriteGrid(a, "vdb_threads_a"),
                      pathB = WriteGrid(b, "vdb_threads_b");
    auto check = [&](uint64_t seed) {
        // More media than a thread's accessor cache has slots (8), created and
        // destroyed while the thread runs.
        for (int round = 0; round < 3; ++round) {
            std::vector<std::unique_ptr<VdbMedium>> media;
            for (int n = 0; n < 12; ++n)
                media.push_back(VdbMedium::Load(VdbParams(n % 2 ? pathB : pathA)));
            Rng rng(seed, round);
            for (int n = 0; n < 2000; ++n) {
                const int which = int(rng.UniformInt(12));
                const Vec3 x = RandomPoint(rng, AABB(Vec3(0.05f), Vec3(1.85f)));
                const float ref = ReferenceDensity(which % 2 ? b : a, b.gridTransform, x);
                const float got = media[which]->At(x).sigma_s.r;
                if (std::abs(got - ref) > 1e-4f * (1 + ref)) {
                    ADD_FAILURE() << "medium " << which << " at " << x << ": " << got
                                  << " != " << ref;
                    return;
                }
            }
        }
    };
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) threads.emplace_back(check, 100 + t);
    for (std::thread& t : threads) t.join();
}

TEST(VdbMedium, ToStringNamesFileAndGrid) {
    TestGrid g{{8, 8, 8}, Transform(), [](int, int, int) { return 0.5f; }};
    const std::string path = WriteGrid(g, "vdb_tostring");
    const std::string s = VdbMedium::Load(VdbParams(path))->ToString();
    EXPECT_NE(s.find(path), std::string::npos) << s;
    EXPECT_NE(s.find("grid=density"), std::string::npos) << s;
    EXPECT_NE(s.find("active_voxels=512"), std::string::npos) << s;
    EXPECT_NE(s.find("value_range=[0.5, 0.5]"), std::string::npos) << s;
}

//////////////////////////////////////// Grids by role

/// Three grids of one file, each with its own voxel size, extent and transform.
struct RoleFile {
    TestGrid density{{24, 20, 22},
                     Transform::Translate(Vec3(-1.2f, -1, -1.1f)) *
                         Transform::Scale(Vec3(0.1f, 0.1f, 0.1f)),
                     [](int i, int j, int k) {
                         return 0.5f + 0.4f * std::sin(0.4f * i + 0.3f * j - 0.2f * k);
                     }};
    TestGrid temperature{
        {9, 11, 10},
        Transform::Translate(Vec3(-0.9f, -1.2f, -1)) * Transform::RotateAxis(2, 30) *
            Transform::Scale(Vec3(0.23f, 0.2f, 0.21f)),
        [](int i, int j, int k) { return 1 + 0.1f * i + 0.05f * (j + k); }};
    TestGrid flame{
        {30, 26, 28},
        Transform::Translate(Vec3(-1, -1.05f, -0.95f)) * Transform::RotateAxis(0, -20) *
            Transform::Scale(Vec3(0.07f)),
        [](int i, int j, int k) { return float((i + 2 * j + 3 * k) % 7) / 3; }};

    std::string Write(const std::string& dirName, const std::string& densityName,
                      const std::string& temperatureName,
                      const std::string& flameName) const {
        const std::string path = test::TempDir(dirName) + "/roles.vdb";
        auto spec = [](const std::string& name, const TestGrid& g) {
            VdbGridSpec s{name, g.value};
            s.indexToWorld = g.gridTransform;
            s.dims = g.dims;
            return s;
        };
        WriteVdbFromFunctions(
            path, density.dims, density.gridTransform,
            {spec("velocity", flame), spec(flameName, flame),
             spec(temperatureName, temperature), spec(densityName, density)});
        return path;
    }
};

TEST(VdbMediumRoles, EachGridIsSampledThroughItsOwnTransform) {
    const RoleFile f;
    VdbMediumParams p =
        VdbParams(f.Write("vdb_roles", "density", "temperature", "flame"));
    p.sceneTransform = Transform::Translate(Vec3(0.2f, 0.1f, -0.3f)) *
                       Transform::RotateAxis(1, 25) * Transform::Scale(Vec3(1.3f));
    p.densityScale = 2;
    p.sigmaAMul = RGB(0.25f);
    p.sigmaSMul = RGB(0.75f);
    p.emissionScale = 3;
    p.emissionColor = RGB(1, 0.5f, 0.25f);
    p.temperatureScale = 1000;
    p.temperatureOffset = 200;
    p.blackbodyIntensity = 0.5f;
    const auto m = VdbMedium::Load(p);
    EXPECT_EQ(m->DensityGrid(), "density");
    EXPECT_EQ(m->TemperatureGrid(), "temperature");
    EXPECT_EQ(m->FlameGrid(), "flame");
    EXPECT_TRUE(m->Emits());
    Rng rng(test::Seed(11));
    int inAll = 0;
    for (int n = 0; n < 4000; ++n) {
        const Vec3 x = RandomPoint(rng, Grown(m->Bounds(), 0.05f));
        const float d =
            ReferenceDensity(f.density, p.sceneTransform * f.density.gridTransform, x);
        const float t = ReferenceDensity(
            f.temperature, p.sceneTransform * f.temperature.gridTransform, x);
        const float e =
            ReferenceDensity(f.flame, p.sceneTransform * f.flame.gridTransform, x);
        const MediumCoefficients c = m->At(x);
        ASSERT_NEAR(c.sigma_s.g, 1.5f * d, 1e-4f * (1 + d)) << x;
        // kelvin is 200 K outside the temperature grid (its background 0); nothing
        // emits where the density is 0.
        const RGB le = d == 0 ? RGB(0)
                              : RGB(1, 0.5f, 0.25f) * (3 * e) +
                                    0.5f * BlackbodyRadiance(1000 * t + 200);
        for (int ch = 0; ch < 3; ++ch)
            ASSERT_NEAR(c.Le[ch], le[ch], 2e-3f * (1e-3f + le[ch])) << x << " " << ch;
        inAll += d > 0 && t > 0 && e > 0;
    }
    EXPECT_GT(inAll, 300);  // the test looked where all three grids are
}

TEST(VdbMediumRoles, FoundByCommonNamesCaseInsensitively) {
    const RoleFile f;
    const std::string path = f.Write("vdb_roles_names", "Density", "TEMP", "Fuel");
    const auto m = VdbMedium::Load(VdbParams(path));
    EXPECT_EQ(m->DensityGrid(), "Density");
    EXPECT_EQ(m->TemperatureGrid(), "TEMP");
    EXPECT_EQ(m->FlameGrid(), "Fuel");
    // mlt-vdbinfo's roles.
    std::map<std::string, std::string> roles;
    for (const VdbGridInfo& g : DescribeVdbFile(path)) roles[g.name] = g.role;
    EXPECT_EQ(roles["Density"], "density");
    EXPECT_EQ(roles["TEMP"], "temperature");
    EXPECT_EQ(roles["Fuel"], "flame");
    EXPECT_EQ(roles["velocity"], "");
    // A grid named for one role is not found by name for another, and "" is none.
    VdbMediumParams p = VdbParams(path);
    p.flame = {"TEMP", "/grids/flame"};
    p.temperature.name = "";
    const auto n = VdbMedium::Load(p);
    EXPECT_EQ(n->FlameGrid(), "TEMP");
    EXPECT_EQ(n->TemperatureGrid(), "");
}

TEST(VdbMediumRoles, ConstantTemperatureGivesPlanckColourTimesIntensity) {
    const std::string path = test::TempDir("vdb_roles_constant") + "/t.vdb";
    WriteVdbFromFunctions(path, {8, 8, 8}, Transform::Scale(Vec3(0.25f)),
                          {{"density", [](int, int, int) { return 1.0f; }},
                           {"temperature", [](int, int, int) { return 1.0f; }}});
    VdbMediumParams p = VdbParams(path);
    p.temperatureScale = 1800;
    p.blackbodyIntensity = 2;
    const RGB le = VdbMedium::Load(p)->At(Vec3(1, 1, 1)).Le;
    const RGB expected = BlackbodyRadiance(1800) * 2;
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(le[ch], expected[ch], 1e-5f * expected.r);
    EXPECT_GT(le.r, le.g);  // 1800 K is orange
    p.blackbodyIntensity = 0;
    EXPECT_FALSE(VdbMedium::Load(p)->Emits());
}

TEST(VdbMediumRolesErrors, Vec3GridAsDensity) {
    const std::string path = test::TempDir("vdb_roles_vec3") + "/v.vdb";
    VdbGridSpec v{"vel", [](int, int, int) { return 1.0f; }};
    v.asVec3 = true;
    WriteVdbFromFunctions(path, {8, 8, 8}, Transform(),
                          {v, {"density", [](int, int, int) { return 1.0f; }}});
    VdbMediumParams p = VdbParams(path);
    p.density = {"vel", "/grids/density"};
    ExpectVdbLoadError(p, "/media/0/grids/density",
                       "holds vec3s values; only float grids");
}

TEST(VdbMediumRolesErrors, NegativeKelvinIsRefusedWithItsCount) {
    const std::string path = test::TempDir("vdb_roles_kelvin") + "/k.vdb";
    WriteVdbFromFunctions(
        path, {8, 8, 8}, Transform(),
        {{"density", [](int, int, int) { return 1.0f; }},
         {"temperature", [](int i, int, int) { return i < 2 ? -1.0f : 3.0f; }}});
    VdbMediumParams p = VdbParams(path);
    p.temperatureScale = 100;
    ExpectVdbLoadError(
        p, "/media/0/grids/temperature",
        "temperature grid 'temperature' gives negative kelvin at 128 voxels "
        "(down to -100 K");
    // An offset that lifts every value to >= 0 K makes it valid; one below 0 refuses
    // all space (the background).
    p.temperatureOffset = 100;
    EXPECT_TRUE(VdbMedium::Load(p)->Emits());
    p.temperatureOffset = -1;
    p.temperatureScale = 0;
    ExpectVdbLoadError(p, "/media/0/grids/temperature", "gives negative kelvin");
}

TEST(VdbMediumRolesErrors, NameThatMatchesNoGrid) {
    const RoleFile f;
    VdbMediumParams p =
        VdbParams(f.Write("vdb_roles_missing", "density", "temperature", "flame"));
    p.temperature = {"tmp", "/grids/temperature"};
    ExpectVdbLoadError(p, "/media/0/grids/temperature",
                       "no grid named 'tmp' in '" + p.file + "'; the file has the grids");
    p = VdbParams(f.Write("vdb_roles_nodensity", "smoke", "temperature", "flame"));
    ExpectVdbLoadError(p, "/media/0/grid", "no density grid in");
}

}  // namespace
}  // namespace mlt
