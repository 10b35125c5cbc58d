// The Cornell-like room of scenes/cornell.json, small: finite everywhere, lit, and the
// same image bit for bit whatever the thread count.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

std::string ReadFile(const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

std::string SmallCornell() {
    std::string json = ReadFile(test::SourcePath("scenes/cornell.json"));
    auto replace = [&](const std::string& from, const std::string& to) {
        size_t at = json.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) json.replace(at, from.size(), to);
    };
    replace("\"width\": 320, \"height\": 320", "\"width\": 48, \"height\": 40");
    replace("\"spp\": 64", "\"spp\": 4");
    return json;
}

TEST(Cornell, RendersFiniteAndLit) {
    RenderResult r = test::RenderSceneJson(SmallCornell(), 0, test::SourcePath("scenes"));
    ImageStats s = ComputeStats(r.image);
    EXPECT_EQ(s.nanCount, 0u);
    EXPECT_EQ(s.infCount, 0u);
    EXPECT_EQ(r.stats.badSamples, 0u);
    EXPECT_GT(s.mean.Luminance(), 0.05f) << s.mean;
    EXPECT_GT(s.mean.r, s.mean.b);  // the red wall bleeds more than any blue
}

TEST(Cornell, SameSeedSameImageWithOneAndTwoThreads) {
    std::string json = SmallCornell();
    RenderResult one = test::RenderSceneJson(json, 1, test::SourcePath("scenes"));
    RenderResult two = test::RenderSceneJson(json, 2, test::SourcePath("scenes"));
    ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
    EXPECT_EQ(0, std::memcmp(one.image.pixels.data(), two.image.pixels.data(),
                             one.image.pixels.size() * sizeof(RGB)));
}

TEST(Cornell, AppWritesBitIdenticalExrWithOneAndTwoThreads) {
    std::string dir = test::TempDir("cornell-threads");
    std::string base = std::string(MLT_RENDER_EXE) + " " +
                       test::SourcePath("scenes/cornell.json") +
                       " --width 40 --height 32 --spp 2 -q";
    ASSERT_EQ(test::RunCommand(base + " --threads 1 -o " + dir + "/a.exr").exitCode, 0);
    ASSERT_EQ(test::RunCommand(base + " --threads 2 -o " + dir + "/b.exr --png " + dir +
                               "/b.png")
                  .exitCode,
              0);
    Image a = ReadExr(dir + "/a.exr"), b = ReadExr(dir + "/b.exr");
    ASSERT_EQ(a.width, 40);
    ASSERT_EQ(a.height, 32);
    EXPECT_EQ(
        0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(RGB)));
    EXPECT_EQ(a.metadata["mlt/integrator"], "pt");
    EXPECT_EQ(a.metadata["mlt/seed"], "1");
    EXPECT_EQ(a.metadata["mlt/threads"], "1");
    EXPECT_EQ(b.metadata["mlt/threads"], "2");
    EXPECT_FALSE(a.metadata["mlt/render_time_s"].empty());
    EXPECT_FALSE(a.metadata["mlt/version"].empty());
    EXPECT_NE(a.metadata["mlt/scene"].find("cornell.json"), std::string::npos);
    std::ifstream png(dir + "/b.png");
    EXPECT_TRUE(png.good());
}

}  // namespace
}  // namespace mlt
