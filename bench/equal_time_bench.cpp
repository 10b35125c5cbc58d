// Equal-time comparison of the integrators: for each scene, a long reference render,
// then each integrator for the same wall-clock time; RMSE and relative MSE against the
// reference, as a table. Prints figures; asserts nothing.
//
// Usage: equal_time_bench [seconds per render (default 6)] [reference seconds (60)]
//                         [integrators, comma separated (default pt,bdpt)]
// The reference is bdpt with delta tracking (unbiased): its own noise adds the same
// amount to every row's MSE, printed as "reference noise" from two half-time halves.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "mlt/integrators/integrators.h"
#include "mlt/io/metrics.h"
#include "mlt/scene/scene_parser.h"

namespace {

struct Run {
    mlt::Image image;
    double seconds = 0, spp = 0;
};

Run Render(const std::string& scene, const std::string& integrator, double seconds,
           uint64_t seed, const std::string& marcher = "") {
    std::vector<mlt::SceneOverride> o = {{"/film/width", "128"}, {"/film/height", "96"}};
    mlt::SceneDesc d =
        mlt::ParseSceneFile(std::string(MLT_SOURCE_DIR) + "/scenes/" + scene, o);
    d.render.integrator = integrator;
    d.render.spp = 1 << 30;
    d.render.seed = seed;
    d.render.mutationsPerPixel = 1e9;
    if (!marcher.empty()) d.render.marcher.method = marcher;
    auto s = mlt::Scene::Build(d);
    auto in = mlt::MakeIntegrator(integrator, "", "bench");
    mlt::ThreadPool pool(0);
    mlt::RenderControl control;
    control.timeLimit = seconds;
    mlt::RenderResult r = in->Render(*s, pool, control);
    return {r.image, r.stats.seconds, r.stats.sppDone};
}

std::vector<std::string> Split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(item);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    double seconds = argc > 1 ? std::atof(argv[1]) : 6;
    double refSeconds = argc > 2 ? std::atof(argv[2]) : 60;
    std::vector<std::string> integrators = Split(argc > 3 ? argv[3] : "pt,bdpt");
    const char* scenes[] = {"cornell.json",  "cloud-box.json",    "fog-room.json",
                            "spot-fog.json", "glass-in-fog.json", "volume-caustic.json"};
    std::printf(
        "equal time %.0f s per render, reference %.0f s (bdpt, delta tracking), "
        "128x96, all threads\n",
        seconds, refSeconds);
    std::printf("%-20s %-6s %10s %12s %12s %10s\n", "scene", "method", "spp", "RMSE",
                "relMSE", "mean diff");
    for (const char* scene : scenes) {
        Run a = Render(scene, "bdpt", refSeconds / 2, 1001, "delta");
        Run b = Render(scene, "bdpt", refSeconds / 2, 2002, "delta");
        mlt::Image ref = a.image;
        for (size_t i = 0; i < ref.pixels.size(); ++i)
            ref.pixels[i] = (a.image.pixels[i] + b.image.pixels[i]) * 0.5f;
        // MSE of the mean of two halves = MSE between the halves / 4.
        double refNoise = std::pow(mlt::CompareImages(a.image, b.image).rmse, 2) / 4;
        for (const std::string& in : integrators) {
            Run r = Render(scene, in, seconds, 7);
            mlt::ImageDiff d = mlt::CompareImages(r.image, ref);
            std::printf("%-20s %-6s %10.1f %12.5f %12.5f %+10.5f\n", scene, in.c_str(),
                        r.spp, d.rmse, d.relMse, d.meanDiff);
        }
        std::printf("%-20s %-6s %10.1f %12.5f   (reference noise, RMSE of its mean)\n",
                    scene, "ref", a.spp + b.spp, std::sqrt(refNoise));
        std::fflush(stdout);
    }
    return 0;
}
