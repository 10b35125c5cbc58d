// mlt-render as a user meets it: time limits, Ctrl-C, bad command-line values.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

std::string Render() { return std::string(MLT_RENDER_EXE) + " "; }
std::string Cornell() { return test::SourcePath("scenes/cornell.json"); }

TEST(RenderApp, TimeLimitStopsAndWritesAValidImage) {
    std::string dir = test::TempDir("time-limit");
    auto r = test::RunCommand(Render() + Cornell() +
                              " --width 64 --height 64 --spp 100000 --time-limit 1 -q -o " +
                              dir + "/t.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    Image img = ReadExr(dir + "/t.exr");
    ImageStats s = ComputeStats(img);
    EXPECT_EQ(s.nanCount + s.infCount, 0u);
    EXPECT_GT(s.mean.Luminance(), 0.0f);
    EXPECT_EQ(img.metadata["mlt/interrupted"], "true");
    EXPECT_LT(std::stod(img.metadata["mlt/render_time_s"]), 5.0);
}

TEST(RenderApp, InterruptWritesTheWorkDone) {
    std::string dir = test::TempDir("sigint");
    std::string out = dir + "/i.exr";
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        execl(MLT_RENDER_EXE, MLT_RENDER_EXE, Cornell().c_str(), "--width", "64", "--height",
              "64", "--spp", "100000", "-q", "-o", out.c_str(), (char*)nullptr);
        _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    Image img = ReadExr(out);
    EXPECT_EQ(img.metadata["mlt/interrupted"], "true");
    EXPECT_GT(ComputeStats(img).mean.Luminance(), 0.0f);
}

TEST(RenderApp, BadCommandLineValueNamesTheFlag) {
    std::string dir = test::TempDir("bad-flag");
    auto r = test::RunCommand(Render() + Cornell() + " --spp -3 -o " + dir + "/x.exr");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.output.find("--spp"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr"));
}

TEST(RenderApp, HelpDocumentsEveryFlag) {
    auto r = test::RunCommand(Render() + "--help");
    EXPECT_EQ(r.exitCode, 0);
    for (const char* flag : {"--output", "--png", "--integrator", "--spp", "--time-limit",
                             "--threads", "--seed", "--width", "--height", "--quiet"})
        EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
}

}  // namespace
}  // namespace mlt
