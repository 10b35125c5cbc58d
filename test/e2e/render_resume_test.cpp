// Resume (issue 13, docs/farm.md): a pt, bdpt or mlt render stopped by Ctrl-C (at a
// moment drawn at random in the render loop) or by its time limit writes its image and a
// checkpoint beside it; `--resume` continues it, and the finished image equals the
// uninterrupted render's bit for bit (pixels and variance layer), whatever the thread
// counts of the runs. A checkpoint of another render is refused with one line and
// nothing is overwritten; a finished render removes its checkpoint.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "mlt/io/exr.h"
#include "support/paths.h"
#include "support/process.h"
#include "support/render.h"
#include "support/run_tool.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;
using test::Quote;

/// fog-room at 64 x 48, 48 samples a pixel (mlt: 256 mutations a pixel after a
/// bootstrap of 6912 samples), with `integrator`.
std::vector<std::string> Args(const std::string& integrator) {
    return {"mlt-render",
            test::SourcePath("scenes/fog-room.json"),
            "--width",
            "64",
            "--height",
            "48",
            "--spp",
            "48",
            "--mutations-per-pixel",
            "256",
            "--bootstrap-samples",
            "6912",
            "--integrator",
            integrator};
}

test::CommandResult RunRender(const std::vector<std::string>& args,
                              const std::string& extra) {
    std::string cmd = MLT_RENDER_EXE;
    for (size_t i = 1; i < args.size(); ++i) cmd += " " + Quote(args[i]);
    return test::RunCommand(cmd + " " + extra + " 2>&1");
}

void ExpectEqualImages(const std::string& a, const std::string& b,
                       const std::string& what) {
    const Image x = ReadExr(a), y = ReadExr(b);
    EXPECT_TRUE(x.pixels == y.pixels) << what;
    EXPECT_TRUE(x.variance == y.variance) << what;
    EXPECT_EQ(x.metadata.at("mlt/interrupted"), "false") << what;
}

TEST(RenderResume, AfterATimeLimitEqualsTheUninterruptedRender) {
    for (const char* integrator : {"pt", "bdpt", "mlt"}) {
        const std::string dir = test::TempDir(std::string("resume-limit-") + integrator);
        std::vector<std::string> args = Args(integrator);
        if (std::string(integrator) == "mlt") args[9] = "1024";
        // The uninterrupted render, timed: the limits below are fractions of it, so that
        // they stop the render on any machine (a sanitizer build is 10 times slower).
        // mlt's first run usually ends its direct image at its share of the limit
        // (mlt.h: MltStartup): its checkpoint then says to run the phases before the
        // chains in full, which the second run does before its chains are stopped.
        const auto start = std::chrono::steady_clock::now();
        ASSERT_EQ(RunRender(args, "-q -o " + Quote(dir + "/one.exr")).exitCode, 0);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                .count();
        const std::string limit = std::to_string(std::max(0.05, 0.3 * seconds));
        const std::string out = dir + "/out.exr";
        // Stopped twice (on 1 and 2 threads), then finished.
        int stops = 0;
        for (const char* threads : {"1", "2"}) {
            const test::CommandResult r =
                RunRender(args, "-q --resume --time-limit " + limit + " --threads " +
                                    threads + " -o " + Quote(out));
            ASSERT_EQ(r.exitCode, 0) << r.output;
            if (ReadExr(out).metadata.at("mlt/interrupted") == "true") {
                ++stops;
                EXPECT_TRUE(fs::exists(out + ".ckpt"))
                    << integrator << ", limit " << limit;
            }
        }
        EXPECT_GE(stops, 1) << integrator << ": the time limit never stopped it";
        const test::CommandResult r = RunRender(args, "-q --resume -o " + Quote(out));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        ExpectEqualImages(out, dir + "/one.exr", integrator);
        EXPECT_FALSE(fs::exists(out + ".ckpt")) << integrator;
    }
}

TEST(RenderResume, AfterCtrlCAtARandomMomentEqualsTheUninterruptedRender) {
    std::mt19937 random(uint32_t(std::random_device{}()));
    for (const char* integrator : {"pt", "bdpt", "mlt"}) {
        const std::string dir = test::TempDir(std::string("resume-sigint-") + integrator);
        std::vector<std::string> args = Args(integrator);
        args[7] = "96";  // long enough to be stopped
        args[9] = "512";
        ASSERT_EQ(RunRender(args, "-q -o " + Quote(dir + "/one.exr")).exitCode, 0);
        const std::string out = dir + "/out.exr";
        std::vector<std::string> spawn = args;
        for (const char* a : {"-o", out.c_str()}) spawn.push_back(a);
        const pid_t pid = test::Spawn(MLT_RENDER_EXE, spawn, dir + "/log");
        // Once the render loop runs (its first progress line), 0 to 300 ms later.
        ASSERT_TRUE(test::WaitFor(pid, [&] {
            return test::RunCommand("grep -q progress: " + Quote(dir + "/log"))
                       .exitCode == 0;
        }));
        const int wait = std::uniform_int_distribution<int>(0, 300)(random);
        std::this_thread::sleep_for(std::chrono::milliseconds(wait));
        kill(pid, SIGINT);
        const int code = test::ExitCode(pid);
        if (code == 130) {
            EXPECT_TRUE(fs::exists(out + ".ckpt"))
                << integrator << " after " << wait << " ms";
            EXPECT_EQ(ReadExr(out).metadata.at("mlt/interrupted"), "true");
        } else {
            EXPECT_EQ(code, 0) << integrator;  // it finished first
        }
        const test::CommandResult r =
            RunRender(args, "-q --resume --threads 1 -o " + Quote(out));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        ExpectEqualImages(
            out, dir + "/one.exr",
            std::string(integrator) + " stopped after " + std::to_string(wait) + " ms");
    }
}

TEST(RenderResume, RefusesTheCheckpointOfAnotherRender) {
    const std::string dir = test::TempDir("resume-foreign");
    const std::vector<std::string> args = Args("bdpt");
    const std::string out = dir + "/out.exr";
    ASSERT_EQ(RunRender(args, "-q --time-limit 0.05 -o " + Quote(out)).exitCode, 0);
    ASSERT_TRUE(fs::exists(out + ".ckpt"));
    const auto before = fs::last_write_time(out);
    const std::uintmax_t size = fs::file_size(out + ".ckpt");
    const test::CommandResult r =
        RunRender(args, "-q --resume --seed 9 -o " + Quote(out));
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(r.output.rfind("mlt-render: " + out +
                                 ".ckpt: render_hash: the checkpoint "
                                 "is of another render",
                             0),
              0u)
        << r.output;
    EXPECT_EQ(fs::last_write_time(out), before);
    EXPECT_EQ(fs::file_size(out + ".ckpt"), size);
    const test::CommandResult m =
        RunRender(args, "-q --resume --max-depth 3 -o " + Quote(out));
    EXPECT_EQ(m.exitCode, 1);
    EXPECT_NE(m.output.find("the checkpoint is of another render"), std::string::npos)
        << m.output;
}

}  // namespace
}  // namespace mlt
