// Every shipped scene renders (small, few samples) with no NaN, Inf or bad sample, with
// each integrator, and with `auto` under a target error and a time limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

struct SceneCase {
    std::string name, integrator;
};

void PrintTo(const SceneCase& c, std::ostream* os) {
    *os << c.integrator << " " << c.name;
}

class ShippedScene : public testing::TestWithParam<SceneCase> {};

TEST_P(ShippedScene, RendersFinite) {
    const std::string name = GetParam().name, integrator = GetParam().integrator;
    std::string dir = test::TempDir("scene-" + name + "-" + integrator);
    std::string budget =
        integrator == "mlt" ? " --mutations-per-pixel 2 --bootstrap-samples 2000"
        : integrator == "auto"
            ? " --target-error 0.2 --time-limit 1.5 --bootstrap-samples 2000"
            : " --spp 2";
    test::CommandResult r = test::RunCommand(
        std::string(MLT_RENDER_EXE) + " " + test::SourcePath("scenes/" + name + ".json") +
        " --integrator " + integrator + " --width 48 --height 40" + budget + " -q -o " +
        dir + "/out.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    Image img = ReadExr(dir + "/out.exr");
    ImageStats s = ComputeStats(img);
    EXPECT_EQ(s.nanCount + s.infCount, 0u) << name;
    EXPECT_EQ(img.metadata["mlt/bad_samples"], "0") << name;
    EXPECT_GT(s.mean.Luminance(), 0.0f) << name;
}

std::vector<SceneCase> SceneCases() {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(test::SourcePath("scenes")))
        if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    std::vector<SceneCase> cases;
    for (const char* integrator : {"pt", "bdpt", "mlt", "auto"})
        for (const std::string& n : names) cases.push_back({n, integrator});
    return cases;
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene, testing::ValuesIn(SceneCases()),
                         [](const testing::TestParamInfo<SceneCase>& info) {
                             std::string n =
                                 info.param.integrator + "_" + info.param.name;
                             for (char& c : n)
                                 if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

}  // namespace
}  // namespace mlt
