// mlt-render's outputs (apps/render/outputs.h): never a device, never an input of the
// render, never the other output; on a read-only or a full file system the render fails
// with one line and leaves what was there (no partial file, no temporary file).
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;

std::string Render() { return std::string(MLT_RENDER_EXE) + " "; }
std::string Small() { return " -q --width 16 --height 16 --spp 1 "; }

std::string Bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void ExpectRefused(const std::string& args, const std::string& flag,
                   const std::string& why) {
    auto r = test::RunCommand(Render() + args + Small());
    EXPECT_EQ(r.exitCode, 1) << args << ": " << r.output;
    EXPECT_NE(r.output.find(flag + ": "), std::string::npos) << args << ": " << r.output;
    EXPECT_NE(r.output.find(why), std::string::npos) << args << ": " << r.output;
}

TEST(RenderOutputs, DeviceIsRefusedAndKept) {
    ExpectRefused(test::SourcePath("scenes/cornell.json") + " -o /dev/null", "--output",
                  "not a regular file");
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
    ExpectRefused(
        test::SourcePath("scenes/cornell.json") + " -o /tmp/x.exr --png /dev/zero",
        "--png", "not a regular file");
}

TEST(RenderOutputs, InputsAreNeverOverwritten) {
    std::string dir = test::TempDir("outputs-inputs");
    fs::copy(test::SourcePath("scenes/cloud-box.json"), dir + "/scene.json");
    fs::copy(test::SourcePath("vdb_assets/cloud.vdb"), dir + "/cloud.vdb");
    std::string scene = dir + "/scene.json";
    const std::string set = " --set /media/0/file=" + dir + "/cloud.vdb";
    const std::string sceneBytes = Bytes(scene), vdbBytes = Bytes(dir + "/cloud.vdb");
    ExpectRefused(scene + set + " -o " + scene, "--output", "is an input of the render");
    ExpectRefused(scene + set + " -o " + dir + "/../" +
                      fs::path(dir).filename().string() + "/cloud.vdb",
                  "--output", "is an input of the render");
    ExpectRefused(scene + set + " -o " + dir + "/a.exr --png " + scene, "--png",
                  "is an input of the render");
    ExpectRefused(scene + set + " -o " + dir + "/a.exr --png " + dir + "/./a.exr",
                  "--png", "is also --output");
    EXPECT_EQ(Bytes(scene), sceneBytes);
    EXPECT_EQ(Bytes(dir + "/cloud.vdb"), vdbBytes);
    EXPECT_FALSE(fs::exists(dir + "/a.exr"));
}

/// A tmpfs mounted for the test (the tests run as root in CI), unmounted at the end.
struct TmpFs {
    std::string dir;
    bool mounted = false;
    TmpFs(const std::string& name, const char* options) {
        dir = test::TempDir(name);
        mounted = mount("tmpfs", dir.c_str(), "tmpfs", 0, options) == 0;
    }
    ~TmpFs() {
        if (mounted) umount(dir.c_str());
    }
};

TEST(RenderOutputs, ReadOnlyFileSystemFailsBeforeRendering) {
    TmpFs fs_("outputs-ro", "size=1m");
    if (!fs_.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
    std::ofstream(fs_.dir + "/old.exr") << "kept";
    ASSERT_EQ(mount("tmpfs", fs_.dir.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=1m"),
              0);
    ExpectRefused(test::SourcePath("scenes/cornell.json") + " -o " + fs_.dir + "/old.exr",
                  "--output", "is not writable");
    EXPECT_EQ(Bytes(fs_.dir + "/old.exr"), "kept");
}

TEST(RenderOutputs, FullFileSystemLeavesTheOldFileAndNoTemp) {
    TmpFs fs_("outputs-full", "size=64k");
    if (!fs_.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
    std::ofstream(fs_.dir + "/old.exr") << "kept";
    // 256 x 256 float RGB does not fit in 64 kB.
    auto r = test::RunCommand(Render() + test::SourcePath("scenes/cornell.json") +
                              " -q --width 256 --height 256 --spp 1 -o " + fs_.dir +
                              "/old.exr");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("old.exr"), std::string::npos) << r.output;
    std::string out = r.output;
    while (!out.empty() && out.back() == '\n') out.pop_back();
    EXPECT_EQ(out.find('\n'), std::string::npos) << r.output;
    EXPECT_EQ(Bytes(fs_.dir + "/old.exr"), "kept");
    int files = 0;
    for (const auto& e : fs::directory_iterator(fs_.dir))
        files += bool(e.is_regular_file());
    EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace mlt
