// mlt-render with the Metropolis flags: --mutations-per-pixel, --bootstrap-samples,
// --chains, --mutation-weights, --dmin, --dmax reach the render, the statistics are
// printed and stored in the EXR metadata, bad values name their flag; a time limit
// stops the chains and still writes a correctly scaled image.
#include <gtest/gtest.h>

#include <filesystem>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

std::string Render() { return std::string(MLT_RENDER_EXE) + " "; }
std::string FogRoom() { return test::SourcePath("scenes/fog-room.json"); }

TEST(MltCli, FlagsReachTheRenderAndStatisticsTheMetadata) {
    std::string dir = test::TempDir("mlt-cli");
    auto r =
        test::RunCommand(Render() + FogRoom() +
                         " --integrator mlt --width 32 --height 24 --max-depth 4"
                         " --mutations-per-pixel 16 --bootstrap-samples 4000 --chains 12"
                         " --mutation-weights 2,1,1,0.5 --dmin 0.5 --dmax 8 -o " +
                         dir + "/m.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("mlt: b = "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("acceptance bidirectional"), std::string::npos) << r.output;
    Image img = ReadExr(dir + "/m.exr");
    EXPECT_EQ(img.metadata["mlt/integrator"], "mlt");
    EXPECT_EQ(img.metadata["mlt/chains"], "12");
    EXPECT_EQ(img.metadata["mlt/bootstrap_samples"],
              "4608");  // whole rounds of 768 pixels
    EXPECT_EQ(img.metadata["mlt/mutations"], std::to_string(16 * 32 * 24));
    EXPECT_EQ(img.metadata["mlt/mutation_weights"], "2,1,1,0.5");
    EXPECT_EQ(img.metadata["mlt/rejected_nan_inf"], "0");
    for (const char* k :
         {"mlt/b", "mlt/mutations_per_second", "mlt/acceptance/bidirectional",
          "mlt/acceptance/sensor", "mlt/acceptance/light", "mlt/acceptance/propagation"})
        EXPECT_TRUE(img.metadata.count(k)) << k;
    EXPECT_GT(std::stod(img.metadata["mlt/b"]), 0);
    ImageStats s = ComputeStats(img);
    EXPECT_EQ(s.nanCount + s.infCount, 0u);
}

TEST(MltCli, TimeLimitStopsTheChains) {
    std::string dir = test::TempDir("mlt-cli-time");
    auto r = test::RunCommand(
        Render() + FogRoom() +
        " --integrator mlt --width 48 --height 32 --bootstrap-samples 4000"
        " --mutations-per-pixel 100000 --time-limit 1 -q -o " +
        dir + "/t.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    Image img = ReadExr(dir + "/t.exr");
    EXPECT_EQ(img.metadata["mlt/interrupted"], "true");
    EXPECT_LT(std::stod(img.metadata["mlt/render_time_s"]), 4.0);
    EXPECT_LT(std::stod(img.metadata["mlt/mutations"]), 1e5 * 48 * 32);
    // The phases before the chains end by a third of the limit: chains always run.
    EXPECT_GT(std::stod(img.metadata["mlt/mutations"]), 0.0);
    EXPECT_GT(ComputeStats(img).mean.Luminance(), 0.0f);
}

TEST(MltCli, BadValuesNameTheirFlag) {
    std::string dir = test::TempDir("mlt-cli-bad");
    const std::string base =
        Render() + FogRoom() + " --integrator mlt -o " + dir + "/x.exr ";
    for (const char* flags : {"--mutation-weights 1,2,3", "--mutation-weights 0,0,0,0",
                              "--mutation-weights 0,1,1,1", "--mutation-weights 1,-1,1,1",
                              "--mutations-per-pixel 0", "--bootstrap-samples 0",
                              "--chains -1", "--dmin 0", "--dmin 4 --dmax 2"}) {
        auto r = test::RunCommand(base + flags);
        EXPECT_EQ(r.exitCode, 1) << flags << ": " << r.output;
        std::string flag = std::string(flags).substr(0, std::string(flags).find(' '));
        if (std::string(flags) == "--dmin 4 --dmax 2") flag = "--dmax";
        EXPECT_NE(r.output.find(flag), std::string::npos) << flags << ": " << r.output;
        EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr"));
    }
}

}  // namespace
}  // namespace mlt
