// mlt-merge: combines the shard files of one render (mlt-render --shard I/N) into its
// EXR, bit for bit the image one process renders with the same scene and settings
// (docs/farm.md). Exit codes: 0 merged, 1 bad input (one line on stderr, no output).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "mlt/core/error.h"
#include "mlt/core/version.h"
#include "mlt/integrators/error_figure.h"
#include "mlt/integrators/mlt/chain_groups.h"
#include "mlt/integrators/mlt/compose.h"
#include "mlt/integrators/sample_groups.h"
#include "mlt/integrators/shard_file.h"
#include "mlt/io/exr.h"
#include "mlt/io/png.h"

namespace {

struct Shard {
    std::string path;
    mlt::ShardFile file;
    int index = 0;
};

double Number(const Shard& s, const char* key) {
    const std::string& v = s.file.Get(key, s.path);
    try {
        return std::stod(v);
    } catch (const std::exception&) {
        throw mlt::InputError(s.path, key, "'" + v + "' is not a number");
    }
}

int Int(const Shard& s, const char* key) {
    const double v = Number(s, key);
    if (v != std::floor(v) || std::abs(v) > 1e9)
        throw mlt::InputError(s.path, key,
                              "'" + s.file.Get(key, s.path) + "' is not a whole number");
    return int(v);
}

/// Every shard is of the first one's render, and each part appears once.
void CheckShards(const std::vector<Shard>& shards) {
    const Shard& a = shards.front();
    for (const Shard& b : shards) {
        if (b.file.Get("version", b.path) != mlt::Version())
            throw mlt::InputError(b.path, "version",
                                  "made by renderer version " +
                                      b.file.Get("version", b.path) + ", this is " +
                                      mlt::Version());
        for (const char* key : {"seed", "integrator", "shard_count", "render_hash"})
            if (b.file.Get(key, b.path) != a.file.Get(key, a.path))
                throw mlt::InputError(
                    b.path, key,
                    std::string(key == std::string("render_hash")
                                    ? "is of another scene or settings than "
                                    : "differs from that of ") +
                        a.path + " (" + b.file.Get(key, b.path) + " vs " +
                        a.file.Get(key, a.path) + ")");
    }
    std::map<int, std::string> seen;
    for (const Shard& s : shards) {
        auto [it, fresh] = seen.emplace(s.index, s.path);
        if (!fresh)
            throw mlt::InputError(
                s.path, "shard_index",
                "shard " + std::to_string(s.index) + " twice (also " + it->second + ")");
    }
}

/// The shards of 0 .. n - 1 not among `shards`, as "1, 4".
std::string Missing(const std::vector<Shard>& shards, int n) {
    std::string list;
    for (int i = 0; i < n; ++i)
        if (std::none_of(shards.begin(), shards.end(),
                         [&](const Shard& s) { return s.index == i; }))
            list += (list.empty() ? "" : ", ") + std::to_string(i);
    return list;
}

/// A merged image with its error figure and its samples (or mutations) per pixel.
struct Merged {
    mlt::Image image;
    mlt::ErrorFigure figure;
    double perPixel = 0;
    std::string method;
};

/// pt, bdpt: the shards' sample groups, resolved (sample_groups.h).
Merged MergePixelLoop(const std::vector<Shard>& shards) {
    auto load = [](const Shard& s) {
        return mlt::SampleGroups::Load(s.file.Part("groups", s.path), s.path);
    };
    mlt::SampleGroups groups = load(shards[0]);
    for (size_t i = 1; i < shards.size(); ++i) {
        const mlt::SampleGroups g = load(shards[i]);
        if (g.Width() != groups.Width() || g.Height() != groups.Height() ||
            g.Groups() != groups.Groups())
            throw mlt::InputError(shards[i].path, "groups",
                                  "sample groups of another size");
        groups.TakeGroups(g);
    }
    Merged m;
    m.image = groups.Resolve();
    m.image.variance = groups.Variance();
    m.figure = mlt::AssessError(m.image.pixels, m.image.variance,
                                groups.Variance(mlt::GroupHalf::Even),
                                groups.Variance(mlt::GroupHalf::Odd));
    m.perPixel = double(groups.TotalSamples()) / (double(m.image.width) * m.image.height);
    m.method = m.image.HasVariance()
                   ? "groups of samples (" + std::to_string(groups.Groups()) +
                         ", merged from shards)"
                   : "none (fewer than 2 samples in a pixel)";
    return m;
}

/// mlt: the shards' chain groups, with the direct and emission images and b of the
/// first (every shard renders them whole and alike: docs/farm.md).
Merged MergeMlt(const std::vector<Shard>& shards) {
    const Shard& a = shards[0];
    for (const Shard& s : shards)
        for (const char* key : {"mlt_b", "mlt_b_variance"})
            if (s.file.Get(key, s.path) != a.file.Get(key, a.path))
                throw mlt::InputError(
                    s.path, key,
                    "differs from that of " + a.path +
                        ": their bootstraps differ (cut short by a time limit?)");
    auto load = [](const Shard& s) {
        return mlt::ChainGroups::Load(s.file.Part("chain_groups", s.path), s.path);
    };
    mlt::ChainGroups groups = load(a);
    for (size_t i = 1; i < shards.size(); ++i) {
        const mlt::ChainGroups g = load(shards[i]);
        if (g.Groups() != groups.Groups())
            throw mlt::InputError(shards[i].path, "chain_groups",
                                  "chain groups of another count");
        groups.TakeGroups(g);
    }
    const mlt::Image direct = mlt::UnpackImage(a.file.Part("direct", a.path), a.path);
    const mlt::Image emission = mlt::UnpackImage(a.file.Part("emission", a.path), a.path);
    const bool work = a.file.Get("mlt_chains_had_work", a.path) == "true";
    Merged m;
    auto [image, figure] =
        mlt::ComposeMltImage({groups, Number(a, "mlt_b"), Number(a, "mlt_b_variance"),
                              direct, emission, work});
    m.image = std::move(image);
    m.figure = figure;
    m.perPixel = double(groups.Mutations()) / (double(m.image.width) * m.image.height);
    m.image.metadata["mlt/mutations"] = std::to_string(groups.Mutations());
    return m;
}

/// The merged image with the lowest shard's metadata and the sums of the shards'
/// statistics.
mlt::Image Merge(const std::vector<Shard>& shards, const std::string& missing) {
    const bool isMlt = shards[0].file.Get("integrator", shards[0].path) == "mlt";
    Merged merged = isMlt ? MergeMlt(shards) : MergePixelLoop(shards);
    mlt::Image img = std::move(merged.image);
    std::map<std::string, std::string> own = std::move(img.metadata);
    for (const auto& [key, value] : shards[0].file.header)
        if (key.rfind("meta/", 0) == 0) img.metadata[key.substr(5)] = value;
    for (auto& [key, value] : own) img.metadata[key] = value;
    double seconds = 0, wall = 0, rays = 0, bad = 0;
    bool interrupted = !missing.empty();
    for (const Shard& s : shards) {
        seconds += Number(s, "seconds");
        wall = std::max(wall, Number(s, "seconds"));
        rays += Number(s, "rays");
        bad += Number(s, "bad_samples");
        interrupted |= s.file.Get("interrupted", s.path) == "true";
    }
    const mlt::ErrorFigure& f = merged.figure;
    auto& m = img.metadata;
    m["mlt/spp_done"] = std::to_string(merged.perPixel);
    m["mlt/render_time_s"] = std::to_string(seconds);
    m["mlt/wall_time_s"] = std::to_string(wall);
    m["mlt/rays"] = std::to_string((unsigned long long)rays);
    m["mlt/bad_samples"] = std::to_string((unsigned long long)bad);
    m["mlt/interrupted"] = interrupted ? "true" : "false";
    m["mlt/shards"] = shards[0].file.Get("shard_count", shards[0].path);
    m["mlt/shards_merged"] = std::to_string(shards.size());
    if (!missing.empty()) m["mlt/shards_missing"] = missing;
    m.erase("mlt/threads");
    for (const char* key :
         {"error/rel_rmse", "error/rel_mse", "error/rel_rmse_bound90", "error/dof"})
        m.erase(key);
    m["error/reliable"] = f.Reliability();
    if (!merged.method.empty()) m["error/method"] = merged.method;
    if (f.valid) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", f.relRmse);
        m["error/rel_rmse"] = buf;
        std::snprintf(buf, sizeof buf, "%.6g", f.relMse);
        m["error/rel_mse"] = buf;
        std::snprintf(buf, sizeof buf, "%.6g", f.relRmseBound);
        m["error/rel_rmse_bound90"] = buf;
        std::snprintf(buf, sizeof buf, "%.4g", f.dof);
        m["error/dof"] = buf;
    }
    return img;
}

int Run(const std::string& out, const std::string& png, bool partial, double exposure,
        const std::vector<std::string>& paths) {
    std::vector<Shard> shards;
    for (const std::string& p : paths) {
        Shard s{p, mlt::ReadShardFile(p), 0};
        s.index = Int(s, "shard_index");
        shards.push_back(std::move(s));
    }
    CheckShards(shards);
    const int n = Int(shards[0], "shard_count");
    std::sort(shards.begin(), shards.end(),
              [](const Shard& a, const Shard& b) { return a.index < b.index; });
    const std::string missing = Missing(shards, n);
    if (!missing.empty() && !partial)
        throw mlt::InputError(shards[0].path, "",
                              "shard(s) " + missing + " of " + std::to_string(n) +
                                  " missing (--partial merges the others)");
    const mlt::Image img = Merge(shards, missing);
    mlt::WriteExr(out, img);
    if (!png.empty()) mlt::WritePng(png, img, float(exposure));
    std::fprintf(stderr, "mlt-merge: %zu of %d shards%s, %s spp -> %s\n", shards.size(),
                 n, missing.empty() ? "" : (" (missing " + missing + ")").c_str(),
                 img.metadata.at("mlt/spp_done").c_str(), out.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "mlt-merge: combine the shard files of one render (mlt-render --shard "
        "I/N) into its EXR, bit for bit the one-process image."};
    std::string out, png;
    std::vector<std::string> shards;
    bool partial = false;
    double exposure = 0;
    app.add_option("-o,--output", out, "Output EXR")->required();
    app.add_option("--png", png, "Also write an sRGB PNG preview here");
    app.add_option("--exposure", exposure, "PNG exposure in stops");
    app.add_flag("--partial", partial,
                 "Merge the shards given even when some are missing (the image is then "
                 "the average of the samples present; the metadata names the missing)");
    app.add_option("shards", shards, "Shard files (.mlts)")->required();
    CLI11_PARSE(app, argc, argv);
    try {
        return Run(out, png, partial, exposure, shards);
    } catch (const mlt::InputError& e) {
        std::fprintf(stderr, "mlt-merge: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mlt-merge: internal error: %s\n", e.what());
        return 2;
    }
}
