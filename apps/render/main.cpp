// mlt-render: renders a scene file to an EXR (and optionally a PNG preview).
// Exit codes: 0 done (or stopped by --time-limit), 1 bad input or I/O error,
// 130 interrupted by Ctrl-C (the image of the work done is still written).
#include <CLI/CLI.hpp>

#include <atomic>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/integrators/integrators.h"
#include "mlt/io/exr.h"
#include "mlt/io/png.h"
#include "mlt/scene/scene_parser.h"
#include "progress.h"

namespace {

std::atomic<bool> gCancel{false};

extern "C" void OnInterrupt(int) {
    gCancel = true;
    std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the program at once
}

struct Options {
    std::string scene, exr, png;
    std::optional<std::string> integrator;
    std::optional<int> spp, threads, width, height, maxDepth;
    std::optional<double> timeLimit;
    std::optional<uint64_t> seed;
    std::optional<float> exposure;
    std::optional<std::string> marcher;
    std::optional<float> step;
    // mlt
    std::optional<double> mutationsPerPixel;
    std::optional<int> bootstrapSamples, chains;
    std::optional<std::string> mutationWeights;
    std::optional<float> dmin, dmax;
    std::vector<std::string> sets;
    bool quiet = false;
};

void AddOptions(CLI::App& app, Options& o) {
    app.add_option("scene", o.scene, "Scene file (JSON, see docs/scene-format.md)")->required();
    app.add_option("-o,--output", o.exr, "Output EXR (default: <scene name>.exr)");
    app.add_option("--png", o.png, "Also write an sRGB PNG preview here");
    app.add_option("--integrator", o.integrator, "pt, bdpt or mlt (overrides render.integrator)");
    app.add_option("--spp", o.spp, "Samples per pixel (overrides render.spp)");
    app.add_option("--max-depth", o.maxDepth, "Maximum scattering events (render.max_depth)");
    app.add_option("--time-limit", o.timeLimit,
                   "Stop after this many seconds and write what is done (render.time_limit)");
    app.add_option("--threads", o.threads, "Worker threads, 0 = all (render.threads)");
    app.add_option("--seed", o.seed, "Random seed (render.seed)");
    app.add_option("--width", o.width, "Image width in pixels (film.width)");
    app.add_option("--height", o.height, "Image height in pixels (film.height)");
    app.add_option("--exposure", o.exposure, "PNG exposure in stops (film.exposure)");
    app.add_option("--marcher", o.marcher,
                   "equidistant, stratified, random_offset or delta (render.marcher.method)");
    app.add_option("--step", o.step, "Marching step in voxels (render.marcher.step)");
    app.add_option("--mutations-per-pixel", o.mutationsPerPixel,
                   "mlt: mutations per pixel over all chains (render.mutations_per_pixel)");
    app.add_option("--bootstrap-samples", o.bootstrapSamples,
                   "mlt: BDPT samples that estimate b and seed the chains "
                   "(render.bootstrap_samples)");
    app.add_option("--chains", o.chains,
                   "mlt: independent Markov chains, 0 = automatic (render.chains)");
    app.add_option("--mutation-weights", o.mutationWeights,
                   "mlt: B,S,L,P weights of the bidirectional mutation and the sensor, light "
                   "and propagation perturbations (render.mutation_weights)");
    app.add_option("--dmin", o.dmin, "mlt: smallest perturbation, pixels (render.dmin)");
    app.add_option("--dmax", o.dmax,
                   "mlt: largest perturbation, pixels; 0 = 5% of width + height (render.dmax)");
    app.add_option("--set", o.sets,
                   "POINTER=VALUE: replace a value of the scene file before parsing, e.g. "
                   "--set /media/0/file=/data/smoke.vdb (VALUE is JSON, or else a string)");
    app.add_flag("-q,--quiet", o.quiet, "No progress output");
}

template <typename T>
void Require(bool ok, const std::string& flag, const T& value, const std::string& what) {
    if (ok) return;
    std::ostringstream os;
    os << "must be " << what << ", got " << value;
    throw mlt::InputError("", flag, os.str());
}

/// "B,S,L,P": four non-negative weights, B (bidirectional) positive.
mlt::MutationWeightsDesc ParseMutationWeights(const std::string& text) {
    std::vector<double> w;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        char* end = nullptr;
        double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !(v >= 0) || !std::isfinite(v))
            throw mlt::InputError("", "--mutation-weights",
                                  "expected four non-negative numbers B,S,L,P, got '" + text + "'");
        w.push_back(v);
    }
    if (w.size() != 4 || !(w[0] + w[1] + w[2] + w[3] > 0))
        throw mlt::InputError("", "--mutation-weights",
                              "expected four non-negative numbers B,S,L,P, not all zero, got '" +
                                  text + "'");
    if (!(w[0] > 0))
        throw mlt::InputError("", "--mutation-weights",
                              "B must be > 0: the perturbations alone keep a path's length and "
                              "light end, so the chains would not reach every path");
    return {w[0], w[1], w[2], w[3]};
}

/// The mlt flags override the scene file's render block.
void ApplyMltOverrides(const Options& o, mlt::RenderDesc& r) {
    if (o.mutationsPerPixel) {
        Require(*o.mutationsPerPixel > 0 && std::isfinite(*o.mutationsPerPixel),
                "--mutations-per-pixel", *o.mutationsPerPixel, "> 0");
        r.mutationsPerPixel = *o.mutationsPerPixel;
    }
    if (o.bootstrapSamples) {
        Require(*o.bootstrapSamples > 0, "--bootstrap-samples", *o.bootstrapSamples, "> 0");
        r.bootstrapSamples = *o.bootstrapSamples;
    }
    if (o.chains) {
        Require(*o.chains >= 0, "--chains", *o.chains, ">= 0");
        r.chains = *o.chains;
    }
    if (o.mutationWeights) r.mutationWeights = ParseMutationWeights(*o.mutationWeights);
    if (o.dmin) {
        Require(*o.dmin > 0 && std::isfinite(*o.dmin), "--dmin", *o.dmin, "> 0");
        r.dmin = *o.dmin;
    }
    if (o.dmax) {
        Require(*o.dmax >= 0 && std::isfinite(*o.dmax), "--dmax", *o.dmax, ">= 0");
        r.dmax = *o.dmax;
    }
    if (r.dmax > 0 && !(r.dmax > r.dmin))
        throw mlt::InputError("", o.dmax ? "--dmax" : "--dmin",
                              "dmax must be larger than dmin (or 0 for the default)");
}

/// Command-line values override the scene file's.
void ApplyOverrides(const Options& o, mlt::SceneDesc& desc) {
    mlt::RenderDesc& r = desc.render;
    if (o.integrator) r.integrator = *o.integrator;
    if (o.spp) { Require(*o.spp > 0, "--spp", *o.spp, "> 0"); r.spp = *o.spp; }
    if (o.maxDepth) {
        Require(*o.maxDepth >= 0, "--max-depth", *o.maxDepth, ">= 0");
        r.maxDepth = *o.maxDepth;
    }
    if (o.timeLimit) {
        Require(*o.timeLimit >= 0 && std::isfinite(*o.timeLimit), "--time-limit", *o.timeLimit,
                ">= 0");
        r.timeLimit = *o.timeLimit;
    }
    if (o.threads) { Require(*o.threads >= 0, "--threads", *o.threads, ">= 0"); r.threads = *o.threads; }
    if (o.seed) r.seed = *o.seed;
    if (o.marcher) {
        mlt::MarchMethod m;
        if (!mlt::ParseMarchMethod(*o.marcher, &m))
            throw mlt::InputError("", "--marcher", "unknown marcher '" + *o.marcher +
                                  "' (equidistant, stratified, random_offset, delta)");
        r.marcher.method = *o.marcher;
    }
    if (o.step) {
        Require(*o.step > 0 && std::isfinite(*o.step), "--step", *o.step, "> 0");
        r.marcher.step = *o.step;
    }
    ApplyMltOverrides(o, r);
    if (o.width) { Require(*o.width > 0, "--width", *o.width, "> 0"); desc.film.width = *o.width; }
    if (o.height) { Require(*o.height > 0, "--height", *o.height, "> 0"); desc.film.height = *o.height; }
    if (o.exposure) {
        Require(std::isfinite(*o.exposure), "--exposure", *o.exposure, "finite");
        desc.film.exposure = *o.exposure;
    }
}

void AddMetadata(const mlt::SceneDesc& desc, const mlt::RenderStats& st, int threads,
                 mlt::Image& img) {
    auto& m = img.metadata;
    m["mlt/version"] = MLT_VERSION_STRING;
    m["mlt/scene"] = desc.file;
    m["mlt/integrator"] = desc.render.integrator;
    m["mlt/seed"] = std::to_string(desc.render.seed);
    m["mlt/spp"] = std::to_string(desc.render.spp);
    m["mlt/spp_done"] = std::to_string(st.sppDone);
    m["mlt/max_depth"] = std::to_string(desc.render.maxDepth);
    if (!desc.media.empty()) {
        m["mlt/marcher"] = desc.render.marcher.method;
        m["mlt/marcher_step"] = std::to_string(desc.render.marcher.step);
    }
    m["mlt/render_time_s"] = std::to_string(st.seconds);
    m["mlt/threads"] = std::to_string(threads);
    m["mlt/rays"] = std::to_string(st.rays);
    m["mlt/bad_samples"] = std::to_string(st.badSamples);
    m["mlt/interrupted"] = st.interrupted ? "true" : "false";
    if (desc.render.integrator == "mlt") {
        const mlt::RenderDesc& r = desc.render;
        m["mlt/mutations_per_pixel"] = std::to_string(r.mutationsPerPixel);
        std::ostringstream w;
        w << r.mutationWeights.bidirectional << "," << r.mutationWeights.sensor << ","
          << r.mutationWeights.light << "," << r.mutationWeights.propagation;
        m["mlt/mutation_weights"] = w.str();
        m["mlt/dmin"] = std::to_string(r.dmin);
    }
}

/// The Metropolis statistics the integrator put in the metadata, one line each.
void PrintMltStats(const mlt::Image& img) {
    auto get = [&](const std::string& key) {
        auto it = img.metadata.find("mlt/" + key);
        return it == img.metadata.end() ? std::string("?") : it->second;
    };
    std::fprintf(stderr, "mlt: b = %s from %s bootstrap samples, %s chains, %s mutations "
                 "(%s per second), %s rejected NaN/Inf contributions\n",
                 get("b").c_str(), get("bootstrap_samples").c_str(), get("chains").c_str(),
                 get("mutations").c_str(), get("mutations_per_second").c_str(),
                 get("rejected_nan_inf").c_str());
    std::fprintf(stderr, "mlt: acceptance");
    for (const char* t : {"bidirectional", "sensor", "light", "propagation"})
        std::fprintf(stderr, " %s %s (of %s)", t, get(std::string("acceptance/") + t).c_str(),
                     get(std::string("proposed/") + t).c_str());
    std::fprintf(stderr, "\n");
}

/// Fails before rendering, not after, when an output folder is missing.
void CheckOutputFolder(const std::string& path, const std::string& flag) {
    std::filesystem::path folder = std::filesystem::path(path).parent_path();
    if (folder.empty()) folder = ".";
    if (!std::filesystem::is_directory(folder))
        throw mlt::InputError("", flag, "folder '" + folder.string() + "' does not exist");
    if (access(folder.c_str(), W_OK) != 0)
        throw mlt::InputError("", flag, "folder '" + folder.string() + "' is not writable");
}

int Run(const Options& o) {
    std::vector<mlt::SceneOverride> overrides;
    for (const std::string& s : o.sets) {
        size_t eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            throw mlt::InputError("", "--set", "expected POINTER=VALUE, got '" + s + "'");
        overrides.push_back({s.substr(0, eq), s.substr(eq + 1)});
    }
    mlt::SceneDesc desc = mlt::ParseSceneFile(o.scene, overrides);
    ApplyOverrides(o, desc);
    std::string field = o.integrator ? "--integrator" : "/render/integrator";
    auto integrator = mlt::MakeIntegrator(desc.render.integrator,
                                          o.integrator ? "" : desc.file, field);
    std::unique_ptr<const mlt::Scene> scene = mlt::Scene::Build(desc);
    std::string exrPath = o.exr.empty()
                              ? std::filesystem::path(o.scene).stem().string() + ".exr"
                              : o.exr;
    CheckOutputFolder(exrPath, "--output");
    if (!o.png.empty()) CheckOutputFolder(o.png, "--png");

    mlt::ThreadPool pool(desc.render.threads);
    mlt::app::Progress progress(o.quiet);
    mlt::RenderControl control;
    control.cancel = &gCancel;
    control.timeLimit = desc.render.timeLimit;
    control.progress = [&](double f) { progress.Update(f); };
    std::signal(SIGINT, OnInterrupt);
    mlt::RenderResult result = integrator->Render(*scene, pool, control);
    std::signal(SIGINT, SIG_DFL);
    progress.Finish();

    AddMetadata(desc, result.stats, pool.Threads(), result.image);
    mlt::WriteExr(exrPath, result.image);
    if (!o.png.empty()) mlt::WritePng(o.png, result.image, desc.film.exposure);
    const mlt::RenderStats& st = result.stats;
    if (!o.quiet)
        std::fprintf(stderr,
                     "%s: %.1f spp in %.2f s (%.2f M rays/s), %llu bad samples%s -> %s\n",
                     desc.render.integrator.c_str(), st.sppDone, st.seconds,
                     st.rays / std::max(1e-9, st.seconds) * 1e-6,
                     (unsigned long long)st.badSamples, st.interrupted ? ", interrupted" : "",
                     exrPath.c_str());
    if (!o.quiet && desc.render.integrator == "mlt") PrintMltStats(result.image);
    return gCancel ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"mlt-render: physically based rendering of scenes with participating media"};
    Options o;
    AddOptions(app, o);
    CLI11_PARSE(app, argc, argv);
    try {
        return Run(o);
    } catch (const mlt::InputError& e) {
        std::fprintf(stderr, "mlt-render: %s\n", e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mlt-render: internal error: %s\n", e.what());
    }
    return 1;
}
