// Every shipped scene renders with mlt (small, few mutations): finite pixels, and no
// NaN or Inf contribution rejected by the chains (EXR metadata mlt/rejected_nan_inf).
#include <gtest/gtest.h>

#include <filesystem>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

class MltShippedScene : public testing::TestWithParam<std::string> {};

TEST_P(MltShippedScene, RendersWithoutNanOrInf) {
    const std::string name = GetParam();
    std::string dir = test::TempDir("mlt-scene-" + name);
    test::CommandResult r = test::RunCommand(
        std::string(MLT_RENDER_EXE) + " " + test::SourcePath("scenes/" + name + ".json") +
        " --integrator mlt --width 40 --height 30 --mutations-per-pixel 16"
        " --bootstrap-samples 2400 -q -o " +
        dir + "/out.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    Image img = ReadExr(dir + "/out.exr");
    ImageStats s = ComputeStats(img);
    EXPECT_EQ(s.nanCount + s.infCount, 0u) << name;
    EXPECT_EQ(img.metadata["mlt/rejected_nan_inf"], "0") << name;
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

INSTANTIATE_TEST_SUITE_P(Scenes, MltShippedScene, testing::ValuesIn(SceneNames()),
                         [](const testing::TestParamInfo<std::string>& info) {
                             std::string n = info.param;
                             for (char& c : n)
                                 if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

}  // namespace
}  // namespace mlt
