// --integrator auto and --target-error as a user meets them (mlt-render): the pilots
// and the choice are printed and recorded, the image is finite, the stats line says
// why the render stopped.
#include <gtest/gtest.h>

#include <string>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

std::string Render() { return std::string(MLT_RENDER_EXE) + " "; }

TEST(RenderAuto, PilotsEachIntegratorThenRendersWithTheChoice) {
    const std::string dir = test::TempDir("auto");
    auto r = test::RunCommand(Render() + test::SourcePath("scenes/fog-room.json") +
                              " --width 32 --height 24 --max-depth 4 --integrator auto "
                              "--time-limit 4 -o " +
                              dir + "/a.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    Image img = ReadExr(dir + "/a.exr");
    const std::string choice = img.metadata["auto/choice"];
    EXPECT_TRUE(choice == "pt" || choice == "bdpt" || choice == "mlt") << choice;
    for (const char* name : {"pt", "bdpt", "mlt"}) {
        EXPECT_NE(img.metadata["auto/pilot/" + std::string(name)].find("rel_rmse"),
                  std::string::npos)
            << name;
        EXPECT_NE(r.output.find("auto: pilot " + std::string(name)), std::string::npos);
    }
    EXPECT_NE(r.output.find("auto: chose " + choice), std::string::npos) << r.output;
    EXPECT_EQ(img.metadata["mlt/integrator"], "auto");
    const ImageStats s = ComputeStats(img);
    EXPECT_EQ(s.nanCount + s.infCount, 0u);
    EXPECT_GT(s.mean.Luminance(), 0.0f);
    EXPECT_TRUE(img.HasVariance());
    EXPECT_LT(std::stod(img.metadata["mlt/render_time_s"]), 6.0);
}

TEST(RenderAuto, TargetErrorIsReportedInTheStatsLineAndMetadata) {
    const std::string dir = test::TempDir("target");
    // The scene's spp (16) is a cap: the target of 0.001 is out of its reach.
    auto r = test::RunCommand(Render() + test::SourcePath("scenes/cornell.json") +
                              " --width 32 --height 32 --target-error 0.001 -o " + dir +
                              "/t.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("stopped by the spp cap before the target error"),
              std::string::npos)
        << r.output;
    Image img = ReadExr(dir + "/t.exr");
    EXPECT_EQ(img.metadata["mlt/stopped_by"], "done");
    EXPECT_FALSE(img.metadata["error/reliable"].empty());
    EXPECT_FALSE(img.metadata["error/target"].empty());
    // With the cap raised, the target 0.2 is reached.
    r = test::RunCommand(Render() + test::SourcePath("scenes/cornell.json") +
                         " --width 32 --height 32 --spp 100000 --target-error 0.2 -o " +
                         dir + "/u.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("target error reached"), std::string::npos) << r.output;
    img = ReadExr(dir + "/u.exr");
    EXPECT_EQ(img.metadata["mlt/stopped_by"], "target error");
    EXPECT_LE(std::stod(img.metadata["error/rel_rmse"]), 0.2);
}

}  // namespace
}  // namespace mlt
