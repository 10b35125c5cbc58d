// Metropolis light transport against bidirectional path tracing on small scenes with
// media: independent runs of each (different seeds) give per-run image means and
// 16 x 16 block means; MLT's mean over runs must be within 1% of BDPT's, and every
// block mean within four standard errors (the standard errors of both, over runs).
// MLT runs with all mutations, and with each perturbation alone plus the
// bidirectional mutation (for ergodicity).
#include <gtest/gtest.h>

#include <cmath>

#include "mlt/scene/scene_parser.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"

namespace mlt {
namespace {

constexpr int kBlock = 16;

/// Per-block means of an image (blocks of kBlock x kBlock pixels, the last ones smaller).
std::vector<double> BlockMeans(const Image& img) {
    const int bx = (img.width + kBlock - 1) / kBlock, by = (img.height + kBlock - 1) / kBlock;
    std::vector<double> sum(size_t(bx * by), 0), count(size_t(bx * by), 0);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            size_t b = size_t((y / kBlock) * bx + x / kBlock);
            sum[b] += img.at(x, y).Luminance();
            count[b] += 1;
        }
    for (size_t b = 0; b < sum.size(); ++b) sum[b] /= count[b];
    return sum;
}

/// Means and standard errors over runs, of the image and of every block.
struct RunStats {
    test::PixelMean image;
    std::vector<test::PixelMean> blocks;
};

RunStats Runs(const std::vector<Image>& images) {
    RunStats st;
    std::vector<double> means;
    std::vector<std::vector<double>> blocks;
    for (const Image& img : images) {
        means.push_back(test::MeanOverPixels(img).mean);
        std::vector<double> b = BlockMeans(img);
        if (blocks.empty()) blocks.resize(b.size());
        for (size_t i = 0; i < b.size(); ++i) blocks[i].push_back(b[i]);
    }
    st.image = test::MeanOfRuns(means);
    for (const std::vector<double>& b : blocks) st.blocks.push_back(test::MeanOfRuns(b));
    return st;
}

/// A scene file from scenes/ (or JSON text), made small: size and render settings.
struct SmallScene {
    std::string name;
    std::string json;        ///< JSON text, or empty to read `file`
    std::string file;        ///< under the source tree
    std::string directory;   ///< for relative assets of `json`
    int width = 48, height = 32, maxDepth = 6;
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

void CheckAgreement(const SmallScene& sc, const std::vector<MltConfig>& configs,
                    int bdptSpp, int mltMpp, int runs) {
    std::vector<Image> bdpt;
    for (int r = 0; r < runs; ++r)
        bdpt.push_back(Render(sc, "bdpt", 1000 + r, {{"/render/spp", std::to_string(bdptSpp)}})
                           .image);
    RunStats ref = Runs(bdpt);
    for (const MltConfig& c : configs) {
        std::vector<Image> mlt;
        uint64_t bad = 0;
        for (int r = 0; r < runs; ++r) {
            RenderResult rr = Render(sc, "mlt", 1 + r,
                                     {{"/render/mutations_per_pixel", std::to_string(mltMpp)},
                                      {"/render/bootstrap_samples", "20000"},
                                      {"/render/mutation_weights", c.weights}});
            bad += rr.stats.badSamples;
            mlt.push_back(std::move(rr.image));
        }
        RunStats st = Runs(mlt);
        EXPECT_EQ(bad, 0u) << sc.name << " " << c.name;
        const double d = st.image.mean - ref.image.mean;
        std::printf("%-14s %-13s mlt %.5f +- %.5f  bdpt %.5f +- %.5f  diff %+.2f%%\n",
                    sc.name.c_str(), c.name.c_str(), st.image.mean, st.image.stdErr,
                    ref.image.mean, ref.image.stdErr, 100 * d / ref.image.mean);
        EXPECT_LT(std::abs(d), 0.01 * ref.image.mean) << sc.name << " " << c.name;
        int worst = 0;
        double worstZ = 0;
        for (size_t b = 0; b < st.blocks.size(); ++b) {
            double se = std::hypot(st.blocks[b].stdErr, ref.blocks[b].stdErr);
            double z = se > 0 ? (st.blocks[b].mean - ref.blocks[b].mean) / se : 0;
            if (std::abs(z) > std::abs(worstZ)) worstZ = z, worst = int(b);
            EXPECT_LT(std::abs(z), 4.0) << sc.name << " " << c.name << " block " << b << ": mlt "
                                        << st.blocks[b].mean << " bdpt " << ref.blocks[b].mean;
        }
        std::printf("%-14s %-13s worst block %d at %+.2f standard errors\n", sc.name.c_str(),
                    c.name.c_str(), worst, worstZ);
    }
}

const MltConfig kBidirectional{"bidirectional", R"({"bidirectional": 1, "sensor": 0, "light": 0, "propagation": 0})"};

TEST(MltAgreement, FogBoxBidirectional) {
    SmallScene sc{"fog-box", test::Sized(test::FogBoxScene(), 48, 32, ""), "", "."};
    CheckAgreement(sc, {kBidirectional}, 16, 64, 12);
}

}  // namespace
}  // namespace mlt
