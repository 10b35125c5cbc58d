// mlt-render as a user meets it: time limits, Ctrl-C, bad command-line values.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "support/paths.h"
#include "support/process.h"
#include "support/render.h"

namespace mlt {
namespace {

std::string Render() { return std::string(MLT_RENDER_EXE) + " "; }
std::string Cornell() { return test::SourcePath("scenes/cornell.json"); }

TEST(RenderApp, TimeLimitStopsAndWritesAValidImage) {
    std::string dir = test::TempDir("time-limit");
    auto r = test::RunCommand(
        Render() + Cornell() +
        " --width 64 --height 64 --spp 100000 --time-limit 1 -q -o " + dir + "/t.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    Image img = ReadExr(dir + "/t.exr");
    ImageStats s = ComputeStats(img);
    EXPECT_EQ(s.nanCount + s.infCount, 0u);
    EXPECT_GT(s.mean.Luminance(), 0.0f);
    EXPECT_EQ(img.metadata["mlt/interrupted"], "true");
    EXPECT_LT(std::stod(img.metadata["mlt/render_time_s"]), 5.0);
}

// Ctrl-C once the render loop has begun (its first progress line; a fixed delay could
// fall in the scene's loading under a sanitizer on a loaded machine, which writes
// nothing, as RenderInterrupt.WhileLoadingExitsAtOnceWritingNothing checks).
TEST(RenderApp, InterruptWritesTheWorkDone) {
    std::string dir = test::TempDir("sigint");
    std::string out = dir + "/i.exr";
    const pid_t pid = test::Spawn(MLT_RENDER_EXE,
                                  {MLT_RENDER_EXE, Cornell(), "--width", "64", "--height",
                                   "64", "--spp", "100000", "-o", out},
                                  dir + "/log");
    ASSERT_TRUE(test::WaitFor(pid, [&] {
        std::ifstream log(dir + "/log");
        std::string text((std::istreambuf_iterator<char>(log)), {});
        return text.find("progress:") != std::string::npos;
    }));
    kill(pid, SIGINT);
    EXPECT_EQ(test::ExitCode(pid), 130);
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

// Every flag is an override the parser checks by the scene file's rules: a bad value is
// one line naming the flag, exit code 1, no output; so are command-line syntax errors
// (before: CLI11's two lines and exit code 105 or 104).
TEST(RenderApp, FlagErrorsAreOneLineNamingTheFlag) {
    std::string dir = test::TempDir("flag-errors");
    struct Case {
        const char* flags;
        const char* named;
    };
    for (const Case& c :
         {Case{"--seed -1", "--seed"}, Case{"--seed 18446744073709551616", "--seed"},
          Case{"--spp 1e30", "--spp"}, Case{"--spp abc", "--spp"},
          Case{"--width 100000", "--width"}, Case{"--threads -2", "--threads"},
          Case{"--marcher wobbly", "--marcher"}, Case{"--integrator xyz", "--integrator"},
          Case{"--exposure nan", "--exposure"},
          Case{"--no-such-flag 3", "--no-such-flag"},
          Case{"--threads 100000", "--threads"},
          Case{"--integrator mlt --dmax 1e30", "--dmax"},
          Case{"--integrator mlt --dmin 5000", "--dmin"},
          Case{"--integrator mlt --mutations-per-pixel 1e30", "--mutations-per-pixel"},
          Case{"--integrator mlt --bootstrap-samples 2147483647", "--bootstrap-samples"},
          Case{"--max-memory 10", "--max-memory"}, Case{"--spp", "--spp"}}) {
        auto r = test::RunCommand(Render() + Cornell() + " -q -o " + dir + "/x.exr " +
                                  c.flags);
        EXPECT_EQ(r.exitCode, 1) << c.flags << ": " << r.output;
        EXPECT_NE(r.output.find(c.named), std::string::npos)
            << c.flags << ": " << r.output;
        std::string out = r.output;
        while (!out.empty() && out.back() == '\n') out.pop_back();
        EXPECT_EQ(out.find('\n'), std::string::npos) << c.flags << ": " << r.output;
        EXPECT_EQ(out.rfind("mlt-render: ", 0), 0u) << c.flags << ": " << r.output;
        EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr")) << c.flags;
    }
}

// A film too large for the machine is refused from the estimate, before anything is
// allocated (before: 32768^2 tried to allocate 94 GB).
TEST(RenderApp, TooLargeForTheMachineIsRefusedUpFront) {
    std::string dir = test::TempDir("too-large");
    auto r = test::RunCommand(Render() + Cornell() +
                              " -q --width 32768 --height 32768 -o " + dir + "/x.exr");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("the render needs about"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("/film"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr"));
}

// A flag sets its value even where the scene file has no such block (a scene with no
// render or film section at all).
TEST(RenderApp, FlagsCreateMissingBlocks) {
    std::string dir = test::TempDir("flag-blocks");
    std::string scene = dir + "/bare.json";
    {
        std::FILE* f = std::fopen(scene.c_str(), "w");
        ASSERT_TRUE(f);
        std::fputs(R"({"camera": {"eye": [0, 0, 3], "look_at": [0, 0, 0]},
                      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                                  "material": "m", "emission": 1}],
                      "materials": {"m": {"type": "lambert", "albedo": 0.5}}})",
                   f);
        std::fclose(f);
    }
    auto r =
        test::RunCommand(Render() + scene + " -q --marcher delta --step 2 --width 8 " +
                         "--height 8 --spp 1 --seed 3 -o " + dir + "/x.exr");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    mlt::Image img = mlt::ReadExr(dir + "/x.exr");
    EXPECT_EQ(img.width, 8);
    EXPECT_EQ(img.metadata.at("mlt/seed"), "3");
}

// --sampler reaches the integrator and the metadata: sobol by default, independent
// when asked, and their images differ (other random numbers); mlt records none.
TEST(RenderApp, SamplerIsRecordedAndChangesTheNumbers) {
    const std::string dir = test::TempDir("sampler");
    auto render = [&](const std::string& name, const std::string& flags) {
        auto r = test::RunCommand(Render() + Cornell() +
                                  " -q --width 16 --height 16 --spp 16 " + flags +
                                  " -o " + dir + "/" + name + ".exr");
        EXPECT_EQ(r.exitCode, 0) << r.output;
        return ReadExr(dir + "/" + name + ".exr");
    };
    Image sobol = render("sobol", "");
    Image independent = render("independent", "--sampler independent");
    Image bdpt = render("bdpt", "--integrator bdpt --sampler independent");
    EXPECT_EQ(sobol.metadata["mlt/sampler"], "sobol");
    EXPECT_EQ(independent.metadata["mlt/sampler"], "independent");
    EXPECT_EQ(bdpt.metadata["mlt/sampler"], "independent");
    EXPECT_NE(sobol.pixels, independent.pixels);
    Image mlt = render("mlt",
                       "--integrator mlt --mutations-per-pixel 4 "
                       "--bootstrap-samples 1000");
    EXPECT_EQ(mlt.metadata.count("mlt/sampler"), 0u);
}

TEST(RenderApp, HelpDocumentsEveryFlag) {
    auto r = test::RunCommand(Render() + "--help");
    EXPECT_EQ(r.exitCode, 0);
    for (const char* flag :
         {"--output", "--png", "--integrator", "--sampler", "--spp", "--time-limit",
          "--threads", "--seed", "--width", "--height", "--quiet"})
        EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
}

}  // namespace
}  // namespace mlt

namespace mlt {
namespace {

/// A small fog-room render with `flags`; its image, and the stats line in `log`.
Image RenderFogRoom(const std::string& name, const std::string& flags, std::string* log) {
    const std::string dir = test::TempDir(name);
    auto r = test::RunCommand(Render() + test::SourcePath("scenes/fog-room.json") +
                              " --width 32 --height 24 --max-depth 4 " + flags + " -o " +
                              dir + "/f.exr");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    *log = r.output;
    return ReadExr(dir + "/f.exr");
}

// Every render states its error (docs/accuracy.md): the variance layer, the EXR's
// error/rel_rmse and error/rel_mse (EstimateError of the written image), error/method,
// and the stats line; with one sample per pixel there is no estimate and it says so.
TEST(RenderApp, ImageCarriesItsErrorEstimate) {
    struct Case {
        const char* flags;
        const char* method;
    };
    for (const Case& c :
         {Case{"--integrator pt --spp 16", "groups of samples (8)"},
          Case{"--integrator bdpt --spp 4", "groups of samples (4)"},
          Case{"--integrator mlt --mutations-per-pixel 64 --bootstrap-samples 4096",
               "chain replicas (8) + bootstrap + direct"}}) {
        std::string log;
        Image img = RenderFogRoom("error-estimate", c.flags, &log);
        ASSERT_TRUE(img.HasVariance()) << c.flags;
        const std::optional<ErrorEstimate> e = EstimateError(img);
        ASSERT_TRUE(e) << c.flags;
        EXPECT_NEAR(std::stod(img.metadata["error/rel_rmse"]), e->relRmse,
                    1e-5 * e->relRmse)
            << c.flags;
        EXPECT_NEAR(std::stod(img.metadata["error/rel_mse"]), e->relMse, 1e-5 * e->relMse)
            << c.flags;
        EXPECT_EQ(img.metadata["error/method"], c.method) << c.flags;
        EXPECT_NE(log.find("est. rel. RMSE " + img.metadata["error/rel_rmse"]),
                  std::string::npos)
            << log;
    }
    std::string log;
    Image one = RenderFogRoom("error-estimate-1spp", "--integrator pt --spp 1", &log);
    EXPECT_FALSE(one.HasVariance());
    EXPECT_EQ(one.metadata.count("error/rel_rmse"), 0u);
    EXPECT_EQ(one.metadata["error/method"], "none (fewer than 2 samples in a pixel)");
    EXPECT_NE(log.find("no error estimate"), std::string::npos) << log;
}

}  // namespace
}  // namespace mlt
