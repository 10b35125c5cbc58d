// Every shipped scene renders (small, few samples) with no NaN, Inf or bad sample.
// smoke.json reads OpenVDB's sample smoke from ../shared/assets; skipped without it.
#include <gtest/gtest.h>

#include <filesystem>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

class ShippedScene : public testing::TestWithParam<std::string> {};

TEST_P(ShippedScene, RendersFinite) {
    const std::string name = GetParam();
    if (name == "smoke" && !test::SharedAvailable("assets/smoke.vdb"))
        GTEST_SKIP() << "skipped: ../shared/assets/smoke.vdb is not there";
    std::string dir = test::TempDir("scene-" + name);
    test::CommandResult r = test::RunCommand(
        std::string(MLT_RENDER_EXE) + " " + test::SourcePath("scenes/" + name + ".json") +
        " --width 48 --height 40 --spp 2 -q -o " + dir + "/out.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    Image img = ReadExr(dir + "/out.exr");
    ImageStats s = ComputeStats(img);
    EXPECT_EQ(s.nanCount + s.infCount, 0u) << name;
    EXPECT_EQ(img.metadata["mlt/bad_samples"], "0") << name;
    EXPECT_GT(s.mean.Luminance(), 0.0f) << name;
}

std::vector<std::string> SceneNames() {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(test::SourcePath("scenes")))
        if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene, testing::ValuesIn(SceneNames()),
                         [](const testing::TestParamInfo<std::string>& info) {
                             std::string n = info.param;
                             for (char& c : n)
                                 if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

}  // namespace
}  // namespace mlt
