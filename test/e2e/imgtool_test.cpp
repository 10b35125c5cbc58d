#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mlt/io/exr.h"
#include "mlt/io/png.h"
#include "support/paths.h"
#include "support/run_tool.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;

using test::Quote;
using RunResult = test::ToolResult;

RunResult RunImgtool(const std::string& dir, const std::string& args) {
    return test::RunTool(MLT_IMGTOOL_EXE, dir, args);
}

std::string Value(const std::string& text, const std::string& key) {
    return test::ReportValue(text, key);
}

Image TestImage() {
    Image img(4, 2);
    img.pixels.assign(img.pixels.size(), RGB(0.5f, 0.25f, 2.0f));
    img.pixels[0] = RGB(1.5f, 0.25f, 0.0f);
    img.pixels[7] = RGB(std::numeric_limits<float>::quiet_NaN(), 0, 0);
    img.metadata["spp"] = "16";
    return img;
}

TEST(Imgtool, StatsPrintsKeyValueLines) {
    const std::string dir = test::TempDir("imgtool_stats");
    WriteExr(dir + "/a.exr", TestImage());
    const RunResult r = RunImgtool(dir, "stats " + Quote(dir + "/a.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(Value(r.out, "size"), "4 2") << r.out;
    EXPECT_EQ(Value(r.out, "pixels"), "8") << r.out;
    // Seven finite pixels: r = (1.5 + 6 * 0.5) / 7, b = 12 / 7.
    std::istringstream mean(Value(r.out, "mean"));
    float mr = 0, mg = 0, mb = 0;
    mean >> mr >> mg >> mb;
    EXPECT_FLOAT_EQ(mr, 4.5f / 7) << r.out;
    EXPECT_FLOAT_EQ(mg, 0.25f) << r.out;
    EXPECT_FLOAT_EQ(mb, 12.0f / 7) << r.out;
    EXPECT_EQ(Value(r.out, "min"), "0.5 0.25 0") << r.out;
    EXPECT_EQ(Value(r.out, "max"), "1.5 0.25 2") << r.out;
    EXPECT_EQ(Value(r.out, "nan_pixels"), "1") << r.out;
    EXPECT_EQ(Value(r.out, "inf_pixels"), "0") << r.out;
    EXPECT_EQ(Value(r.out, "finite_pixels"), "7") << r.out;
}

TEST(Imgtool, DiffOfIdenticalImagesIsZero) {
    const std::string dir = test::TempDir("imgtool_diff_same");
    Image img = TestImage();
    img.pixels[7] = RGB(1.0f);
    WriteExr(dir + "/a.exr", img);
    WriteExr(dir + "/b.exr", img);
    const RunResult r =
        RunImgtool(dir, "diff " + Quote(dir + "/a.exr") + " " + Quote(dir + "/b.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(Value(r.out, "rmse"), "0") << r.out;
    EXPECT_EQ(Value(r.out, "rel_mse"), "0") << r.out;
    EXPECT_EQ(Value(r.out, "mean_diff"), "0") << r.out;
}

TEST(Imgtool, DiffOfKnownImages) {
    const std::string dir = test::TempDir("imgtool_diff_known");
    Image a(1, 1), b(1, 1);
    a.pixels[0] = RGB(2, 2, 1);
    b.pixels[0] = RGB(1, 2, 3);
    WriteExr(dir + "/a.exr", a);
    WriteExr(dir + "/b.exr", b);
    const RunResult r =
        RunImgtool(dir, "diff " + Quote(dir + "/a.exr") + " " + Quote(dir + "/b.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NEAR(std::stod(Value(r.out, "rmse")), std::sqrt(5.0 / 3.0), 1e-12) << r.out;
    EXPECT_NEAR(std::stod(Value(r.out, "rel_mse")), (1 / 1.01 + 4 / 9.01) / 3, 1e-12);
    EXPECT_NEAR(std::stod(Value(r.out, "mean_diff")), -1.0 / 3.0, 1e-12) << r.out;
    EXPECT_NEAR(std::stod(Value(r.out, "rel_rmse")), std::sqrt(5.0 / 3.0) / 2, 1e-12);
}

/// An 8 x 8 image of value `v` with variance 0.16 per pixel and channel.
Image WithVariance(float v) {
    Image img(8, 8);
    img.pixels.assign(img.pixels.size(), RGB(v));
    img.variance.assign(img.pixels.size(), RGB(0.16f));
    return img;
}

TEST(Imgtool, CheckAgreesWithinNoiseAndFailsBeyondIt) {
    const std::string dir = test::TempDir("imgtool_check");
    WriteExr(dir + "/ref.exr", WithVariance(1.0f));
    WriteExr(dir + "/near.exr", WithVariance(1.05f));  // z = 0.05 / sqrt(2 * 0.16 / 16)
    WriteExr(dir + "/far.exr", WithVariance(2.0f));    // z = 7.1, critical 3.93
    const std::string ref = " " + Quote(dir + "/ref.exr");
    RunResult r =
        RunImgtool(dir, "check " + Quote(dir + "/near.exr") + ref + " --block 4");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(Value(r.out, "verdict"), "agree") << r.out;
    EXPECT_EQ(Value(r.out, "comparisons"), "12") << r.out;
    r = RunImgtool(dir, "check " + Quote(dir + "/far.exr") + ref +
                            " --block 4 --heatmap " + Quote(dir + "/z.png"));
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(Value(r.out, "verdict"), "differ") << r.out;
    EXPECT_EQ(Value(r.out, "failed"), "12") << r.out;
    EXPECT_NE(r.out.find("tile: x 0 y 0 channel R z "), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir + "/z.png"));
}

/// pt renders fog-room at 64 x 48, 256 samples per pixel, max_depth 6, to `out`.
void RenderFogRoom(const std::string& out, int seed, const std::string& extra = "") {
    const RunResult r = test::RunTool(
        MLT_RENDER_EXE, test::TempDir("imgtool_check_render"),
        Quote(test::SourcePath("scenes/fog-room.json")) +
            " --integrator pt --width 64 --height 48 --spp 256 --max-depth 6 --seed " +
            std::to_string(seed) + " -q " + extra + " -o " + Quote(out));
    ASSERT_EQ(r.exitCode, 0) << r.err;
}

// mlt-imgtool check on real renders (issue 12): two renders of fog-room with different
// seeds agree; with its one light 2% brighter (so the whole image, lit by it alone) the
// render differs. One 64 x 48 tile (--block 64: the image mean) and alpha 1e-6, the
// case's false-alarm rate within 2e-6. Power: the image mean's relative standard error
// is about 0.066 / sqrt(3072) = 0.0012 a render, so 2% is z = 10.5 (measured: 10.2 to
// 11) against the critical 5.1; a miss has probability below 1e-7.
TEST(Imgtool, CheckOfRendersAgreesAndFindsALightTwoPercentBrighter) {
    const std::string dir = test::TempDir("imgtool_check_renders");
    RenderFogRoom(dir + "/a.exr", int(test::Seed(31) % 100000));
    RenderFogRoom(dir + "/b.exr", int(test::Seed(32) % 100000));
    RenderFogRoom(dir + "/bright.exr", int(test::Seed(33) % 100000),
                  "--set /shapes/35/emission=12.24");  // the light, 12 in the file
    const std::string options = " --block 64 --alpha 1e-6";
    RunResult r = RunImgtool(
        dir, "check " + Quote(dir + "/a.exr") + " " + Quote(dir + "/b.exr") + options);
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_EQ(Value(r.out, "verdict"), "agree") << r.out;
    r = RunImgtool(dir, "check " + Quote(dir + "/bright.exr") + " " +
                            Quote(dir + "/a.exr") + options);
    EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
    EXPECT_EQ(Value(r.out, "verdict"), "differ") << r.out;
    std::printf("%s", r.out.c_str());
}

TEST(Imgtool, CheckNeedsVarianceLayers) {
    const std::string dir = test::TempDir("imgtool_check_novar");
    WriteExr(dir + "/ref.exr", WithVariance(1.0f));
    WriteExr(dir + "/plain.exr", Image(8, 8));
    const RunResult r = RunImgtool(
        dir, "check " + Quote(dir + "/plain.exr") + " " + Quote(dir + "/ref.exr"));
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("mlt-imgtool: " + dir +
                              "/plain.exr: the test image has no "
                              "variance layer",
                          0),
              0u)
        << r.err;
}

TEST(Imgtool, DiffOfDifferentSizesFails) {
    const std::string dir = test::TempDir("imgtool_diff_sizes");
    WriteExr(dir + "/a.exr", Image(2, 2));
    WriteExr(dir + "/b.exr", Image(2, 3));
    const RunResult r =
        RunImgtool(dir, "diff " + Quote(dir + "/a.exr") + " " + Quote(dir + "/b.exr"));
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("mlt-imgtool: " + dir + "/a.exr: ", 0), 0u) << r.err;
}

TEST(Imgtool, ConvertMakesPng) {
    const std::string dir = test::TempDir("imgtool_convert");
    Image img(2, 1);
    img.pixels = {RGB(0.5f), RGB(0.25f)};
    WriteExr(dir + "/a.exr", img);
    RunResult r =
        RunImgtool(dir, "convert " + Quote(dir + "/a.exr") + " " + Quote(dir + "/a.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    Image png = ReadPng(dir + "/a.png");
    ASSERT_EQ(png.width, 2);
    EXPECT_EQ(LinearToSrgb8(png.pixels[0].g), 188);

    r = RunImgtool(dir, "convert " + Quote(dir + "/a.exr") + " " + Quote(dir + "/b.png") +
                            " --exposure 1");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    png = ReadPng(dir + "/b.png");
    EXPECT_EQ(LinearToSrgb8(png.pixels[0].r), 255);
    EXPECT_EQ(LinearToSrgb8(png.pixels[1].r), 188);
}

TEST(Imgtool, MissingInputFailsWithOneLineNamingTheFile) {
    const std::string dir = test::TempDir("imgtool_missing");
    const std::string missing = dir + "/missing.exr";
    for (const std::string& args :
         {"stats " + Quote(missing), "diff " + Quote(missing) + " " + Quote(missing),
          "convert " + Quote(missing) + " " + Quote(dir + "/out.png")}) {
        const RunResult r = RunImgtool(dir, args);
        EXPECT_EQ(r.exitCode, 1) << args;
        EXPECT_EQ(r.out, "") << args;
        EXPECT_EQ(r.err.rfind("mlt-imgtool: " + missing + ": ", 0), 0u) << r.err;
        ASSERT_FALSE(r.err.empty());
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Imgtool, UsageErrorsAndHelp) {
    const std::string dir = test::TempDir("imgtool_usage");
    RunResult r = RunImgtool(dir, "--help");
    EXPECT_EQ(r.exitCode, 0);
    for (const char* word : {"stats", "diff", "convert"})
        EXPECT_NE(r.out.find(word), std::string::npos) << r.out;
    r = RunImgtool(dir, "convert --help");
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.out.find("--exposure"), std::string::npos) << r.out;
    r = RunImgtool(dir, "");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(r.err.rfind("mlt-imgtool: ", 0), 0u) << r.err;
    r = RunImgtool(dir, "frobnicate x");
    EXPECT_EQ(r.exitCode, 1);
    r = RunImgtool(dir, "stats " + Quote(dir + "/a.tiff"));
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("a.tiff"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace mlt
