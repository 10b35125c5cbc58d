// The repository is self-contained: a fresh clone of the committed HEAD, in a temp
// folder with no `shared` folder beside it (so any ../shared path does not exist),
// renders every shipped scene (tiny, one sample) with the built mlt-render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "support/paths.h"
#include "support/run_tool.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;
using test::Quote;

bool IsGitWorkTree(const std::string& dir) {
    const std::string cmd =
        "git -C " + Quote(dir) + " rev-parse --is-inside-work-tree >/dev/null 2>&1";
    return std::system(cmd.c_str()) == 0;
}

std::vector<std::string> SceneFiles(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".json")
            names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

/// Renders `scene` of the clone at 16 x 16, one sample, into `dir`/<name>.exr.
void ExpectRendersFinite(const std::string& clone, const std::string& scene,
                         const std::string& dir) {
    const std::string out = dir + "/" + fs::path(scene).stem().string() + ".exr";
    const test::ToolResult r =
        test::RunTool(MLT_RENDER_EXE, dir,
                      Quote(clone + "/scenes/" + scene) +
                          " --width 16 --height 16 --spp 1 --mutations-per-pixel 1"
                          " --bootstrap-samples 200 --time-limit 2 -q -o " +
                          Quote(out));
    ASSERT_EQ(r.exitCode, 0) << scene << ": " << r.err;
    const ImageStats s = ComputeStats(ReadExr(out));
    EXPECT_EQ(s.nanCount + s.infCount, 0u) << scene;
    EXPECT_GT(s.mean.Luminance(), 0.0f) << scene;
}

TEST(FreshClone, RendersEveryShippedSceneWithoutShared) {
    const std::string source = MLT_SOURCE_DIR;
    if (!IsGitWorkTree(source))
        GTEST_SKIP() << "skipped: " << source << " is not a git work tree, so there is "
                     << "no committed HEAD to clone";
    const std::string dir = test::TempDir("fresh-clone");
    const std::string clone = dir + "/repo";
    const test::ToolResult c =
        test::RunTool("git", dir, "clone --quiet " + Quote(source) + " " + Quote(clone));
    ASSERT_EQ(c.exitCode, 0) << c.err;
    ASSERT_FALSE(fs::exists(dir + "/shared")) << "the clone must have no ../shared";
    const std::vector<std::string> scenes = SceneFiles(clone + "/scenes");
    ASSERT_FALSE(scenes.empty());
    for (const std::string& scene : scenes) ExpectRendersFinite(clone, scene, dir);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace mlt
