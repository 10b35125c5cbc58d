#include "support/furnace_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "mlt/core/transform.h"
#include "mlt/media/vdb_generate.h"
#include "support/mlt_scenes.h"

namespace mlt::test {

std::string SlabScene(const SlabSetup& s) {
    const char* kTemplate = R"({
  "camera": { "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 8 },
  "film": { "width": {SIZE}, "height": {SIZE} },
  "render": { "integrator": "{INTEGRATOR}", "spp": {SPP}, "seed": {SEED}{EXTRA} },
  "materials": { "black": { "type": "lambert", "albedo": 0 } },
  "shapes": [ { "type": "quad", "center": [0, 0, -1], "normal": [0, 0, 1], "size": [20, 20],
                "material": "black"{EMISSION} } ],
  "media": [ { "type": "homogeneous", "sigma_a": {SIGMA}, "emission": {LE},
               "bounds": { "min": [-5, -5, 1], "max": [5, 5, 2] } } ]
})";
    std::string json = Fill(kTemplate, "SIZE", std::to_string(s.size));
    json = Fill(json, "INTEGRATOR", s.integrator);
    json = Fill(json, "SPP", std::to_string(s.spp));
    json = Fill(json, "EXTRA", s.renderExtra);
    json = Fill(json, "SEED", std::to_string(Seed(s.seed)));
    json = Fill(json, "EMISSION",
                s.behind > 0 ? ", \"emission\": " + std::to_string(s.behind) : "");
    json = Fill(json, "SIGMA", std::to_string(s.sigmaA));
    return Fill(json, "LE", std::to_string(s.Le));
}

std::string BoxFurnaceScene(const std::string& integrator, int size, int spp,
                            const std::string& medium, const std::string& method,
                            uint64_t seed) {
    const char* kTemplate = R"({
  "camera": { "eye": [0.1, 0.2, -0.1], "look_at": [1, 0.3, 0.5], "up": [0, 1, 0], "fov": 70 },
  "film": { "width": {SIZE}, "height": {SIZE} },
  "render": { "integrator": "{INTEGRATOR}", "spp": {SPP}, "max_depth": 1000000, "seed": {SEED},
              "marcher": { "method": "{METHOD}", "step": 0.5 } },
  "materials": { "black": { "type": "lambert", "albedo": 0 } },
  "shapes": [ { "type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "flip_normals": true,
                "material": "black", "emission": 0.75 } ],
  "media": [ {MEDIUM} ]
})";
    std::string json = Fill(kTemplate, "INTEGRATOR", integrator);
    json = Fill(json, "SIZE", std::to_string(size));
    json = Fill(json, "SPP", std::to_string(spp));
    json = Fill(json, "METHOD", method);
    json = Fill(json, "SEED", std::to_string(Seed(seed)));
    return Fill(json, "MEDIUM", medium);
}

std::string SphereFurnaceScene(float albedo, float emission, int size,
                               const std::string& render) {
    std::ostringstream s;
    s << R"({
      "camera": { "eye": [0.1, -0.2, 0.3], "look_at": [1, 0.5, 0], "up": [0, 1, 0], "fov": 60 },
      "film": { "width": )"
      << size << R"(, "height": )" << size << R"( },
      "render": { )"
      << render << R"( },
      "materials": { "wall": { "type": "lambert", "albedo": )"
      << albedo << R"( } },
      "shapes": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "flip_normals": true,
                    "material": "wall", "emission": )"
      << emission << R"( } ]
    })";
    return s.str();
}

std::string NoiseVdbMedium(const std::string& dir, double densityScale) {
    Transform toWorld =
        Transform::Translate(Vec3(-0.9f)) * Transform::Scale(Vec3(1.8f / 16));
    WriteVdbFromFunction(dir + "/noise.vdb", "density", {17, 17, 17}, toWorld,
                         [](int i, int j, int k) {
                             return float(((i * 7 + j * 13 + k * 5) % 11) + 1) / 11.0f;
                         });
    std::ostringstream s;
    s << R"({ "type": "vdb", "file": ")" << dir << R"(/noise.vdb", "density_scale": )"
      << densityScale << R"(, "albedo": 1 })";
    return s.str();
}

SampleMean PixelSample(const Image& img, int channel) {
    std::vector<double> v;
    v.reserve(img.pixels.size());
    for (const RGB& p : img.pixels) v.push_back(channel < 0 ? p.Luminance() : p[channel]);
    return MeanOf(v);
}

void ExpectClosedForm(Family& family, const SampleMean& m, double expected,
                      double tolerance, const std::string& label, double slack) {
    std::string what = label;  // on one line
    for (char& c : what)
        if (c == '\n') c = ' ';
    slack += 1e-6 * std::abs(expected);
    const double excess = std::max(0.0, std::abs(m.mean - expected) - slack);
    const TStat s{m.stdErr > 0 ? excess / m.stdErr : (excess > 0 ? HUGE_VAL : 0.0),
                  double(std::max(1, m.n - 1))};
    EXPECT_TRUE(family.Check(s)) << what << ": " << m.mean << " +- " << m.stdErr
                                 << " (n = " << m.n << "), expected " << expected
                                 << ", slack " << slack << "; " << family.Describe(s);
    const double resolution = family.Critical(s.dof) * m.stdErr + slack;
    EXPECT_LE(resolution, tolerance * std::abs(expected))
        << what << ": the budget does not resolve " << tolerance << " relative";
    std::printf(
        "[closed form] %s: %.5f +- %.5f (n %d), expected %.5f, resolves %.2g rel.\n",
        what.c_str(), m.mean, m.stdErr, m.n, expected, resolution / std::abs(expected));
}

}  // namespace mlt::test
