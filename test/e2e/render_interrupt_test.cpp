// Signals for the whole run of mlt-render (apps/render/interrupt.h): SIGINT while the
// scene loads, while rendering, while the image is written, and twice; SIGTERM. Each
// case waits for the phase it targets by watching the process (its open files, the
// temporary file of the write), not by sleeping, so it does not depend on the machine's
// speed. Nothing is lost or left: the image of the work done, or the file that was there
// before, and never a temporary file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>
#include <vector>

#include "mlt/io/exr.h"
#include "support/paths.h"
#include "support/process.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;

pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
    return test::Spawn(MLT_RENDER_EXE, args, log);
}
using test::ExitCode;
using test::WaitFor;

/// Whether the process has `file` open (its /proc fd links).
bool HasOpen(pid_t pid, const std::string& file) {
    std::error_code ec;
    const fs::path target = fs::canonical(file, ec);
    for (const auto& e :
         fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
        std::error_code ec2;
        if (fs::read_symlink(e.path(), ec2) == target) return true;
    }
    return false;
}

/// Hidden temporary files (io/atomic_file.h) in `dir`.
int TempFiles(const std::string& dir) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir))
        n += e.path().filename().string().rfind(".out.tmp-", 0) == 0;
    return n;
}

std::string ReadAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

/// An OBJ grid of 2 x n^2 triangles: its parse keeps the file open long enough to be
/// seen, so the signal surely comes while loading.
std::string WriteBigObj(const std::string& dir, int n) {
    std::string path = dir + "/grid.obj";
    std::ofstream out(path);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            out << "v " << i / double(n) << " 0 " << j / double(n) << "\n";
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 1, d = c + 1;
            out << "f " << a << " " << b << " " << d << "\nf " << a << " " << d << " "
                << c << "\n";
        }
    return path;
}

std::string WriteObjScene(const std::string& dir, const std::string& obj) {
    std::string path = dir + "/scene.json";
    std::ofstream(path) << R"({"camera": {"eye": [0.5, 1, 2], "look_at": [0.5, 0, 0.5]},
      "materials": {"m": {"type": "lambert", "albedo": 0.5}},
      "shapes": [{"type": "obj", "file": ")"
                        << obj << R"(", "material": "m", "emission": 1}]})";
    return path;
}

std::vector<std::string> Args(const std::string& scene, const std::string& out,
                              const std::vector<std::string>& extra) {
    std::vector<std::string> a = {MLT_RENDER_EXE, scene, "-q", "-o", out};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

TEST(RenderInterrupt, WhileLoadingExitsAtOnceWritingNothing) {
    std::string dir = test::TempDir("sig-load");
    std::string obj = WriteBigObj(dir, 700);
    std::string out = dir + "/out.exr";
    pid_t pid = Spawn(Args(WriteObjScene(dir, obj), out, {}), dir + "/log");
    ASSERT_TRUE(WaitFor(pid, [&] { return HasOpen(pid, obj); })) << ReadAll(dir + "/log");
    kill(pid, SIGINT);
    EXPECT_EQ(ExitCode(pid), 130);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(TempFiles(dir), 0);
    EXPECT_NE(ReadAll(dir + "/log").find("interrupted while loading"), std::string::npos);
}

/// A render whose EXR (2048 x 2048 floats, 48 MB) takes a while to write.
std::vector<std::string> BigImage(const std::string& out) {
    return Args(
        test::SourcePath("scenes/cornell.json"), out,
        {"--width", "2048", "--height", "2048", "--spp", "1", "--max-depth", "1"});
}

TEST(RenderInterrupt, WhileWritingFinishesTheImage) {
    std::string dir = test::TempDir("sig-write");
    std::string out = dir + "/out.exr";
    pid_t pid = Spawn(BigImage(out), dir + "/log");
    ASSERT_TRUE(WaitFor(pid, [&] { return TempFiles(dir) > 0; }))
        << ReadAll(dir + "/log");
    kill(pid, SIGINT);
    EXPECT_EQ(ExitCode(pid), 130);
    Image img = ReadExr(out);  // complete and readable
    EXPECT_EQ(img.width, 2048);
    EXPECT_EQ(TempFiles(dir), 0);
}

TEST(RenderInterrupt, TwiceWhileWritingKeepsTheOldFileAndLeavesNoTemp) {
    std::string dir = test::TempDir("sig-write-twice");
    std::string out = dir + "/out.exr";
    std::ofstream(out) << "the user's previous image";
    pid_t pid = Spawn(BigImage(out), dir + "/log");
    ASSERT_TRUE(WaitFor(pid, [&] { return TempFiles(dir) > 0; }))
        << ReadAll(dir + "/log");
    kill(pid, SIGINT);
    kill(pid, SIGINT);
    EXPECT_EQ(ExitCode(pid), 130);
    EXPECT_EQ(TempFiles(dir), 0);
    // The second signal came before the rename (or the write finished first, and the
    // new image replaced the old one whole).
    std::string now = ReadAll(out);
    if (now != "the user's previous image") {
        EXPECT_EQ(ReadExr(out).width, 2048);
    }
}

/// A long render without -q: its first progress line says the render loop has begun.
pid_t SpawnLongRender(const std::string& dir, const std::string& out) {
    std::vector<std::string> args = {
        MLT_RENDER_EXE, test::SourcePath("scenes/cornell.json"),
        "-o",           out,
        "--width",      "64",
        "--height",     "64",
        "--spp",        "100000"};
    pid_t pid = Spawn(args, dir + "/log");
    EXPECT_TRUE(WaitFor(pid, [&] {
        return ReadAll(dir + "/log").find("progress:") != std::string::npos;
    })) << ReadAll(dir + "/log");
    return pid;
}

TEST(RenderInterrupt, TwiceWhileRenderingLeavesNoTemp) {
    std::string dir = test::TempDir("sig-render-twice");
    std::string out = dir + "/out.exr";
    pid_t pid = SpawnLongRender(dir, out);
    kill(pid, SIGINT);
    kill(pid, SIGINT);
    EXPECT_EQ(ExitCode(pid), 130);
    EXPECT_EQ(TempFiles(dir), 0);
    if (fs::exists(out)) {
        EXPECT_EQ(ReadExr(out).width, 64);
    }
}

TEST(RenderInterrupt, SigtermStopsTheRenderAndWritesIt) {
    std::string dir = test::TempDir("sig-term");
    std::string out = dir + "/out.exr";
    pid_t pid = SpawnLongRender(dir, out);
    kill(pid, SIGTERM);
    EXPECT_EQ(ExitCode(pid), 143);
    Image img = ReadExr(out);
    EXPECT_EQ(img.metadata["mlt/interrupted"], "true");
    EXPECT_EQ(TempFiles(dir), 0);
}

}  // namespace
}  // namespace mlt
