// Frame sequences and batches of mlt-render (issue: batch rendering): a scene whose
// .vdb path holds {frame:04}, rendered with --frames; a missing frame fails alone; a
// rerun renders only what is missing or stale; several scenes in one call.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mlt/io/exr.h"
#include "mlt/scene/scene_parser.h"
#include "support/paths.h"
#include "support/render.h"
#include "support/run_tool.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;
using test::Quote;

#ifdef MLT_VDBGEN_EXE

/// Frame f's smoke.<f>.vdb in `dir`.
void MakeFrame(const std::string& dir, int f) {
    char file[32];
    std::snprintf(file, sizeof file, "smoke.%04d.vdb", f);
    auto r = test::RunTool(MLT_VDBGEN_EXE, dir,
                           "smoke --resolution 16 -o " + Quote(dir + "/" + file));
    EXPECT_EQ(r.exitCode, 0) << r.err;
}

/// A new folder with seq.json (a smoke column from smoke.{frame:04}.vdb) and the
/// frames' .vdb files `frames`.
std::string SequenceDir(const std::string& name, std::initializer_list<int> frames) {
    const std::string dir = test::TempDir(name);
    for (int f : frames) MakeFrame(dir, f);
    std::ofstream(dir + "/seq.json") << R"({
  "camera": { "eye": [0, 1, 4], "look_at": [0, 1, 0], "fov": 40 },
  "film": { "width": 16, "height": 12 },
  "render": { "integrator": "pt", "spp": 1, "max_depth": 3, "frames": "1-3" },
  "lights": [ { "type": "point", "position": [0, 3, 2], "intensity": [20, 20, 20] } ],
  "media": [ { "type": "vdb", "file": "smoke.{frame:04}.vdb", "density_scale": 4 } ]
})";
    return dir;
}

test::CommandResult RenderIn(const std::string& dir, const std::string& args) {
    return test::RunCommand("cd " + Quote(dir) + " && " + MLT_RENDER_EXE + " -q " + args);
}

TEST(RenderFrames, AMissingFrameFailsAloneAndARerunRendersOnlyIt) {
    const std::string dir = SequenceDir("frames-missing", {1, 3});
    test::CommandResult r = RenderIn(dir, "seq.json");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("seq.json: /media/0/file: cannot open VDB file"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("batch: 2 done, 0 skipped, 1 failed"), std::string::npos)
        << r.output;
    EXPECT_TRUE(fs::exists(dir + "/seq.0001.exr"));
    EXPECT_FALSE(fs::exists(dir + "/seq.0002.exr"));
    const Image first = ReadExr(dir + "/seq.0003.exr");
    EXPECT_EQ(first.metadata.at("mlt/frame"), "3");

    MakeFrame(dir, 2);  // the missing frame appears
    r = RenderIn(dir, "seq.json");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("batch: 1 done, 2 skipped, 0 failed"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("seq.json frame 2: done"), std::string::npos) << r.output;
    // Other settings are another render: every frame again; so is --force.
    r = RenderIn(dir, "seq.json --spp 2");
    EXPECT_NE(r.output.find("batch: 3 done, 0 skipped"), std::string::npos) << r.output;
    r = RenderIn(dir, "seq.json --spp 2 --force --frames 2-3");
    EXPECT_NE(r.output.find("batch: 2 done, 0 skipped"), std::string::npos) << r.output;
}

TEST(RenderFrames, OutputNamesTakeThePlaceholder) {
    const std::string dir = SequenceDir("frames-names", {1, 2, 3});
    test::CommandResult r = RenderIn(dir, "seq.json --frames 1-3:2 -o out_{frame}.exr");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir + "/out_1.exr"));
    EXPECT_TRUE(fs::exists(dir + "/out_3.exr"));
    EXPECT_FALSE(fs::exists(dir + "/out_2.exr"));
    r = RenderIn(dir, "seq.json -o one.exr");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.output.find("--output: 'one.exr' names one file for several frames"),
              std::string::npos)
        << r.output;
    r = RenderIn(dir, "seq.json --set /render/frames=null");
    EXPECT_EQ(r.exitCode, 1);
}

TEST(RenderFrames, PlaceholderWithoutFramesAndBadRangesAreErrors) {
    const std::string dir = SequenceDir("frames-errors", {1});
    std::ofstream(dir + "/still.json") << R"({
  "film": { "width": 8, "height": 8 },
  "media": [ { "type": "vdb", "file": "smoke.{frame:04}.vdb" } ]
})";
    test::CommandResult r = RenderIn(dir, "still.json");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.output.find("still.json: /media/0/file: holds a frame placeholder"),
              std::string::npos)
        << r.output;
    for (const char* bad : {"3-1", "1-4:0", "x", "-2"}) {
        r = RenderIn(dir, std::string("seq.json --frames ") + Quote(bad));
        EXPECT_EQ(r.exitCode, 1) << bad;
        EXPECT_EQ(r.output.rfind("mlt-render: --frames: ", 0), 0u) << bad << r.output;
    }
}

TEST(RenderFrames, SeveralScenesInOneCall) {
    const std::string dir = SequenceDir("frames-scenes", {1, 2, 3});
    fs::copy_file(test::SourcePath("scenes/cornell.json"), dir + "/box.json");
    test::CommandResult r =
        RenderIn(dir, "seq.json box.json --width 8 --height 8 --spp 1");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("batch: 4 done"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir + "/box.exr"));
    EXPECT_TRUE(fs::exists(dir + "/seq.0002.exr"));
    r = RenderIn(dir, "seq.json box.json -o a.exr");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.output.find("--output: names one file, but several scenes"),
              std::string::npos)
        << r.output;
}

/// A sequence with surfaces, the .vdb changing per frame: frames after the first share
/// the first one's ray caster, and every frame equals the same frame rendered alone.
/// With the mesh's file changing per frame, nothing is shared but its first frame,
/// whose shapes are those of fixed.json, rendered just before in the same call.
TEST(RenderFrames, FramesWithTheSameSurfacesShareTheirRayCaster) {
    const std::string dir = SequenceDir("frames-surfaces", {1, 2, 3});
    for (int f = 1; f <= 3; ++f)
        std::ofstream(dir + "/tri." + std::to_string(f) + ".obj")
            << "v -2 0 -2\nv 2 0 -2\nv 0 " << f << " -1\nf 1 2 3\n";
    auto scene = [&](const std::string& name, const std::string& mesh) {
        std::ofstream(dir + "/" + name) << R"({
  "camera": { "eye": [0, 1, 4], "look_at": [0, 1, 0], "fov": 40 },
  "film": { "width": 16, "height": 12 },
  "render": { "integrator": "pt", "spp": 2, "max_depth": 3, "frames": "1-3" },
  "materials": { "grey": { "type": "lambert", "albedo": [0.5, 0.5, 0.5] } },
  "shapes": [ { "type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0],
                "size": [6, 6], "material": "grey" },
              { "type": "obj", "file": ")" + mesh +
                                               R"(", "material": "grey" } ],
  "lights": [ { "type": "point", "position": [0, 3, 2], "intensity": [20, 20, 20] } ],
  "media": [ { "type": "vdb", "file": "smoke.{frame:04}.vdb", "density_scale": 4 } ]
})";
    };
    scene("fixed.json", "tri.1.obj");
    scene("moving.json", "tri.{frame}.obj");
    test::CommandResult r = RenderIn(dir, "fixed.json moving.json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    for (int f = 1; f <= 3; ++f) {
        const std::string n = "000" + std::to_string(f);
        const Image fixed = ReadExr(dir + "/fixed." + n + ".exr");
        EXPECT_EQ(fixed.metadata.at("mlt/surfaces_reused"), f > 1 ? "true" : "false");
        EXPECT_EQ(
            ReadExr(dir + "/moving." + n + ".exr").metadata.at("mlt/surfaces_reused"),
            f == 1 ? "true" : "false");
        r = RenderIn(dir, "fixed.json --frames " + std::to_string(f) + "-" +
                              std::to_string(f) + " -o alone.{frame}.exr");
        ASSERT_EQ(r.exitCode, 0) << r.output;
        const Image alone = ReadExr(dir + "/alone." + std::to_string(f) + ".exr");
        EXPECT_EQ(alone.metadata.at("mlt/surfaces_reused"), "false");
        EXPECT_EQ(alone.pixels, fixed.pixels) << "frame " << f;
    }
}

#endif  // MLT_VDBGEN_EXE

TEST(FramePlaceholders, SubstituteAndRefuseMalformed) {
    EXPECT_EQ(SubstituteFrame("a{frame}b", 7), "a7b");
    EXPECT_EQ(SubstituteFrame("x.{frame:04}.vdb", 12), "x.0012.vdb");
    EXPECT_EQ(SubstituteFrame("{frame:02}-{frame}", 123), "123-123");
    EXPECT_EQ(SubstituteFrame("none", 1), "none");
    for (const char* bad : {"{frame", "{frame:4}", "{frame:0}", "{frame:04", "{frames}"})
        EXPECT_FALSE(SubstituteFrame(bad, 1)) << bad;
    EXPECT_EQ(FrameNumbers({2, 9, 3}), (std::vector<int>{2, 5, 8}));
}

}  // namespace
}  // namespace mlt
