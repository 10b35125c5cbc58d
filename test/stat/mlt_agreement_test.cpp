// Metropolis light transport against bidirectional path tracing on small (32 x 32,
// max_depth 6) versions of cloud-box, fog-room, volume-caustic, glass-in-fog, door-slit
// and the fog box of the other tests: independent runs of each (different seeds) give
// per-run image means and 16 x 16 block means, compared by Welch's t. MLT runs with all
// mutations, and with each perturbation alone plus the bidirectional mutation (for
// ergodicity), on every scene. The image mean (b plus the directly seen emitters,
// whatever the mutations) is compared once; mlt_mean_test checks 1% with more samples.
//
// False-alarm rate: 2e-6 per test (support/stat_rule.h), Sidak over its comparisons
// (4 configurations x (4 blocks + the centre share) + the image mean = 21; 6 for
// MediumInsideGlass). Many
// short runs (24 a side) keep the t statistics' degrees of freedom near 46, where per-run
// block means, skewed by rare bright paths, are close enough to normal.
#include <gtest/gtest.h>

#include <cmath>

#include "mlt/scene/scene_parser.h"
#include "support/block_stats.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"

namespace mlt {
namespace {

using test::Family;
using test::RunSamples;

/// A scene file from scenes/ (or JSON text), made small: size and render settings.
struct SmallScene {
    std::string name;
    std::string json;       ///< JSON text, or empty to read `file`
    std::string file;       ///< under the source tree
    std::string directory;  ///< for relative assets of `json`
    int width = 48, height = 32, maxDepth = 6;
    std::vector<SceneOverride> extra;  ///< changes that make the small version
};

RenderResult Render(const SmallScene& sc, const std::string& integrator, uint64_t seed,
                    const std::vector<SceneOverride>& extra) {
    std::vector<SceneOverride> o = {
        {"/film/width", std::to_string(sc.width)},
        {"/film/height", std::to_string(sc.height)},
        {"/render/integrator", "\"" + integrator + "\""},
        {"/render/seed", std::to_string(seed)},
        {"/render/max_depth", std::to_string(sc.maxDepth)},
    };
    o.insert(o.end(), sc.extra.begin(), sc.extra.end());
    o.insert(o.end(), extra.begin(), extra.end());
    SceneDesc desc = sc.json.empty()
                         ? ParseSceneFile(test::SourcePath(sc.file), o)
                         : ParseSceneString(sc.json, sc.name, sc.directory, o);
    return test::RenderDescription(desc, 0);
}

/// A mutation configuration: the render block's mlt keys.
struct MltConfig {
    std::string name;
    std::string weights;  ///< JSON object of mutation_weights
};

const MltConfig kAll{
    "all", R"({"bidirectional": 1, "sensor": 1, "light": 1, "propagation": 1})"};
const MltConfig kSensor{
    "sensor", R"({"bidirectional": 0.3, "sensor": 1, "light": 0, "propagation": 0})"};
const MltConfig kLight{
    "light", R"({"bidirectional": 0.3, "sensor": 0, "light": 1, "propagation": 0})"};
const MltConfig kPropagation{
    "propagation",
    R"({"bidirectional": 0.3, "sensor": 0, "light": 0, "propagation": 1})"};

/// How much work each side gets.
struct Budget {
    int runs = 24;
    int bdptSpp = 12;
    int mltMpp = 48;
    int bootstrapRounds = 4;  ///< bootstrap samples per pixel (whole rounds, stratified)
    int chains = 8;
};

void CheckAgreement(const SmallScene& sc, const std::vector<MltConfig>& configs,
                    const Budget& bu = {}) {
    Family family(
        int(configs.size()) * test::AgreementComparisons(sc.width, sc.height, false) + 1);
    RunSamples ref;
    for (int r = 0; r < bu.runs; ++r)
        ref.Add(Render(sc, "bdpt", test::Seed(1000 + r),
                       {{"/render/spp", std::to_string(bu.bdptSpp)}})
                    .image);
    const int pixels = sc.width * sc.height;
    for (size_t ci = 0; ci < configs.size(); ++ci) {
        const MltConfig& c = configs[ci];
        RunSamples st;
        uint64_t bad = 0;
        for (int r = 0; r < bu.runs; ++r) {
            RenderResult rr =
                Render(sc, "mlt", test::Seed(1 + r),
                       {{"/render/mutations_per_pixel", std::to_string(bu.mltMpp)},
                        {"/render/bootstrap_samples",
                         std::to_string(bu.bootstrapRounds * pixels)},
                        {"/render/chains", std::to_string(bu.chains)},
                        {"/render/mutation_weights", c.weights}});
            bad += rr.stats.badSamples;
            st.Add(rr.image);
        }
        EXPECT_EQ(bad, 0u) << sc.name << " " << c.name;
        // The image mean is b + the directly seen emitters whatever the mutations (each
        // step splats a luminance of one): checked once.
        test::ExpectAgreement(st, ref, family, sc.name + " " + c.name, ci == 0);
    }
}

SmallScene FromFile(const std::string& name,
                    const std::vector<SceneOverride>& extra = {}) {
    SmallScene sc;
    sc.name = name;
    sc.file = "scenes/" + name + ".json";
    sc.width = sc.height = 32;
    sc.extra = extra;
    return sc;
}

TEST(MltAgreement, FogBox) {
    SmallScene sc{
        "fog-box", test::Sized(test::FogBoxScene(), 32, 32, ""), "", ".", 32, 32, 6, {}};
    CheckAgreement(sc, {kAll, kSensor, kLight, kPropagation});
}

// The densest scene (a 30-per-unit cloud of albedo 0.95): half the samples.
TEST(MltAgreement, CloudBox) {
    Budget b;
    b.bdptSpp = 6;
    b.bootstrapRounds = 2;
    CheckAgreement(FromFile("cloud-box", {test::kCloudBoxTestMarcher}),
                   {kAll, kSensor, kLight, kPropagation}, b);
}

TEST(MltAgreement, FogRoom) {
    CheckAgreement(FromFile("fog-room"), {kAll, kSensor, kLight, kPropagation});
}

// The lights are kept out of the fog (which fills the scene otherwise): a point or spot
// light inside a medium gives every estimator infinite variance (1/d^2 at medium
// vertices next to it).
TEST(MltAgreement, VolumeCaustic) {
    CheckAgreement(
        FromFile("volume-caustic",
                 {{"/media/0/bounds", R"({"min": [-2, 0, -2], "max": [2, 2.5, 2]})"},
                  {"/lights/1/position", "[-1.7, 2.8, 1.6]"}}),
        {kAll, kSensor, kLight, kPropagation});
}

// The sun's disk widened from 0.6 to 4 degrees: seen through the glass and the mirror,
// the small disk makes the image mean heavy-tailed for every estimator at this sample
// count.
TEST(MltAgreement, GlassInFog) {
    CheckAgreement(FromFile("glass-in-fog", {{"/lights/0/angular_radius", "4"}}),
                   {kAll, kSensor, kLight, kPropagation});
}

// A dense medium (optical depth ~7 across) inside a glass sphere, lit and seen from
// outside: paths refract in, scatter several times and refract out, and the two
// refractions may be grown from either end (the light side's refraction factor lacks
// the eta^2 of the radiance side's; a mix would bias f). The sphere is in the
// lower-left block.
const char* kMediumInGlass = R"({
  "camera": { "type": "pinhole", "eye": [0.7, 1.3, 3.0], "look_at": [0.7, 1.3, 0],
              "up": [0, 1, 0], "fov": 50 },
  "film": { "width": 32, "height": 32 },
  "render": { "integrator": "bdpt", "seed": 1, "spp": 16, "max_depth": 6 },
  "materials": {
    "white": { "type": "lambert", "albedo": 0.73 },
    "glass": { "type": "dielectric", "ior": 1.5 }
  },
  "shapes": [
    { "type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0], "size": [6, 6], "material": "white" },
    { "type": "quad", "center": [0, 1, -1.5], "normal": [0, 0, 1], "size": [6, 6], "material": "white" },
    { "type": "quad", "center": [0, 2.5, 0], "normal": [0, -1, 0], "size": [0.8, 0.8],
      "material": "white", "emission": 10 },
    { "type": "sphere", "center": [0, 0.7, 0], "radius": 0.6, "material": "glass" }
  ],
  "media": [
    { "type": "homogeneous", "sigma_s": 10, "sigma_a": 0.1, "phase": {"type": "isotropic"},
      "bounds": {"min": [-0.34, 0.36, -0.34], "max": [0.34, 1.04, 0.34]} }
  ]
})";

TEST(MltAgreement, MediumInsideGlass) {
    SmallScene sc{"medium-in-glass", kMediumInGlass, "", ".", 32, 32, 6, {}};
    CheckAgreement(sc, {kAll});
}

TEST(MltAgreement, DoorSlit) {
    CheckAgreement(FromFile("door-slit"), {kAll, kSensor, kLight, kPropagation});
}

}  // namespace
}  // namespace mlt
