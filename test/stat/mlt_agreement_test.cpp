// Metropolis light transport against bidirectional path tracing on small (32 x 32,
// max_depth 6) versions of cloud-box, fog-room, volume-caustic, glass-in-fog, door-slit
// and the fog box of the other tests: independent runs of each (different seeds) give
// per-run image means and 16 x 16 block means; every block mean must agree within four
// standard errors (of both, over runs). MLT runs with all mutations, and with each
// perturbation alone plus the bidirectional mutation (for ergodicity), on every scene.
// The image mean (b plus the directly seen emitters, whatever the mutations) must agree
// within four standard errors; the differences are printed (at these sample counts four
// standard errors are 1-3% of the mean; mlt_mean_test checks 1% with more samples).
#include <gtest/gtest.h>

#include <cmath>

#include "mlt/scene/scene_parser.h"
#include "support/block_stats.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"

namespace mlt {
namespace {

using test::kBlock;
using test::Runs;
using test::RunStats;

/// A scene file from scenes/ (or JSON text), made small: size and render settings.
struct SmallScene {
    std::string name;
    std::string json;        ///< JSON text, or empty to read `file`
    std::string file;        ///< under the source tree
    std::string directory;   ///< for relative assets of `json`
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
    SceneDesc desc = sc.json.empty() ? ParseSceneFile(test::SourcePath(sc.file), o)
                                     : ParseSceneString(sc.json, sc.name, sc.directory, o);
    return test::RenderDescription(desc, 0);
}

/// A mutation configuration: the render block's mlt keys.
struct MltConfig {
    std::string name;
    std::string weights;  ///< JSON object of mutation_weights
};

const MltConfig kAll{"all", R"({"bidirectional": 1, "sensor": 1, "light": 1, "propagation": 1})"};
const MltConfig kSensor{"sensor", R"({"bidirectional": 0.3, "sensor": 1, "light": 0, "propagation": 0})"};
const MltConfig kLight{"light", R"({"bidirectional": 0.3, "sensor": 0, "light": 1, "propagation": 0})"};
const MltConfig kPropagation{"propagation", R"({"bidirectional": 0.3, "sensor": 0, "light": 0, "propagation": 1})"};

/// How much work each side gets.
struct Budget {
    int runs = 8;
    int bdptSpp = 32;
    int mltMpp = 128;
    int bootstrapRounds = 8;  ///< bootstrap samples per pixel (whole rounds, stratified)
    int chains = 8;
};

void CheckBlocks(const SmallScene& sc, const MltConfig& c, const RunStats& st,
                 const RunStats& ref) {
    int worst = 0;
    double worstZ = 0;
    for (size_t b = 0; b < st.blocks.size(); ++b) {
        double se = std::hypot(st.blocks[b].stdErr, ref.blocks[b].stdErr);
        double z = se > 0 ? (st.blocks[b].mean - ref.blocks[b].mean) / se : 0;
        if (std::abs(z) > std::abs(worstZ)) worstZ = z, worst = int(b);
        EXPECT_LT(std::abs(z), 4.0) << sc.name << " " << c.name << " block " << b << ": mlt "
                                    << st.blocks[b].mean << " bdpt " << ref.blocks[b].mean;
    }
    std::printf("%-14s %-12s worst 16x16 block %d at %+.2f standard errors\n", sc.name.c_str(),
                c.name.c_str(), worst, worstZ);
}

void CheckAgreement(const SmallScene& sc, const std::vector<MltConfig>& configs,
                    const Budget& bu = {}) {
    std::vector<Image> bdpt;
    for (int r = 0; r < bu.runs; ++r)
        bdpt.push_back(
            Render(sc, "bdpt", 1000 + r, {{"/render/spp", std::to_string(bu.bdptSpp)}}).image);
    RunStats ref = Runs(bdpt);
    const int pixels = sc.width * sc.height;
    for (size_t ci = 0; ci < configs.size(); ++ci) {
        const MltConfig& c = configs[ci];
        std::vector<Image> mlt;
        uint64_t bad = 0;
        for (int r = 0; r < bu.runs; ++r) {
            RenderResult rr = Render(
                sc, "mlt", 1 + r,
                {{"/render/mutations_per_pixel", std::to_string(bu.mltMpp)},
                 {"/render/bootstrap_samples", std::to_string(bu.bootstrapRounds * pixels)},
                 {"/render/chains", std::to_string(bu.chains)},
                 {"/render/mutation_weights", c.weights}});
            bad += rr.stats.badSamples;
            mlt.push_back(std::move(rr.image));
        }
        RunStats st = Runs(mlt);
        EXPECT_EQ(bad, 0u) << sc.name << " " << c.name;
        // The image mean is b + the directly seen emitters whatever the mutations (each
        // step splats a luminance of one): check it once, at 4 standard errors.
        if (ci == 0) {
            const double d = st.image.mean - ref.image.mean;
            const double se = std::hypot(st.image.stdErr, ref.image.stdErr);
            std::printf("%-14s image mean: mlt %.5f +- %.5f, bdpt %.5f +- %.5f, diff %+.2f%% "
                        "(%+.2f standard errors)\n",
                        sc.name.c_str(), st.image.mean, st.image.stdErr, ref.image.mean,
                        ref.image.stdErr, 100 * d / ref.image.mean, d / se);
            EXPECT_LT(std::abs(d), 4 * se) << sc.name;
        }
        CheckBlocks(sc, c, st, ref);
    }
}

SmallScene FromFile(const std::string& name, const std::vector<SceneOverride>& extra = {}) {
    SmallScene sc;
    sc.name = name;
    sc.file = "scenes/" + name + ".json";
    sc.width = sc.height = 32;
    sc.extra = extra;
    return sc;
}

TEST(MltAgreement, FogBox) {
    SmallScene sc{"fog-box", test::Sized(test::FogBoxScene(), 32, 32, ""), "", ".", 32, 32, 6, {}};
    CheckAgreement(sc, {kAll, kSensor, kLight, kPropagation});
}

// The densest scene (a 30-per-unit cloud of albedo 0.95): half the samples.
TEST(MltAgreement, CloudBox) {
    Budget b;
    b.bdptSpp = 16;
    b.bootstrapRounds = 4;
    CheckAgreement(FromFile("cloud-box"), {kAll, kSensor, kLight, kPropagation}, b);
}

TEST(MltAgreement, FogRoom) {
    CheckAgreement(FromFile("fog-room"), {kAll, kSensor, kLight, kPropagation});
}

// The lights are kept out of the fog (which fills the scene otherwise): a point or spot
// light inside a medium gives every estimator infinite variance (1/d^2 at medium
// vertices next to it).
TEST(MltAgreement, VolumeCaustic) {
    CheckAgreement(FromFile("volume-caustic",
                            {{"/media/0/bounds", R"({"min": [-2, 0, -2], "max": [2, 2.5, 2]})"},
                             {"/lights/1/position", "[-1.7, 2.8, 1.6]"}}),
                   {kAll, kSensor, kLight, kPropagation});
}

// The sun's disk widened from 0.6 to 4 degrees: seen through the glass and the mirror, the
// small disk makes the image mean heavy-tailed for every estimator at this sample count.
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
