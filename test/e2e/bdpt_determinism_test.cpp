// bdpt images are the same bit for bit whatever the thread count, light-tracing splats
// included (they are added to the film in tile order), in a vacuum and in media.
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

std::string SmallScene(const std::string& file, const std::string& size, int spp) {
    std::ifstream f(test::SourcePath("scenes/" + file));
    std::stringstream s;
    s << f.rdbuf();
    std::string json = s.str();
    size_t film = json.find("\"film\"");
    size_t end = json.find('}', film);
    EXPECT_NE(film, std::string::npos);
    json.replace(film, end - film + 1, "\"film\": { " + size + " }");
    size_t at = json.find("\"spp\": ");
    size_t comma = json.find(',', at);
    json.replace(at, comma - at, "\"spp\": " + std::to_string(spp));
    size_t integrator = json.find("\"integrator\": ");
    size_t q = json.find('"', json.find('"', integrator + 14) + 1);
    json.replace(integrator, q - integrator + 1, "\"integrator\": \"bdpt\"");
    return json;
}

void ExpectSameImage(const std::string& json) {
    RenderResult one = test::RenderSceneJson(json, 1, test::SourcePath("scenes"));
    RenderResult two = test::RenderSceneJson(json, 2, test::SourcePath("scenes"));
    ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
    EXPECT_EQ(0, std::memcmp(one.image.pixels.data(), two.image.pixels.data(),
                             one.image.pixels.size() * sizeof(RGB)));
    ImageStats s = ComputeStats(one.image);
    EXPECT_EQ(s.nanCount + s.infCount, 0u);
    EXPECT_GT(s.mean.Luminance(), 0.0f);
}

TEST(BdptDeterminism, CornellSameImageWithOneAndTwoThreads) {
    ExpectSameImage(SmallScene("cornell.json", "\"width\": 48, \"height\": 40", 4));
}

TEST(BdptDeterminism, SpotFogSameImageWithOneAndTwoThreads) {
    ExpectSameImage(SmallScene("spot-fog.json", "\"width\": 44, \"height\": 36", 2));
}

TEST(BdptDeterminism, VolumeCausticSameImageWithOneAndTwoThreads) {
    ExpectSameImage(
        SmallScene("volume-caustic.json", "\"width\": 40, \"height\": 40", 2));
}

TEST(BdptDeterminism, GlassInFogSameImageWithOneAndTwoThreads) {
    ExpectSameImage(SmallScene("glass-in-fog.json", "\"width\": 40, \"height\": 32", 2));
}

}  // namespace
}  // namespace mlt
