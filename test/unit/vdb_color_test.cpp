// Issue 14 parts 3 and 4: the colour role (a Vec3 grid tinting the albedo), half and
// vector grids, backgrounds, huge tiles and velocity grids.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <thread>

#include "mlt/core/blackbody.h"
#include "mlt/core/error.h"
#include "mlt/core/rng.h"
#include "mlt/media/cell_media.h"
#include "mlt/media/media.h"
#include "mlt/media/vdb_file.h"
#include "mlt/media/vdb_generate.h"
#include "support/media.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

using test::ExpectVdbLoadError;
using test::VdbLoadError;
using test::VdbParams;
using Rgb3 = std::array<float, 3>;
using VoxelFn = std::function<float(int, int, int)>;

/// Own trilinear interpolation of `voxel` (zero outside [0, dims)) at the world point
/// p, given worldFromIndex, in double precision.
double Trilinear(const VoxelFn& voxel, const std::array<int, 3>& dims,
                 const Transform& worldFromIndex, const Vec3& p) {
    const Transform inv = worldFromIndex.Inverse();
    double x[3];
    for (int r = 0; r < 3; ++r)
        x[r] = inv.m(r, 0) * p.x + inv.m(r, 1) * p.y + inv.m(r, 2) * p.z + inv.m(r, 3);
    const int i = int(std::floor(x[0])), j = int(std::floor(x[1])),
              k = int(std::floor(x[2]));
    const double u = x[0] - i, v = x[1] - j, w = x[2] - k;
    double sum = 0;
    for (int c = 0; c < 8; ++c) {
        const int a = i + (c & 1), b = j + ((c >> 1) & 1), e = k + ((c >> 2) & 1);
        if (a < 0 || b < 0 || e < 0 || a >= dims[0] || b >= dims[1] || e >= dims[2])
            continue;
        sum += voxel(a, b, e) * ((c & 1) ? u : 1 - u) * ((c & 2) ? v : 1 - v) *
               ((c & 4) ? w : 1 - w);
    }
    return sum;
}

VdbGridSpec ColorSpec(const std::string& name, std::function<Rgb3(int, int, int)> f) {
    VdbGridSpec s{name, nullptr};
    s.vec3Value = std::move(f);
    return s;
}

const VoxelFn kOnes = [](int, int, int) { return 1.0f; };

/// A density and a colour grid, each with its own voxel size, extent and transform.
struct ColorFile {
    std::array<int, 3> densityDims{20, 18, 22};
    Transform densityXform =
        Transform::Translate(Vec3(-1, -0.9f, -1.1f)) * Transform::Scale(Vec3(0.1f));
    VoxelFn density = [](int i, int j, int k) {
        return 0.6f + 0.3f * std::sin(0.5f * i - 0.3f * j + 0.2f * k);
    };
    std::array<int, 3> colorDims{13, 11, 12};
    Transform colorXform = Transform::Translate(Vec3(-0.8f, -1, -0.9f)) *
                           Transform::RotateAxis(2, 25) *
                           Transform::Scale(Vec3(0.17f, 0.15f, 0.16f));
    static float Channel(int c, int i, int j, int k) {
        return 0.5f + 0.45f * std::cos(0.7f * i + 0.4f * (c + 1) * j - 0.3f * k + c);
    }

    std::string Write(const std::string& dir, const std::string& colorName,
                      bool half = false) const {
        const std::string path = test::TempDir(dir) + "/color.vdb";
        VdbGridSpec d{"density", density};
        VdbGridSpec c = ColorSpec(colorName, [](int i, int j, int k) {
            return Rgb3{Channel(0, i, j, k), Channel(1, i, j, k), Channel(2, i, j, k)};
        });
        c.indexToWorld = colorXform;
        c.dims = colorDims;
        c.half = half;
        WriteVdbFromFunctions(path, densityDims, densityXform, {c, d});
        return path;
    }
};

Vec3 RandomPoint(Rng& rng, const AABB& b) {
    return b.lo + Vec3(rng.Uniform(), rng.Uniform(), rng.Uniform()) * b.Extent();
}

//////////////////////////////////////// Colour

TEST(VdbColor, TintsTheAlbedoThroughItsOwnTransform) {
    const ColorFile f;
    VdbMediumParams p = VdbParams(f.Write("vdb_color_sampling", "Cd"));
    p.sceneTransform = Transform::Translate(Vec3(0.1f, -0.2f, 0.3f)) *
                       Transform::RotateAxis(0, 15) * Transform::Scale(Vec3(1.2f));
    p.densityScale = 2;
    p.sigmaAMul = RGB(0.1f, 0.2f, 0.3f);
    p.sigmaSMul = RGB(0.9f, 0.8f, 0.7f);
    const auto m = VdbMedium::Load(p);
    EXPECT_EQ(m->ColorGrid(), "Cd");  // found by name, case-insensitively
    EXPECT_TRUE(m->Notes().empty());
    const Transform dWorld = p.sceneTransform * f.densityXform;
    const Transform cWorld = p.sceneTransform * f.colorXform;
    Rng rng(test::Seed(141));
    int tinted = 0;
    for (int n = 0; n < 3000; ++n) {
        const Vec3 x = RandomPoint(rng, m->Bounds());
        const double d = Trilinear(f.density, f.densityDims, dWorld, x);
        const MediumCoefficients c = m->At(x);
        for (int ch = 0; ch < 3; ++ch) {
            const double col = Trilinear(
                [ch](int i, int j, int k) { return ColorFile::Channel(ch, i, j, k); },
                f.colorDims, cWorld, x);
            const double sigma_t = 2 * d * (p.sigmaAMul[ch] + p.sigmaSMul[ch]);
            const double sigma_s = 2 * d * p.sigmaSMul[ch] * col;
            ASSERT_NEAR(c.sigma_s[ch], sigma_s, 1e-5 * (1 + sigma_t)) << x << " " << ch;
            ASSERT_NEAR(c.SigmaT()[ch], sigma_t, 1e-5 * (1 + sigma_t)) << x << " " << ch;
            tinted += d > 0 && col > 0 && col < 0.9;
        }
    }
    EXPECT_GT(tinted, 1000);  // the points were where both grids are
}

TEST(VdbColor, KeepsSigmaTAndTheMajorants) {
    const ColorFile f;
    const std::string path = f.Write("vdb_color_majorant", "color");
    VdbMediumParams p = VdbParams(path);
    const auto tinted = VdbMedium::Load(p);
    p.color.name = "";  // none
    const auto plain = VdbMedium::Load(p);
    EXPECT_EQ(plain->ColorGrid(), "");
    Rng rng(test::Seed(142));
    for (int n = 0; n < 200; ++n) {
        const Vec3 o = RandomPoint(rng, tinted->Bounds());
        const Ray ray(o, Normalize(Vec3(rng.Uniform() - 0.5f, rng.Uniform() - 0.5f, 1)));
        std::vector<MediumSpan> a, b;
        tinted->AppendSpans(ray, 0, 10, &a);
        plain->AppendSpans(ray, 0, 10, &b);
        ASSERT_EQ(a.size(), b.size());
        for (size_t i = 0; i < a.size(); ++i) {
            ASSERT_EQ(a[i].majorant, b[i].majorant);
            for (float t = a[i].t0; t < a[i].t1; t += 0.01f)
                ASSERT_LE(tinted->At(ray(t)).SigmaT().MaxComponent(), a[i].majorant);
        }
    }
}

// Each thread has its own vec3 accessors: threads sampling two tinted media at once
// see what one thread sees.
TEST(VdbColor, ThreadsAgreeWithOneThread) {
    const ColorFile f;
    const auto a = VdbMedium::Load(VdbParams(f.Write("vdb_color_threads_a", "Cd")));
    const auto b = VdbMedium::Load(VdbParams(f.Write("vdb_color_threads_b", "Cd", true)));
    Rng rng(test::Seed(146));
    std::vector<Vec3> points(4000);
    for (Vec3& x : points) x = RandomPoint(rng, a->Bounds());
    std::vector<RGB> expected;
    for (const Vec3& x : points) expected.push_back(a->At(x).sigma_s + b->At(x).sigma_s);
    std::vector<int> mismatches(4, 0);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (size_t i = size_t(t); i < points.size(); i += 2)
                mismatches[size_t(t)] +=
                    !(a->At(points[i]).sigma_s + b->At(points[i]).sigma_s == expected[i]);
        });
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

// With constant values chosen exact in float (density 1, albedo 0.75, colour 0.5, so
// sigma_s = 0.375 and sigma_a = 0.625 either way), a tinted medium and one of albedo
// 0.375 give the same coefficients, the same free flights for the same random numbers
// in every tracker, and the same cell model for MLT.
TEST(VdbColor, ConstantColourIsTheAlbedoTimesTheColour) {
    const std::string path = test::TempDir("vdb_color_constant") + "/c.vdb";
    // The colour's background is its value: constant everywhere, not fading to 0.
    VdbGridSpec color = ColorSpec("Cd", [](int, int, int) {
        return Rgb3{0.5f, 0.5f, 0.5f};
    });
    color.vec3Background = Rgb3{0.5f, 0.5f, 0.5f};
    color.tiles = {{1, {0, 0, 0}, 0.5f}};  // a grid of one tile
    WriteVdbFromFunctions(path, {16, 16, 16}, Transform::Scale(Vec3(1.0f / 16)),
                          {{"density", kOnes}, color});
    VdbMediumParams p = VdbParams(path);
    p.sigmaSMul = RGB(0.75f);
    p.sigmaAMul = RGB(0.25f);
    const MediumPtr tinted = VdbMedium::Load(p);
    p.color.name = "";
    p.sigmaSMul = RGB(0.375f);
    p.sigmaAMul = RGB(0.625f);
    const MediumPtr scaled = VdbMedium::Load(p);
    for (MarchMethod method : {MarchMethod::Delta, MarchMethod::RandomOffset}) {
        const MediaSet a = test::SetOf(tinted, test::March(method));
        const MediaSet b = test::SetOf(scaled, test::March(method));
        const CellMedia ca(a, 1), cb(b, 1);
        Rng pick(test::Seed(143)), ra(test::Seed(144)), rb(test::Seed(144));
        for (int n = 0; n < 500; ++n) {
            // Inside, where the density is exactly 1, for the whole ray (tMax 0.5).
            const Vec3 o = RandomPoint(pick, AABB(Vec3(0.1f), Vec3(0.4f)));
            const Ray ray(o, Normalize(Vec3(pick.Uniform(), 1, pick.Uniform())));
            const MediumCoefficients x = tinted->At(o), y = scaled->At(o);
            ASSERT_EQ(x.sigma_s, y.sigma_s);
            ASSERT_EQ(x.sigma_a, y.sigma_a);
            const FreeFlight fa = a.SampleFreeFlight(ray, 0.5f, ra);
            const FreeFlight fb = b.SampleFreeFlight(ray, 0.5f, rb);
            ASSERT_EQ(fa.scattered, fb.scattered);
            ASSERT_EQ(fa.t, fb.t);
            ASSERT_EQ(fa.weight, fb.weight);
            if (fa.scattered) {
                ASSERT_EQ(fa.point.sigma_s[0], fb.point.sigma_s[0]);
            }
            const float u = pick.Uniform(), v = pick.Uniform();
            const CellFlight ga = ca.SampleFreeFlight(ray, 0.5f, u, v);
            const CellFlight gb = cb.SampleFreeFlight(ray, 0.5f, u, v);
            ASSERT_EQ(ga.t, gb.t);
            ASSERT_EQ(ga.pdf, gb.pdf);
            ASSERT_EQ(ga.scattered, gb.scattered);
            if (ga.scattered) {
                ASSERT_EQ(ga.mp.sigma_s[0], gb.mp.sigma_s[0]);
            }
            ASSERT_EQ(ca.At(o).sigma_s[0], cb.At(o).sigma_s[0]);
            ASSERT_EQ(ca.At(o).sigma_t, cb.At(o).sigma_t);
        }
    }
}

// The energy scattered at the first collision along a ray of length L through a
// homogeneous medium: E[weight * sigma_s] = albedo * colour * (1 - exp(-sigma_t L)) per
// channel. 20000 delta-tracked flights through a medium of density 1.5 tinted by
// (1, 0.5, 0.2). False-alarm rate: 2e-6 (three t-tests under the Sidak rule,
// support/stat_rule.h).
TEST(VdbColor, FirstScatteringEnergyFollowsTheColour) {
    const std::string path = test::TempDir("vdb_color_energy") + "/e.vdb";
    WriteVdbFromFunctions(path, {16, 16, 16}, Transform::Scale(Vec3(1.0f / 8)),
                          {{"density", [](int, int, int) { return 1.5f; }},
                           ColorSpec("color", [](int, int, int) {
                               return Rgb3{1, 0.5f, 0.2f};
                           })});
    VdbMediumParams p = VdbParams(path);
    p.sigmaSMul = RGB(0.8f);
    p.sigmaAMul = RGB(0.2f);
    const MediaSet set = test::SetOf(VdbMedium::Load(p), test::March(MarchMethod::Delta));
    const float L = 1;
    const Ray ray(Vec3(1, 1, 0.25f), Vec3(0, 0, 1));
    Rng rng(test::Seed(145));
    std::vector<double> values[3];
    for (int n = 0; n < 20000; ++n) {
        const FreeFlight f = set.SampleFreeFlight(ray, L, rng);
        for (int ch = 0; ch < 3; ++ch)
            values[ch].push_back(
                f.scattered ? double(f.weight[ch] * f.point.sigma_s[0][ch]) : 0.0);
    }
    const float colour[3] = {1, 0.5f, 0.2f};
    test::Family family(3, 2e-6);
    for (int ch = 0; ch < 3; ++ch) {
        const double expected = 0.8 * colour[ch] * (1 - std::exp(-1.5 * L));
        const test::TStat t = test::Against(test::MeanOf(values[ch]), expected);
        EXPECT_TRUE(family.Check(t)) << "channel " << ch << ": " << family.Describe(t);
    }
}

TEST(VdbColor, ValuesOutsideZeroOneAreClampedAndCounted) {
    const std::string path = test::TempDir("vdb_color_clamp") + "/k.vdb";
    // 8^3 voxels: i == 0 above 1 (64 voxels), i == 1 below 0 (64), the rest in range.
    WriteVdbFromFunctions(path, {8, 8, 8}, Transform(),
                          {{"density", kOnes}, ColorSpec("Cd", [](int i, int, int) {
                               if (i == 0) return Rgb3{1.7f, 0.5f, 1};
                               if (i == 1) return Rgb3{0.2f, -0.5f, 0.3f};
                               return Rgb3{0.25f, 0.5f, 0.75f};
                           })});
    VdbMediumParams p = VdbParams(path);
    std::vector<std::string> notes;
    p.note = [&](const std::string& line) { notes.push_back(line); };
    const auto m = VdbMedium::Load(p);
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_EQ(notes[0],
              "scene.json: /media/0/grids/color: colour grid 'Cd' has 128 voxel values "
              "outside [0, 1] (from -0.5 to 1.7), clamped to [0, 1]");
    EXPECT_EQ(m->Notes(), notes);
    EXPECT_EQ(m->At(Vec3(0, 4, 4)).sigma_s, RGB(1, 0.5f, 1));
    EXPECT_EQ(m->At(Vec3(1, 4, 4)).sigma_s, RGB(0.2f, 0, 0.3f));
    for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(m->At(Vec3(1, 4, 4)).SigmaT()[ch], 1, 1e-6);
}

TEST(VdbColor, BackgroundIsTheColourWhereTheGridHasNoVoxels) {
    const std::string path = test::TempDir("vdb_color_background") + "/b.vdb";
    VdbGridSpec c = ColorSpec("colour", [](int i, int, int) {
        return i < 4 ? Rgb3{1, 0, 0} : Rgb3{0.5f, 0.25f, 2};
    });
    c.dims = std::array<int, 3>{8, 8, 8};
    c.vec3Background = Rgb3{0.5f, 0.25f, 2};  // clamped to (0.5, 0.25, 1)
    WriteVdbFromFunctions(path, {16, 16, 16}, Transform(), {{"density", kOnes}, c});
    VdbMediumParams p = VdbParams(path);
    std::vector<std::string> notes;
    p.note = [&](const std::string& line) { notes.push_back(line); };
    const auto m = VdbMedium::Load(p);
    EXPECT_EQ(m->At(Vec3(2, 2, 2)).sigma_s, RGB(1, 0, 0));
    EXPECT_EQ(m->At(Vec3(12, 12, 12)).sigma_s, RGB(0.5f, 0.25f, 1));
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_NE(notes[0].find("'colour' has its background outside [0, 1] (from 2 to 2)"),
              std::string::npos)
        << notes[0];
}

TEST(VdbColorErrors, FloatGridAsColourAndVec3GridAsDensity) {
    const std::string path = test::TempDir("vdb_color_types") + "/t.vdb";
    WriteVdbFromFunctions(
        path, {8, 8, 8}, Transform(),
        {{"density", kOnes}, {"color", kOnes}, ColorSpec("tint", [](int, int, int) {
             return Rgb3{1, 1, 1};
         })});
    VdbMediumParams p = VdbParams(path);
    ExpectVdbLoadError(
        p, "/media/0/grids/color",
        "colour grid 'color' of '" + path +
            "' holds float values; a colour grid must hold vec3s (RGB) values");
    p.color = {"tint", "/grids/color"};
    EXPECT_EQ(VdbMedium::Load(p)->ColorGrid(), "tint");
    p.density = {"tint", "/grids/density"};
    p.color = {"", "/grids/color"};
    ExpectVdbLoadError(
        p, "/media/0/grids/density",
        "grid 'tint' of '" + path + "' holds vec3s values; only float grids");
}

TEST(VdbColorErrors, NonFiniteColourIsRefused) {
    const std::string path = test::TempDir("vdb_color_nan") + "/n.vdb";
    WriteVdbFromFunctions(path, {8, 8, 8}, Transform(),
                          {{"density", kOnes}, ColorSpec("Cd", [](int i, int, int) {
                               return Rgb3{i == 3 ? NAN : 0.5f, 0.5f, 0.5f};
                           })});
    ExpectVdbLoadError(
        VdbParams(path), "/media/0/grids/color",
        "has 64 NaN or infinite values (background included); a colour must be "
        "finite");
}

TEST(VdbColor, GridsOfNoRoleAreIgnored) {
    const std::string path = test::TempDir("vdb_color_norole") + "/r.vdb";
    WriteVdbFromFunctions(
        path, {8, 8, 8}, Transform(),
        {{"density", kOnes}, {"pressure", kOnes}, ColorSpec("rest", [](int, int, int) {
             return Rgb3{1, 0, 0};
         })});
    const auto m = VdbMedium::Load(VdbParams(path));
    EXPECT_EQ(m->ColorGrid(), "");
    EXPECT_EQ(m->VelocityGrid(), "");
    EXPECT_EQ(m->At(Vec3(4, 4, 4)).sigma_s, RGB(1));
}

//////////////////////////////////////// Velocity

TEST(VdbVelocity, IsReportedAndNotRead) {
    const std::string path = test::TempDir("vdb_velocity") + "/v.vdb";
    WriteVdbFromFunctions(path, {8, 8, 8}, Transform(),
                          {{"v", kOnes},  // a float grid named v is no velocity
                           ColorSpec("Vel",
                                     [](int, int, int) {
                                         return Rgb3{1, 2, 3};
                                     }),
                           {"density", kOnes}});
    VdbMediumParams p = VdbParams(path);
    std::vector<std::string> notes;
    p.note = [&](const std::string& line) { notes.push_back(line); };
    const auto m = VdbMedium::Load(p);
    EXPECT_EQ(m->VelocityGrid(), "Vel");
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_EQ(notes[0],
              "scene.json: /media/0: velocity grid 'Vel' is not used (motion blur is not "
              "implemented); it was not read");
    std::map<std::string, std::string> roles;
    for (const VdbGridInfo& g : DescribeVdbFile(path)) roles[g.name] = g.role;
    EXPECT_EQ(roles["Vel"], "velocity");
    EXPECT_EQ(roles["v"], "");
    EXPECT_EQ(roles["density"], "density");
}

//////////////////////////////////////// Half and vector grids

// Values k / 64 are exact in half; 0.1 is not (half keeps 11 significant bits).
TEST(VdbHalf, HalfFloatAndVec3GridsReadAsSaved) {
    auto write = [](const std::string& dir, bool half) {
        const std::string path = test::TempDir(dir) + "/h.vdb";
        VdbGridSpec d{"density", [](int i, int j, int k) {
                          return i == 0 ? 0.1f : float(1 + i + j + k) / 64;
                      }};
        d.half = half;
        VdbGridSpec c = ColorSpec("Cd", [](int i, int j, int) {
            return Rgb3{i == 0 ? 0.1f : float(i) / 64, float(j) / 64, 0.5f};
        });
        c.half = half;
        WriteVdbFromFunctions(path, {16, 16, 16}, Transform(), {d, c});
        return path;
    };
    const std::string halfPath = write("vdb_half", true);
    const std::string floatPath = write("vdb_half_float", false);
    const auto h = VdbMedium::Load(VdbParams(halfPath));
    const auto f = VdbMedium::Load(VdbParams(floatPath));
    for (int i = 1; i < 16; i += 3)
        for (int j = 0; j < 16; j += 5) {
            const Vec3 x(float(i), float(j), 7);
            const RGB expected =
                RGB(float(i) / 64, float(j) / 64, 0.5f) * (float(1 + i + j + 7) / 64);
            EXPECT_EQ(h->At(x).sigma_s, expected) << x;
            EXPECT_EQ(f->At(x).sigma_s, expected) << x;
        }
    // 0.1 is 0.0999755859375 in half: the density (blue: colour 0.5) and the colour
    // (red: their product) were both saved and read as half.
    const float h01 = 0.0999755859375f;
    EXPECT_EQ(h->At(Vec3(0, 0, 0)).sigma_s, RGB(h01 * h01, 0, h01 * 0.5f));
    EXPECT_EQ(f->At(Vec3(0, 0, 0)).sigma_s, RGB(0.1f * 0.1f, 0, 0.1f * 0.5f));
}

//////////////////////////////////////// Backgrounds

TEST(VdbBackground, NonZeroDensityBackgroundIsRefusedWithTheReason) {
    const std::string path = test::TempDir("vdb_bg_density") + "/d.vdb";
    VdbGridSpec d{"density", kOnes};
    d.background = 0.5f;
    WriteVdbFromFunctions(path, {8, 8, 8}, Transform(), {d});
    ExpectVdbLoadError(
        VdbParams(path), "/media/0/grid",
        "grid 'density' has background value 0.5, not 0, so it would fill all "
        "space");
}

// An ambient temperature (a background of 300 K) glows only where there is density.
TEST(VdbBackground, AmbientTemperatureGlowsOnlyInTheDensity) {
    const std::string path = test::TempDir("vdb_bg_temperature") + "/t.vdb";
    VdbGridSpec t{"temperature",
                  [](int i, int, int) { return i < 4 ? 1500.0f : 300.0f; }};
    t.background = 300;
    t.dims = std::array<int, 3>{8, 8, 8};
    VdbGridSpec d{"density", kOnes};
    d.dims = std::array<int, 3>{16, 16, 16};
    WriteVdbFromFunctions(path, {8, 8, 8}, Transform(), {t, d});
    const auto m = VdbMedium::Load(VdbParams(path));
    EXPECT_EQ(m->At(Vec3(2, 2, 2)).Le, BlackbodyRadiance(1500));
    EXPECT_EQ(m->At(Vec3(12, 12, 12)).Le, BlackbodyRadiance(300));  // the background
    EXPECT_EQ(m->At(Vec3(30, 30, 30)).Le, RGB(0));                  // no density there
    EXPECT_EQ(m->At(Vec3(-5, 2, 2)).Le, RGB(0));
}

//////////////////////////////////////// Huge tiles

// A density that is one root tile of 4096^3 voxels (6.9e10) and a leaf of voxels: no
// densification, bounded majorant memory, exact values inside and outside.
TEST(VdbTile, HugeTileDensityLoadsSparse) {
    const std::string path = test::TempDir("vdb_tile") + "/tile.vdb";
    VdbGridSpec d{"density", [](int i, int j, int k) {
                      return i == 0 && j == 0 && k == 0 ? 2.0f : 0.0f;
                  }};
    d.dims = std::array<int, 3>{1, 1, 1};
    d.tiles = {{3, {4096, 0, 0}, 0.5f}};  // voxels [4096, 8191] x [0, 4095]^2
    WriteVdbFromFunctions(path, {1, 1, 1}, Transform::Scale(Vec3(1.0f / 4096)), {d});
    const auto m = VdbMedium::Load(VdbParams(path));
    const float v = 1.0f / 4096;
    EXPECT_EQ(m->Bounds().lo, Vec3(-v, -v, -v));
    EXPECT_EQ(m->Bounds().hi, Vec3(8192 * v, 4096 * v, 4096 * v));
    EXPECT_LE(m->MacroCellCount(), size_t(1) << 18);  // 1 MB, not 64 MB
    EXPECT_EQ(m->At(Vec3(1.5f, 0.5f, 0.5f)).sigma_s, RGB(0.5f));
    EXPECT_EQ(m->At(Vec3(0, 0, 0)).sigma_s, RGB(2));
    EXPECT_EQ(m->At(Vec3(0.5f, 0.5f, 0.5f)).sigma_s, RGB(0));  // between them
    EXPECT_EQ(m->At(Vec3(2.5f, 0.5f, 0.5f)).sigma_s, RGB(0));
    EXPECT_EQ(m->At(Vec3(1.5f, 1.5f, 0.5f)).sigma_s, RGB(0));
    // Trilinear across the tile's edge: half way between voxel 4095 (0) and 4096.
    EXPECT_NEAR(m->At(Vec3(4095.5f * v, 0.5f, 0.5f)).sigma_s.r, 0.25f, 1e-6f);
    // Spans cover the tile with majorants >= sigma_t.
    const Ray ray(Vec3(-1, 0.3f, 0.7f), Vec3(1, 0, 0));
    std::vector<MediumSpan> spans;
    m->AppendSpans(ray, 0, 10, &spans);
    float covered = 0;
    for (const MediumSpan& s : spans) {
        EXPECT_GE(s.majorant, 0.5f);
        for (float t = s.t0; t < s.t1; t += 0.01f)
            EXPECT_LE(m->At(ray(t)).SigmaT().MaxComponent(), s.majorant);
        covered += s.t1 - s.t0;
    }
    EXPECT_GE(covered, 1.0f);  // the tile's length along x
}

// A level-2 tile (128^3 voxels) beside leaves: the tile's interior is exact, its
// majorant is its value, and the macro cells stay the leaves' 8^3.
TEST(VdbTile, LevelTwoTileBesideVoxels) {
    const std::string path = test::TempDir("vdb_tile_level2") + "/tile.vdb";
    VdbGridSpec d{"density", [](int i, int, int) { return i < 4 ? 3.0f : 0.0f; }};
    d.dims = std::array<int, 3>{8, 8, 8};
    d.tiles = {{2, {128, 0, 0}, 0.25f}};  // voxels [128, 255] x [0, 127]^2
    WriteVdbFromFunctions(path, {8, 8, 8}, Transform(), {d});
    const auto m = VdbMedium::Load(VdbParams(path));
    EXPECT_EQ(m->Bounds().lo, Vec3(-1));
    EXPECT_EQ(m->Bounds().hi, Vec3(256, 128, 128));
    EXPECT_EQ(m->MacroCellVoxels(), 8);
    EXPECT_EQ(m->At(Vec3(200.3f, 60.7f, 3.1f)).sigma_s, RGB(0.25f));
    EXPECT_EQ(m->At(Vec3(1.5f, 2, 3)).sigma_s, RGB(3));
    EXPECT_EQ(m->At(Vec3(60, 60, 60)).sigma_s, RGB(0));
    std::vector<MediumSpan> spans;
    m->AppendSpans(Ray(Vec3(-5, 50, 50), Vec3(1, 0, 0)), 0, 400, &spans);
    ASSERT_FALSE(spans.empty());
    // From the macro cell [120, 128) (it reaches voxel 128) to the support's end, 256.
    EXPECT_NEAR(spans.front().t0, 5 + 120, 1e-3);
    EXPECT_NEAR(spans.back().t1, 5 + 256, 1e-3);
    for (const MediumSpan& s : spans) EXPECT_NEAR(s.majorant, 0.25f, 1e-5f);
}

}  // namespace
}  // namespace mlt
