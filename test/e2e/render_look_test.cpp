// mlt-render --look FILE.vdb as a user runs it: every shipped .vdb (and OpenVDB's
// samples beside the tree, when there) renders finite and neither black nor white, the
// printed scene renders the same image again, and bad input is one line.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "mlt/io/png.h"
#include "mlt/media/vdb_generate.h"
#include "support/paths.h"
#include "support/run_tool.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;
using test::Quote;
using test::RunTool;

/// Small and fast: 48 x 32 pixels, 4 samples, a fixed seed.
const std::string kSmall = " --width 48 --height 32 --spp 4 --seed 3 -q";

/// The mean luminance of the PNG preview's display values (exposure 0, clamped to [0,
/// 1]; white = 1) before sRGB encoding.
double DisplayMean(const Image& img) {
    double sum = 0;
    for (const RGB& p : img.pixels) sum += ToneMapPixel(p, PngOptions{}).Luminance();
    return sum / double(img.pixels.size());
}

std::vector<std::string> Assets() {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(test::SourcePath("vdb_assets")))
        if (e.path().extension() == ".vdb") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const char* shared : {"assets/smoke.vdb", "assets/sphere.vdb"})
        if (test::SharedAvailable(shared)) files.push_back(test::SharedPath(shared));
    // A level set of our own, so that the conversion is tested without the samples.
    const std::string sphere = test::TempDir("look_assets") + "/ball.vdb";
    WriteVdbFromFunction(
        sphere, "surface", {24, 24, 24}, Transform::Scale(Vec3(0.1f)),
        [](int i, int j, int k) {
            return 0.1f * (std::hypot(i - 11.5f, j - 11.5f, k - 11.5f) - 8);
        },
        /*asLevelSet=*/true);
    files.push_back(sphere);
    return files;
}

TEST(RenderLook, EveryAssetRendersAndItsSceneRendersTheSame) {
    const std::string dir = test::TempDir("look_every");
    for (const std::string& vdb : Assets()) {
        SCOPED_TRACE(vdb);
        const std::string a = dir + "/a.exr", b = dir + "/b.exr", json = dir + "/s.json";
        const test::ToolResult look =
            RunTool(MLT_RENDER_EXE, dir,
                    "--look " + Quote(vdb) + kSmall + " -o " + Quote(a) + " --png " +
                        Quote(dir + "/a.png") + " --print-scene " + Quote(json));
        ASSERT_EQ(look.exitCode, 0) << look.err;
        EXPECT_EQ(look.out.rfind("look: " + vdb + ": density '", 0), 0u) << look.out;
        EXPECT_EQ(std::count(look.out.begin(), look.out.end(), '\n'), 1) << look.out;
        const Image first = ReadExr(a);
        const ImageStats s = ComputeStats(first);
        EXPECT_EQ(s.nanCount + s.infCount, 0u);
        const double mean = DisplayMean(first);
        std::printf("%s: display mean luminance %.4f\n", vdb.c_str(), mean);
        EXPECT_GT(mean, 0.01);
        EXPECT_LT(mean, 0.99);
        EXPECT_TRUE(fs::exists(dir + "/a.png"));
        // The printed scene, rendered as a scene file, from another folder.
        const test::ToolResult again =
            RunTool(MLT_RENDER_EXE, "/", Quote(json) + " -q -o " + Quote(b));
        ASSERT_EQ(again.exitCode, 0) << again.err;
        EXPECT_TRUE(ReadExr(b).pixels == first.pixels);
    }
}

TEST(RenderLook, LevelSetIsSaidOnceOnStderr) {
    const std::string dir = test::TempDir("look_level_set");
    const std::string vdb = dir + "/ball.vdb";
    WriteVdbFromFunction(
        vdb, "ls", {16, 16, 16}, Transform(),
        [](int i, int j, int k) { return std::hypot(i - 7.5f, j - 7.5f, k - 7.5f) - 5; },
        true);
    const test::ToolResult r =
        RunTool(MLT_RENDER_EXE, dir,
                "--look " + Quote(vdb) + kSmall + " -o " + Quote(dir + "/out.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "mlt-render: note: grid 'ls' of " + vdb +
                         " is a level set: rendered as a fog volume, 1 inside "
                         "(level_set_to_fog)\n");
}

TEST(RenderLook, PrintedSceneHasTheFlagsAndTheTimeLimit) {
    const std::string dir = test::TempDir("look_flags");
    const std::string vdb = test::SourcePath("vdb_assets/box.vdb");
    const std::string json = dir + "/s.json";
    auto text = [&] {
        std::ifstream in(json);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    };
    // A budget flag drops the default time limit.
    ASSERT_EQ(RunTool(MLT_RENDER_EXE, dir,
                      "--look " + Quote(vdb) + kSmall + " --print-scene " + Quote(json) +
                          " -o " + Quote(dir + "/a.exr"))
                  .exitCode,
              0);
    EXPECT_EQ(text().find("time_limit"), std::string::npos) << text();
    EXPECT_NE(text().find("\"spp\": 4"), std::string::npos) << text();
    EXPECT_NE(text().find("\"width\": 48"), std::string::npos) << text();
    // Without one the scene keeps its time limit (here replaced by --set, which is no
    // budget flag: the scene stops on it).
    const test::ToolResult r =
        RunTool(MLT_RENDER_EXE, dir,
                "--look " + Quote(vdb) + " --width 24 --height 16 -q --set " +
                    "/render/time_limit=0.3 --print-scene " + Quote(json) + " -o " +
                    Quote(dir + "/b.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(text().find("\"time_limit\": 0.3"), std::string::npos) << text();
    EXPECT_NE(text().find("\"spp\": 65536"), std::string::npos) << text();
    EXPECT_EQ(ReadExr(dir + "/b.exr").metadata["mlt/stopped_by"], "time limit");
}

/// One line on stderr naming the problem, exit code 1, and no output file.
void ExpectRefused(const std::string& args, const std::string& message) {
    const std::string dir = test::TempDir("look_refused");
    const test::ToolResult r = RunTool(MLT_RENDER_EXE, dir,
                                       args + kSmall + " -o " + Quote(dir + "/out.exr") +
                                           " --png " + Quote(dir + "/out.png"));
    EXPECT_EQ(r.exitCode, 1) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("mlt-render: ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out.exr"));
    EXPECT_FALSE(fs::exists(dir + "/out.png"));
}

TEST(RenderLook, BadInputIsOneLine) {
    const std::string dir = test::TempDir("look_bad");
    const std::string junk = dir + "/notes.vdb";
    std::ofstream(junk) << "these are notes, not a volume\n";
    ExpectRefused("--look " + Quote(junk), junk + ": ");
    ExpectRefused("--look " + Quote(dir + "/missing.vdb"),
                  dir + "/missing.vdb: no such file");
    const std::string vec3 = dir + "/vel.vdb";
    VdbGridSpec vel{"vel", [](int, int, int) { return 1.0f; }};
    vel.asVec3 = true;
    WriteVdbFromFunctions(vec3, {4, 4, 4}, Transform(), {vel});
    ExpectRefused("--look " + Quote(vec3), "no float grid to render");
}

TEST(RenderLook, WithASceneFileIsAUsageError) {
    const std::string box = Quote(test::SourcePath("vdb_assets/box.vdb"));
    ExpectRefused("--look " + box + " " + Quote(test::SourcePath("scenes/cornell.json")),
                  "--look: give a scene file or --look FILE.vdb, not both");
    ExpectRefused(
        Quote(test::SourcePath("scenes/cornell.json")) + " --print-scene x.json",
        "--print-scene: ");
    ExpectRefused("--look " + box + " --frames 1-2", "--frames: ");
}

}  // namespace
}  // namespace mlt
