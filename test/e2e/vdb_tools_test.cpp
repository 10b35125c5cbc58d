// mlt-vdbgen and mlt-vdbinfo as a user runs them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "mlt/media/vdb_generate.h"
#include "support/paths.h"
#include "support/run_tool.h"

#if defined(MLT_VDBGEN_EXE) && defined(MLT_VDBINFO_EXE)

namespace mlt {
namespace {

using test::Quote;
using test::RunTool;
using RunResult = test::ToolResult;

std::string Value(const std::string& text, const std::string& key) {
    return test::ReportValue(text, key);
}

TEST(VdbTools, GeneratedFileIsDescribed) {
    const std::string dir = test::TempDir("vdb_tools_gen");
    for (const char* kind : {"cloud", "plume", "smoke", "box", "slab"}) {
        const std::string file = dir + "/" + kind + ".vdb";
        const RunResult gen =
            RunTool(MLT_VDBGEN_EXE, dir,
                    std::string(kind) + " --resolution 24 -o " + Quote(file));
        ASSERT_EQ(gen.exitCode, 0) << gen.err;
        EXPECT_EQ(gen.err, "");
        const RunResult info = RunTool(MLT_VDBINFO_EXE, dir, Quote(file));
        ASSERT_EQ(info.exitCode, 0) << info.err;
        EXPECT_EQ(Value(info.out, "name"), "density") << info.out;
        EXPECT_EQ(Value(info.out, "class"), "fog volume") << info.out;
        EXPECT_EQ(Value(info.out, "value_type"), "float") << info.out;
        EXPECT_GT(std::stoll(Value(info.out, "active_voxels")), 0) << info.out;
        EXPECT_NE(Value(info.out, "world_bbox"), "<missing>") << info.out;
        EXPECT_EQ(Value(info.out, "role"), "density") << info.out;
    }
}

TEST(VdbTools, ColourAndVelocityRolesArePrinted) {
    const std::string dir = test::TempDir("vdb_tools_roles");
    const std::string file = dir + "/roles.vdb";
    VdbGridSpec cd{"Cd", nullptr}, vel{"vel", nullptr};
    cd.vec3Value = [](int, int, int) { return std::array<float, 3>{1, 0.5f, 0.25f}; };
    vel.vec3Value = [](int, int, int) { return std::array<float, 3>{0, 1, 0}; };
    vel.half = true;
    WriteVdbFromFunctions(file, {8, 8, 8}, Transform(),
                          {{"density", [](int, int, int) { return 1.0f; }}, cd, vel});
    const RunResult info = RunTool(MLT_VDBINFO_EXE, dir, Quote(file));
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("name: Cd\nclass: unknown\nvalue_type: vec3s\n"),
              std::string::npos)
        << info.out;
    EXPECT_NE(info.out.find("role: color\n"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("name: vel\n"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("role: velocity (not used)\n"), std::string::npos)
        << info.out;
}

TEST(VdbTools, BoxHasEveryVoxelAtOne) {
    const std::string dir = test::TempDir("vdb_tools_box");
    const std::string file = dir + "/box.vdb";
    ASSERT_EQ(
        RunTool(MLT_VDBGEN_EXE, dir, "box --resolution 16 -o " + Quote(file)).exitCode,
        0);
    const RunResult info = RunTool(MLT_VDBINFO_EXE, dir, Quote(file));
    EXPECT_EQ(Value(info.out, "active_voxels"), "4096") << info.out;
    EXPECT_EQ(Value(info.out, "value_range"), "1 1") << info.out;
    EXPECT_EQ(Value(info.out, "voxel_size"), "0.0625 0.0625 0.0625") << info.out;
}

TEST(VdbTools, InfoOnMissingFileIsOneLine) {
    const std::string dir = test::TempDir("vdb_tools_missing");
    const std::string file = dir + "/nothing here.vdb";
    const RunResult r = RunTool(MLT_VDBINFO_EXE, dir, Quote(file));
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "mlt-vdbinfo: " + file + ": no such file\n");
}

TEST(VdbTools, InfoOnJunkIsOneLine) {
    const std::string dir = test::TempDir("vdb_tools_junk");
    const std::string file = dir + "/junk.vdb";
    std::ofstream(file) << "junk";
    const RunResult r = RunTool(MLT_VDBINFO_EXE, dir, Quote(file));
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(r.err.rfind("mlt-vdbinfo: " + file + ": ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// Issue 11, class 6: a file without grids, or cut after its header, printed nothing
// and exited 0.
TEST(VdbTools, InfoOnFileWithoutGridsOrCutShortFails) {
    const std::string dir = test::TempDir("vdb_tools_no_grids");
    const std::string file = dir + "/none.vdb";
    WriteVdbFromFunctions(file, {1, 1, 1}, Transform(), {});
    const RunResult r = RunTool(MLT_VDBINFO_EXE, dir, Quote(file));
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "mlt-vdbinfo: " + file + ": the file has no grids\n");
    std::string bytes;
    {
        std::ifstream in(file, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes.substr(0, 57);
    const RunResult cut = RunTool(MLT_VDBINFO_EXE, dir, Quote(file));
    EXPECT_EQ(cut.exitCode, 1);
    EXPECT_EQ(cut.out, "");
    EXPECT_NE(cut.err.find(": damaged: file metadata at byte 57"), std::string::npos)
        << cut.err;
}

TEST(VdbTools, GenRejectsUnknownKindAndDocumentsAll) {
    const std::string dir = test::TempDir("vdb_tools_usage");
    const RunResult bad = RunTool(MLT_VDBGEN_EXE, dir, "fog -o " + Quote(dir + "/x.vdb"));
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_EQ(bad.err.rfind("mlt-vdbgen: ", 0), 0u) << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.vdb"));
    const RunResult help = RunTool(MLT_VDBGEN_EXE, dir, "--help");
    EXPECT_EQ(help.exitCode, 0);
    for (const char* word :
         {"cloud", "plume", "smoke", "box", "slab", "--resolution", "-o"})
        EXPECT_NE(help.out.find(word), std::string::npos) << word << "\n" << help.out;
}

}  // namespace
}  // namespace mlt

#endif
