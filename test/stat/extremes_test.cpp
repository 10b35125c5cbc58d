// The numerical extremes (issue: "numerically sound at the extremes"): densities from
// 1e-8 to 1e8 per unit, albedo exactly 0 and 1, phase asymmetry at +-0.999 and at the
// largest value the parser accepts (+-0.9999), the whole scene at 1e-4 and 1e5 units with
// its optical depths kept, the camera and each light kind inside a homogeneous and a VDB
// medium, medium emission 1e30, area-light radiance 1e30 (the largest the parser takes:
// 1e38 made infinite samples) and 1e-38. pt, bdpt and mlt
// render each at a tiny size: zero NaN/Inf pixels and zero rejected samples (bad
// samples, and mlt's rejected NaN/Inf contributions). Deterministic outcomes, no
// statistical tolerance: a sample is finite or it is not.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <functional>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/scene/scene_parser.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

struct Extreme {
    std::string name;
    double scale = 1;  ///< the scene's size; coefficients scale by 1 / scale
    double sigma = 1;  ///< sigma_t times the scale (optical depth per scene size)
    double albedo = 0.8;
    std::string phase = R"({"type": "hg", "g": 0.3})";
    std::string light = "area";  ///< area, point, spot, sun, environment, all
    double radiance = 4;         ///< of the area light (and the others' strength)
    double emission = 0;         ///< homogeneous medium emission (times 1 / scale)
    bool vdb = false;
};

std::string Num(double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
}

std::string Vec(double x, double y, double z, double s) {
    return "[" + Num(x * s) + ", " + Num(y * s) + ", " + Num(z * s) + "]";
}

std::string Lights(const Extreme& e) {
    const double s = e.scale, I = e.radiance * s * s;
    std::string point = R"({"type": "point", "position": )" + Vec(0.3, 0.6, -0.2, s) +
                        R"(, "intensity": )" + Num(I) + "}";
    std::string spot = R"({"type": "spot", "position": )" + Vec(-0.4, 0.8, 0.1, s) +
                       R"(, "direction": [0.2, -1, 0], "intensity": )" + Num(I) + "}";
    std::string sun = R"({"type": "sun", "direction": [-0.3, -1, -0.2], "irradiance": )" +
                      Num(e.radiance) + R"(, "angular_radius": 2})";
    std::string env =
        R"({"type": "environment", "radiance": )" + Num(e.radiance / 8) + "}";
    if (e.light == "point") return point;
    if (e.light == "spot") return spot;
    if (e.light == "sun") return sun;
    if (e.light == "environment") return env;
    if (e.light == "all") return point + ", " + spot + ", " + sun + ", " + env;
    return "";
}

std::string Medium(const Extreme& e) {
    const double s = e.scale, sigmaT = e.sigma / s;
    if (e.vdb)
        return R"({"type": "vdb", "file": ")" + test::SourcePath("vdb_assets/box.vdb") +
               R"(", "density_scale": )" + Num(sigmaT) + R"(, "albedo": )" +
               Num(e.albedo) + R"(, "phase": )" + e.phase +
               R"(, "transform": {"scale": )" + Num(4 * s) + "}}";
    return R"({"type": "homogeneous", "sigma_s": )" + Num(sigmaT * e.albedo) +
           R"(, "sigma_a": )" + Num(sigmaT * (1 - e.albedo)) + R"(, "emission": )" +
           Num(e.emission / s) + R"(, "phase": )" + e.phase + "}";
}

/// An open box (no ceiling: the sun and the sky shine in) of size 2 x scale, the camera
/// and every light inside the medium, which fills the scene.
std::string SceneJson(const Extreme& e, const std::string& integrator) {
    const double s = e.scale;
    auto quad = [&](double cx, double cy, double cz, const char* n, const char* extra) {
        return R"({"type": "quad", "center": )" + Vec(cx, cy, cz, 1) + R"(, "normal": )" +
               n + R"(, "size": [2, 2], "material": "wall")" + extra +
               R"(, "transform": {"scale": )" + Num(s) + "}}";
    };
    std::string area =
        e.light == "area" || e.light == "all"
            ? ", " +
                  std::string(R"({"type": "quad", "center": [0, 0.9, 0], )"
                              R"("normal": [0, -1, 0], "size": [0.5, 0.5], )"
                              R"("material": "wall", "emission": )") +
                  Num(e.radiance) + R"(, "transform": {"scale": )" + Num(s) + "}}"
            : "";
    std::string lights = Lights(e);
    return R"({"camera": {"eye": )" + Vec(0, 0.2, 0.9, s) + R"(, "look_at": )" +
           Vec(0, 0, 0, s) +
           R"(, "fov": 60},
      "film": {"width": 12, "height": 12},
      "render": {"integrator": ")" +
           integrator + R"(", "seed": )" + std::to_string(test::Seed(5)) +
           R"(, "spp": 4, "max_depth": 24,
                 "mutations_per_pixel": 16, "bootstrap_samples": 576, "chains": 4},
      "materials": {"wall": {"type": "lambert", "albedo": 0.5}},
      "shapes": [)" +
           quad(0, -1, 0, "[0, 1, 0]", "") + ", " + quad(0, 0, -1, "[0, 0, 1]", "") +
           ", " + quad(-1, 0, 0, "[1, 0, 0]", "") + ", " +
           quad(1, 0, 0, "[-1, 0, 0]", "") + area +
           R"(],
      "lights": [)" +
           lights + R"(],
      "media": [)" +
           Medium(e) + "]}";
}

class Extremes : public testing::TestWithParam<Extreme> {};

TEST_P(Extremes, FiniteWithNoRejectedSamples) {
    const Extreme& e = GetParam();
    for (const char* integrator : {"pt", "bdpt", "mlt"}) {
        SceneDesc desc = ParseSceneString(SceneJson(e, integrator), e.name, ".");
        RenderResult r = test::RenderDescription(desc, 0);
        EXPECT_EQ(r.stats.badSamples, 0u) << e.name << " " << integrator;
        size_t nonFinite = 0;
        for (const RGB& p : r.image.pixels) nonFinite += !p.IsFinite();
        EXPECT_EQ(nonFinite, 0u) << e.name << " " << integrator;
        if (std::string(integrator) == "mlt") {
            EXPECT_EQ(r.image.metadata.at("mlt/rejected_nan_inf"), "0") << e.name;
        }
    }
}

// Beyond the emission range the parser refuses the value (1e38 rendered infinite
// samples), for every emitter key.
TEST(ExtremesRange, EmissionAbove1e30IsRefused) {
    Extreme e;
    e.radiance = 1e38;
    EXPECT_THROW(ParseSceneString(SceneJson(e, "pt"), "x", "."), InputError);
    e.radiance = 1;
    e.emission = 1e31;
    EXPECT_THROW(ParseSceneString(SceneJson(e, "pt"), "x", "."), InputError);
    e.emission = 0;
    e.light = "point";
    e.radiance = 1e31;
    EXPECT_THROW(ParseSceneString(SceneJson(e, "pt"), "x", "."), InputError);
    // Likewise an asymmetry beyond 0.9999.
    e = Extreme();
    e.phase = R"({"type": "hg", "g": 0.99999994})";
    EXPECT_THROW(ParseSceneString(SceneJson(e, "pt"), "x", "."), InputError);
}

Extreme With(std::string name, const std::function<void(Extreme&)>& f) {
    Extreme e;
    e.name = std::move(name);
    f(e);
    return e;
}

std::vector<Extreme> Cases() {
    std::vector<Extreme> c;
    for (double sigma : {1e-8, 1e-3, 1.0, 1e3, 1e8}) {
        c.push_back(With("sigma_" + Num(sigma), [&](Extreme& e) { e.sigma = sigma; }));
        c.push_back(With("vdb_sigma_" + Num(sigma), [&](Extreme& e) {
            e.sigma = sigma;
            e.vdb = true;
        }));
    }
    for (double a : {0.0, 1.0})
        c.push_back(With("albedo_" + Num(a), [&](Extreme& e) {
            e.albedo = a;
            e.sigma = 3;
        }));
    // 0.9999 is the largest asymmetry the parser takes (at 0.99999994, the largest float
    // below 1, mlt rejected NaN/Inf contributions on one seed set in three).
    const std::pair<const char*, const char*> phases[] = {
        {"hg_0999", R"({"type": "hg", "g": 0.999})"},
        {"hg_m0999", R"({"type": "hg", "g": -0.999})"},
        {"hg_max", R"({"type": "hg", "g": 0.9999})"},
        {"hg_min", R"({"type": "hg", "g": -0.9999})"},
        {"schlick_0999", R"({"type": "schlick", "k": 0.999})"},
        {"schlick_m0999", R"({"type": "schlick", "k": -0.999})"},
        {"schlick_max", R"({"type": "schlick", "k": 0.9999})"},
        {"schlick_min", R"({"type": "schlick", "k": -0.9999})"}};
    for (const auto& [name, phase] : phases) {
        c.push_back(With(std::string("phase_") + name, [&](Extreme& e) {
            e.phase = phase;
            e.albedo = 1;
            e.sigma = 5;
        }));
    }
    for (double scale : {1e-4, 1e5})
        for (const char* light : {"area", "all"})
            c.push_back(With("scale_" + Num(scale) + "_" + light, [&](Extreme& e) {
                e.scale = scale;
                e.light = light;
            }));
    for (const char* light : {"point", "spot", "sun", "environment"})
        for (bool vdb : {false, true})
            c.push_back(
                With(std::string(vdb ? "vdb_" : "") + light + "_inside", [&](Extreme& e) {
                    e.light = light;
                    e.vdb = vdb;
                }));
    c.push_back(With("emission_1e30", [](Extreme& e) { e.emission = 1e30; }));
    c.push_back(With("radiance_1e30", [](Extreme& e) { e.radiance = 1e30; }));
    c.push_back(With("radiance_1e30_all", [](Extreme& e) {
        e.radiance = 1e30;
        e.light = "all";
    }));
    c.push_back(With("radiance_1e-38", [](Extreme& e) { e.radiance = 1e-38; }));
    return c;
}

std::string CaseName(const testing::TestParamInfo<Extreme>& info) {
    std::string n = info.param.name;
    for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return n;
}

INSTANTIATE_TEST_SUITE_P(Cases, Extremes, testing::ValuesIn(Cases()), CaseName);

}  // namespace
}  // namespace mlt
