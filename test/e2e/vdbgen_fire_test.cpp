// mlt-vdbgen fire as a user runs it: four grids of different voxel sizes, and the
// shipped vdb_assets/fire.vdb is what its documented command makes.

#include <gtest/gtest.h>

#include "support/paths.h"
#include "support/run_tool.h"

#if defined(MLT_VDBGEN_EXE) && defined(MLT_VDBINFO_EXE)

namespace mlt {
namespace {

using test::Quote;
using test::RunTool;

/// mlt-vdbinfo's block for grid `name` (from its "name:" line to the next blank line).
std::string Block(const std::string& info, const std::string& name) {
    const size_t start = info.find("name: " + name + "\n");
    if (start == std::string::npos) return "";
    return info.substr(start, info.find("\n\n", start) - start);
}

TEST(VdbgenFire, FourGridsOfThreeVoxelSizes) {
    const std::string dir = test::TempDir("vdbgen_fire");
    const std::string file = dir + "/fire.vdb";
    const test::ToolResult gen =
        RunTool(MLT_VDBGEN_EXE, dir, "fire --resolution 32 -o " + Quote(file));
    ASSERT_EQ(gen.exitCode, 0) << gen.err;
    const test::ToolResult info = RunTool(MLT_VDBINFO_EXE, dir, Quote(file));
    ASSERT_EQ(info.exitCode, 0) << info.err;
    const struct {
        const char *name, *voxel, *role, *type;
    } grids[] = {{"density", "0.0625 0.0625 0.0625", "density", "float"},
                 {"temperature", "0.125 0.125 0.125", "temperature", "float"},
                 {"flame", "0.03125 0.03125 0.03125", "flame", "float"},
                 {"Cd", "0.125 0.125 0.125", "color", "vec3s"}};
    for (const auto& g : grids) {
        const std::string block = Block(info.out, g.name);
        ASSERT_NE(block, "") << g.name << "\n" << info.out;
        EXPECT_EQ(test::ReportValue(block, "voxel_size"), g.voxel) << block;
        EXPECT_EQ(test::ReportValue(block, "role"), g.role) << block;
        EXPECT_EQ(test::ReportValue(block, "value_type"), g.type) << block;
    }
    EXPECT_EQ(
        RunTool(MLT_VDBGEN_EXE, dir, "fire --resolution 4 -o " + Quote(file)).exitCode,
        1);
}

TEST(VdbgenFire, ShippedAssetIsItsDocumentedCommand) {
    const std::string dir = test::TempDir("vdbgen_fire_asset");
    const std::string file = dir + "/fire.vdb";
    ASSERT_EQ(
        RunTool(MLT_VDBGEN_EXE, dir, "fire --resolution 128 -o " + Quote(file)).exitCode,
        0);
    const test::ToolResult made = RunTool(MLT_VDBINFO_EXE, dir, Quote(file));
    const test::ToolResult shipped =
        RunTool(MLT_VDBINFO_EXE, dir, Quote(test::SourcePath("vdb_assets/fire.vdb")));
    ASSERT_EQ(shipped.exitCode, 0) << shipped.err;
    EXPECT_EQ(made.out, shipped.out);  // counts, boxes and value ranges of every grid
}

}  // namespace
}  // namespace mlt

#endif
