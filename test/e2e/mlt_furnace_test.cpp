// The furnace scenes with mlt: inside a closed emitting sphere of Lambert albedo a and
// emission Le every pixel sees Le / (1 - a); in a closed box of black walls emitting Le
// filled with a non-absorbing medium (homogeneous, or a VDB grid) every pixel sees Le.
// The image mean of mlt is b plus the directly seen walls, so these check the
// bootstrap's b through long paths in media (within 1%); the 16 x 16 block means check
// that the chains spread it evenly: within 5% (about four times their spread over seeds
// at 1024 mutations per pixel: pixels scatter by 20%, neighbours are correlated), 8% in
// the VDB box at 512, whose long paths leave the chains noisier.
#include <gtest/gtest.h>

#include <sstream>

#include "mlt/core/transform.h"
#include "mlt/media/vdb_generate.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

std::string Render(int mpp = 1024) {
    std::string r = R"("integrator": "mlt", "mutations_per_pixel": {MPP},
    "bootstrap_samples": 65536, "chains": 16, "max_depth": 200, "seed": 7)";
    return test::Fill(r, "MPP", std::to_string(mpp));
}

void CheckUniform(const Image& img, double expected, const std::string& what,
                  double blockTolerance = 0.05) {
    test::PixelMean m = test::MeanOverPixels(img);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected) << what;
    for (int by = 0; by < img.height; by += 16)
        for (int bx = 0; bx < img.width; bx += 16) {
            double sum = 0;
            int n = 0;
            for (int y = by; y < std::min(img.height, by + 16); ++y)
                for (int x = bx; x < std::min(img.width, bx + 16); ++x, ++n)
                    sum += img.at(x, y).Luminance();
            EXPECT_NEAR(sum / n, expected, blockTolerance * expected)
                << what << " block " << bx << "," << by;
        }
}

std::string SphereFurnace(float albedo, float emission) {
    std::ostringstream s;
    s << R"({
      "camera": { "eye": [0.1, -0.2, 0.3], "look_at": [1, 0.5, 0], "up": [0, 1, 0], "fov": 60 },
      "film": { "width": 32, "height": 32 },
      "render": { )" << Render() << R"( },
      "materials": { "wall": { "type": "lambert", "albedo": )" << albedo << R"( } },
      "shapes": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "flip_normals": true,
                    "material": "wall", "emission": )" << emission << R"( } ]
    })";
    return s.str();
}

void CheckSphere(float albedo, float emission) {
    RenderResult r = test::RenderSceneJson(SphereFurnace(albedo, emission));
    EXPECT_EQ(r.stats.badSamples, 0u);
    CheckUniform(r.image, emission / (1 - albedo), "albedo " + std::to_string(albedo));
}

TEST(MltFurnace, AlbedoHalf) { CheckSphere(0.5f, 1.0f); }
TEST(MltFurnace, AlbedoPoint8) { CheckSphere(0.8f, 0.5f); }
TEST(MltFurnace, BlackWalls) { CheckSphere(0.0f, 2.0f); }

std::string BoxFurnace(const std::string& medium, int mpp = 1024) {
    return std::string(R"({
      "camera": { "eye": [0.1, 0.2, -0.1], "look_at": [1, 0.3, 0.5], "up": [0, 1, 0], "fov": 70 },
      "film": { "width": 32, "height": 32 },
      "render": { )") + Render(mpp) + R"( },
      "materials": { "black": { "type": "lambert", "albedo": 0 } },
      "shapes": [ { "type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "flip_normals": true,
                    "material": "black", "emission": 0.75 } ],
      "media": [ )" + medium + R"( ]
    })";
}

TEST(MltFurnace, ThinHomogeneousMedium) {
    RenderResult r = test::RenderSceneJson(BoxFurnace(
        R"({ "type": "homogeneous", "sigma_s": 0.5, "phase": { "type": "hg", "g": 0.6 } })"));
    EXPECT_EQ(r.stats.badSamples, 0u);
    CheckUniform(r.image, 0.75, "homogeneous");
}

TEST(MltFurnace, VdbGrid) {
    std::string dir = test::TempDir("mlt-vdb-furnace");
    Transform toWorld = Transform::Translate(Vec3(-0.9f)) * Transform::Scale(Vec3(1.8f / 16));
    WriteVdbFromFunction(dir + "/noise.vdb", "density", {17, 17, 17}, toWorld,
                         [](int i, int j, int k) {
                             return float(((i * 7 + j * 13 + k * 5) % 11) + 1) / 11.0f;
                         });
    RenderResult r = test::RenderSceneJson(
        BoxFurnace(R"({ "type": "vdb", "file": ")" + dir +
                   R"(/noise.vdb", "density_scale": 3, "albedo": 1 })", 512));
    EXPECT_EQ(r.stats.badSamples, 0u);
    // Paths of tens of scattering events: block means scatter by about 2% over seeds
    // (0.732 to 0.778 over three seeds at 1024 mutations per pixel, no pattern).
    CheckUniform(r.image, 0.75, "vdb", 0.08);
}

}  // namespace
}  // namespace mlt
