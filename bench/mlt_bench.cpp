// Metropolis light transport benchmark. Prints figures and ratios; asserts nothing.
//
// 1. Equal-time error: on cloud-box, fog-room, volume-caustic, glass-in-fog and
//    door-slit (at a reduced size), mlt, bdpt and pt each get the same wall time; their
//    RMSE and relative MSE against a long bdpt reference rendered with delta tracking
//    (the unbiased medium, so that no integrator's marching model is favoured) are
//    printed as a table, with mlt's acceptance rate per mutation. References are saved
//    in the build folder and reused by later runs with the same scene and budget.
// 2. Thread scaling: mutations per second of mlt at 1 and 2 threads, and their ratio.
// 3. Many lights (paper fig. 8): rooms-10x10 / fog-room render time at equal mutations
//    per pixel (the paper reports 27 / 24 minutes, +13%).
// 5. Time to target: the time pt, bdpt, mlt and auto need to reach --target-error
//    0.05 on each scene (at most 4 x the equal-time budget), with the actual error
//    (less the reference's own, from its variance layer).
// Section 1 renders each with seeds 1 to 3 (a single render's RMSE on these scenes
// moves by 10-20% between seeds) and also runs `auto`: its RMSE over the best fixed
// integrator's.
// 4. Memory: the resident set after the scene is built and the peak during an mlt
//    render of door-slit at two sizes; the difference less the films and images the
//    integrator must hold is what the chains, the pool and the workers cost.
//
// Usage: mlt_bench [seconds per render, default 8] [reference seconds, default 60]
//                  [width, default 128] [sections, default 1234]
//                  [equal-time scenes, comma-separated, or all (the default)]
//                  [seeds of each equal-time render, default 3]
#include <malloc.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mlt/integrators/integrators.h"
#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "mlt/parallel/parallel.h"
#include "mlt/scene/scene_parser.h"

namespace {

using Clock = std::chrono::steady_clock;

std::string ScenePath(const std::string& name) {
    return std::string(MLT_SOURCE_DIR) + "/scenes/" + name + ".json";
}

struct Run {
    mlt::Image image;
    mlt::RenderStats stats;
    double seconds = 0;
};

/// Renders scene `name` with `integrator`, the overrides (JSON pointer = value) and a
/// time limit (0 = none), on `threads` threads.
Run Render(const std::string& name, const std::string& integrator,
           std::vector<mlt::SceneOverride> overrides, double timeLimit, int threads) {
    overrides.push_back({"/render/integrator", "\"" + integrator + "\""});
    mlt::SceneDesc desc = mlt::ParseSceneFile(ScenePath(name), overrides);
    std::unique_ptr<const mlt::Scene> scene = mlt::Scene::Build(desc);
    auto in = mlt::MakeIntegrator(integrator, "", "");
    mlt::ThreadPool pool(threads);
    mlt::RenderControl control;
    control.timeLimit = timeLimit;
    auto start = Clock::now();
    mlt::RenderResult r = in->Render(*scene, pool, control);
    Run run{std::move(r.image), r.stats,
            std::chrono::duration<double>(Clock::now() - start).count()};
    return run;
}

std::vector<mlt::SceneOverride> Size(int width, int height) {
    return {{"/film/width", std::to_string(width)},
            {"/film/height", std::to_string(height)}};
}

/// Film height for `width` keeping the scene's aspect ratio.
int HeightFor(const std::string& name, int width) {
    mlt::SceneDesc d = mlt::ParseSceneFile(ScenePath(name));
    return std::max(1, int(double(width) * d.film.height / d.film.width + 0.5));
}

double PeakMemoryMb() {
    rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss / 1024.0;  // kilobytes on Linux
}

std::string Meta(const mlt::Image& img, const std::string& key) {
    auto it = img.metadata.find("mlt/" + key);
    return it == img.metadata.end() ? "?" : it->second;
}

/// The scene file's text with the overrides, hashed: a reference is reused only for
/// the same scene, size and budget.
uint64_t SceneKey(const std::string& name, const std::vector<mlt::SceneOverride>& o,
                  double seconds) {
    std::ifstream in(ScenePath(name));
    std::string text((std::istreambuf_iterator<char>(in)), {});
    for (const mlt::SceneOverride& x : o) text += x.pointer + "=" + x.value + ";";
    text += std::to_string(seconds);
    return std::hash<std::string>()(text);
}

/// The bdpt reference of `name`: read from the build folder when an earlier run made
/// it with the same key (long references are then paid once), else rendered for
/// `seconds` and saved there.
mlt::Image Reference(const std::string& name, const std::vector<mlt::SceneOverride>& o,
                     double seconds) {
    char file[512];
    std::snprintf(file, sizeof file, "%s/mlt_bench_ref_%s_%016llx.exr", MLT_BINARY_DIR,
                  name.c_str(), (unsigned long long)SceneKey(name, o, seconds));
    if (std::ifstream(file).good()) return mlt::ReadExr(file);
    Run r = Render(name, "bdpt", o, seconds, 0);
    mlt::WriteExr(file, r.image);
    return std::move(r.image);
}

/// The reference of sections 1 and 5: bdpt with delta tracking at the size `size`.
mlt::Image DeltaReference(const std::string& name, std::vector<mlt::SceneOverride> size,
                          double seconds) {
    size.push_back({"/render/marcher", R"({"method": "delta"})"});
    size.push_back({"/render/spp", "1000000"});
    return Reference(name, size, seconds);
}

/// One integrator's equal-time renders of a scene over the seeds: RMSE as the root of
/// the mean MSE, the range of the seeds' RMSE, mean relative MSE and samples.
struct SeedRuns {
    double mse = 0, relMse = 0, spp = 0, lo = 1e30, hi = 0;
    uint64_t bad = 0;
    std::vector<std::string> choices;  ///< auto's, per seed
    mlt::Image first;                  ///< the first seed's image (metadata)
    double Rmse() const { return std::sqrt(mse); }
};

void EqualTime(const std::vector<std::string>& scenes, double seconds, double refSeconds,
               int width, int seeds) {
    std::printf(
        "\n== Equal time (%.0f s each, 2 threads), error against a %.0f s bdpt "
        "reference with delta tracking, %d pixels wide, %d seeds (rmse: the root of the "
        "mean MSE, and the seeds' range) ==\n",
        seconds, refSeconds, width, seeds);
    std::printf("%-15s %-5s %11s %19s %11s %12s %6s\n", "scene", "int.", "rmse", "range",
                "rel.mse", "samples/px", "bad");
    for (const std::string& name : scenes) {
        const int height = HeightFor(name, width);
        const std::vector<mlt::SceneOverride> o = Size(width, height);
        const mlt::Image reference = DeltaReference(name, o, refSeconds);
        std::map<std::string, double> rmse;
        for (const char* in : {"pt", "bdpt", "mlt", "auto"}) {
            SeedRuns runs;
            for (int k = 0; k < seeds; ++k) {
                std::vector<mlt::SceneOverride> oi = o;
                oi.push_back({"/render/spp", "1000000"});
                oi.push_back({"/render/mutations_per_pixel", "1000000"});
                oi.push_back({"/render/chains", "64"});
                oi.push_back({"/render/seed", std::to_string(k + 1)});
                // Two bootstrap samples per pixel: a small part of the time (in the dense
                // cloud a bootstrap sample costs as much as a bdpt sample).
                oi.push_back(
                    {"/render/bootstrap_samples", std::to_string(2 * width * height)});
                Run r = Render(name, in, oi, seconds, 0);
                mlt::ImageDiff d = mlt::CompareImages(r.image, reference);
                runs.mse += d.rmse * d.rmse / seeds;
                runs.relMse += d.relMse / seeds;
                runs.spp += r.stats.sppDone / seeds;
                runs.bad += r.stats.badSamples;
                runs.lo = std::min(runs.lo, d.rmse);
                runs.hi = std::max(runs.hi, d.rmse);
                runs.choices.push_back(r.image.metadata["auto/choice"]);
                if (k == 0) runs.first = std::move(r.image);
            }
            rmse[in] = runs.Rmse();
            std::printf("%-15s %-5s %11.5f  (%7.5f - %7.5f) %11.5f %12.1f %6llu",
                        name.c_str(), in, runs.Rmse(), runs.lo, runs.hi, runs.relMse,
                        runs.spp, (unsigned long long)runs.bad);
            mlt::Image& img = runs.first;
            if (std::string(in) == "auto") {
                const double best = std::min({rmse["pt"], rmse["bdpt"], rmse["mlt"]});
                const double worst = std::max({rmse["pt"], rmse["bdpt"], rmse["mlt"]});
                std::string chose;
                for (const std::string& c : runs.choices)
                    chose += (chose.empty() ? "" : ",") + c;
                std::printf("  chose %s: %.2f x the best%s", chose.c_str(),
                            runs.Rmse() / best,
                            runs.Rmse() >= worst ? ", the worst" : "");
                for (const char* p : {"pt", "bdpt", "mlt"})
                    std::printf("\n%-15s       pilot %-4s %s", "", p,
                                img.metadata[std::string("auto/pilot/") + p].c_str());
            }
            std::printf("\n");
            if (std::string(in) == "mlt")
                std::printf(
                    "%-15s       acceptance: bidirectional %s, sensor %s, light %s, "
                    "propagation %s; b %s, %s mutations/s\n",
                    "", Meta(img, "acceptance/bidirectional").c_str(),
                    Meta(img, "acceptance/sensor").c_str(),
                    Meta(img, "acceptance/light").c_str(),
                    Meta(img, "acceptance/propagation").c_str(), Meta(img, "b").c_str(),
                    Meta(img, "mutations_per_second").c_str());
        }
        std::fflush(stdout);
    }
}

/// 5. The time each integrator needs to reach a target error of 0.05 on each scene
/// (no sample cap, at most `cap` seconds), and the actual relative RMSE against the
/// reference of section 1.
void TimeToTarget(const std::vector<std::string>& scenes, double refSeconds, int width,
                  double cap) {
    std::printf("\n== Time to --target-error 0.05 (at most %.0f s), %d pixels wide ==\n",
                cap, width);
    std::printf("%-15s %-5s %9s %12s %10s %10s  %s\n", "scene", "int.", "seconds",
                "samples/px", "figure", "actual", "stopped by");
    for (const std::string& name : scenes) {
        const std::vector<mlt::SceneOverride> o = Size(width, HeightFor(name, width));
        const mlt::Image reference = DeltaReference(name, o, refSeconds);
        for (const char* in : {"pt", "bdpt", "mlt", "auto"}) {
            std::vector<mlt::SceneOverride> oi = o;
            oi.push_back({"/render/target_error", "0.05"});
            oi.push_back({"/render/integrator", "\"" + std::string(in) + "\""});
            mlt::SceneDesc desc = mlt::ParseSceneFile(ScenePath(name), oi);
            desc.render.sppGiven = desc.render.mutationsGiven = false;
            std::unique_ptr<const mlt::Scene> scene = mlt::Scene::Build(desc);
            mlt::ThreadPool pool(0);
            mlt::RenderControl control;
            control.timeLimit = cap;
            const auto start = Clock::now();
            mlt::RenderResult r =
                mlt::MakeIntegrator(in, "", "")->Render(*scene, pool, control);
            const double t = std::chrono::duration<double>(Clock::now() - start).count();
            // The actual error less the reference's own (its variance layer).
            const mlt::ImageDiff d = mlt::CompareImages(r.image, reference);
            const std::optional<mlt::ErrorEstimate> own = mlt::EstimateError(reference);
            const double actual = std::sqrt(std::max(
                0.0, d.relRmse * d.relRmse - (own ? own->relRmse * own->relRmse : 0.0)));
            std::printf("%-15s %-5s %9.2f %12.1f %10.4f %10.4f  %s%s\n", name.c_str(), in,
                        t, r.stats.sppDone, r.stats.error.relRmse, actual,
                        mlt::ToString(r.stats.stoppedBy),
                        r.image.metadata.count("auto/choice")
                            ? (" (chose " + r.image.metadata["auto/choice"] + ")").c_str()
                            : "");
            std::fflush(stdout);
        }
    }
}

void ThreadScaling(int width) {
    std::printf("\n== Thread scaling: door-slit, mlt, fixed work ==\n");
    const std::string name = "door-slit";
    std::vector<mlt::SceneOverride> o = Size(width, HeightFor(name, width));
    o.push_back({"/render/mutations_per_pixel", "256"});
    o.push_back({"/render/chains", "64"});
    double rate[2] = {0, 0};
    for (int t = 1; t <= 2; ++t) {
        Run r = Render(name, "mlt", o, 0, t);
        rate[t - 1] = std::atof(Meta(r.image, "mutations_per_second").c_str());
        std::printf("%d thread%s: %.0f mutations/s (chains only), %.2f s in all\n", t,
                    t == 1 ? " " : "s", rate[t - 1], r.seconds);
    }
    std::printf("ratio 2 / 1 threads: %.2f\n", rate[1] / std::max(1.0, rate[0]));
}

void ManyLights(int width) {
    std::printf(
        "\n== One room vs 10 x 10 rooms (paper fig. 8), mlt, equal mutations ==\n");
    double seconds[2];
    const char* names[2] = {"fog-room", "rooms-10x10"};
    for (int i = 0; i < 2; ++i) {
        std::vector<mlt::SceneOverride> o = Size(width, HeightFor(names[i], width));
        o.push_back({"/render/mutations_per_pixel", "128"});
        Run r = Render(names[i], "mlt", o, 0, 0);
        seconds[i] = r.seconds;
        std::printf("%-12s %.2f s (%s mutations/s), b %s\n", names[i], r.seconds,
                    Meta(r.image, "mutations_per_second").c_str(),
                    Meta(r.image, "b").c_str());
    }
    std::printf("time ratio rooms-10x10 / fog-room: %.2f (paper: 1.13)\n",
                seconds[1] / seconds[0]);
}

/// A "VmRSS:"-style field of /proc/self/status, in MB (0 if missing).
double StatusMb(const std::string& key) {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line))
        if (line.compare(0, key.size(), key) == 0) {
            std::istringstream in(line.substr(key.size()));
            double kb = 0;
            in >> kb;
            return kb / 1024;
        }
    return 0;
}

/// Resets the peak resident set (VmHWM) to the current one (Linux 4.0 and later).
bool ResetPeak() {
    std::ofstream f("/proc/self/clear_refs");
    f << "5";
    return bool(f.flush());
}

void MemoryAt(int width, int height, double mutations) {
    const std::string name = "door-slit";
    std::vector<mlt::SceneOverride> o = Size(width, height);
    o.push_back({"/render/mutations_per_pixel", std::to_string(mutations)});
    mlt::SceneDesc desc = mlt::ParseSceneFile(ScenePath(name), o);
    std::unique_ptr<const mlt::Scene> scene = mlt::Scene::Build(desc);
    auto in = mlt::MakeIntegrator("mlt", "", "");
    mlt::ThreadPool pool(0);
    malloc_trim(0);  // earlier renders' freed heap would hide this one's growth
    const double sceneMb = StatusMb("VmRSS:");
    if (!ResetPeak())
        std::printf("(cannot reset the peak: figures include the earlier peak)\n");
    mlt::RenderResult r = in->Render(*scene, pool, mlt::RenderControl{});
    const double peakMb = StatusMb("VmHWM:");
    // The integrator's film (56 B/px), the direct-light image and the result (12 B/px
    // each).
    const double filmsMb = 80.0 * width * height / (1 << 20);
    std::printf(
        "%4d x %-4d %5.0f mut/px: scene %.0f MB, peak %.0f MB, films %.1f MB, "
        "beyond scene and films %.1f MB (target < 64); %s chains, %s pool samples\n",
        width, height, mutations, sceneMb, peakMb, filmsMb, peakMb - sceneMb - filmsMb,
        Meta(r.image, "chains").c_str(), Meta(r.image, "pool_samples").c_str());
}

void Memory() {
    std::printf("\n== Memory: door-slit, mlt, all threads ==\n");
    MemoryAt(352, 288, 64);
    MemoryAt(1280, 720, 16);
}

}  // namespace

int main(int argc, char** argv) {
    const double seconds = argc > 1 ? std::atof(argv[1]) : 8;
    const double refSeconds = argc > 2 ? std::atof(argv[2]) : 60;
    const int width = argc > 3 ? std::atoi(argv[3]) : 128;
    const std::string sections = argc > 4 ? argv[4] : "1234";
    std::vector<std::string> scenes = {"cloud-box", "fog-room", "volume-caustic",
                                       "glass-in-fog", "door-slit"};
    const int seeds = argc > 6 ? std::max(1, std::atoi(argv[6])) : 3;
    if (argc > 5 && std::string(argv[5]) != "all") {
        scenes.clear();
        std::istringstream list(argv[5]);
        for (std::string name; std::getline(list, name, ',');) scenes.push_back(name);
    }
    std::printf("mlt_bench: %d hardware threads\n", mlt::HardwareThreads());
    try {
        // Memory first: the resident set of a fresh process is the cleanest baseline.
        if (sections.find('4') != std::string::npos) Memory();
        if (sections.find('1') != std::string::npos)
            EqualTime(scenes, seconds, refSeconds, width, seeds);
        if (sections.find('2') != std::string::npos) ThreadScaling(width);
        if (sections.find('3') != std::string::npos) ManyLights(width);
        if (sections.find('5') != std::string::npos)
            TimeToTarget(scenes, refSeconds, width, 4 * seconds);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mlt_bench: %s\n", e.what());
        return 1;
    }
    std::printf("\npeak memory (resident): %.0f MB\n", PeakMemoryMb());
    return 0;
}
