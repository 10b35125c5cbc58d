// mlt-render: renders a scene file to an EXR (and optionally a PNG preview).
// Exit codes: 0 done (or stopped by --time-limit), 1 bad input or I/O error,
// 130 interrupted by Ctrl-C, 143 by SIGTERM (the image of the work done is still
// written unless the signal came while loading, or twice: interrupt.h).
#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "interrupt.h"
#include "mlt/core/error.h"
#include "mlt/core/version.h"
#include "mlt/integrators/integrators.h"
#include "mlt/integrators/memory_estimate.h"
#include "mlt/integrators/sample_groups.h"
#include "mlt/integrators/shard_file.h"
#include "mlt/io/atomic_file.h"
#include "mlt/io/exr.h"
#include "mlt/io/metrics.h"
#include "mlt/io/png.h"
#include "mlt/scene/look_scene.h"
#include "mlt/scene/scene_parser.h"
#include "outputs.h"
#include "progress.h"

namespace {

/// A flag that sets one value of the scene: it becomes an override of `pointer`, so the
/// parser checks it by the scene file's own rules and its errors name the flag.
struct SceneFlag {
    const char* name;
    const char* pointer;
    const char* help;
    bool text;  ///< a JSON string (quoted here); else the value is JSON as typed
};

constexpr SceneFlag kSceneFlags[] = {
    {"--integrator", "/render/integrator",
     "pt, bdpt, mlt, or auto: a short pilot of each, then the best (render.integrator)",
     true},
    {"--sampler", "/render/sampler",
     "pt, bdpt: sobol (Owen-scrambled Sobol points, the default) or independent (a "
     "random stream per sample) (render.sampler)",
     true},
    {"--spp", "/render/spp", "Samples per pixel (render.spp)", false},
    {"--max-depth", "/render/max_depth", "Maximum scattering events (render.max_depth)",
     false},
    {"--time-limit", "/render/time_limit",
     "Stop after this many seconds and write what is done (render.time_limit)", false},
    {"--target-error", "/render/target_error",
     "Stop once the estimated relative RMSE is at most this (render.target_error); "
     "without --spp (mlt: --mutations-per-pixel) there is no sample cap",
     false},
    {"--threads", "/render/threads", "Worker threads, 0 = all (render.threads)", false},
    {"--seed", "/render/seed", "Random seed (render.seed)", false},
    {"--width", "/film/width", "Image width in pixels (film.width)", false},
    {"--height", "/film/height", "Image height in pixels (film.height)", false},
    {"--exposure", "/film/exposure", "PNG exposure in stops (film.exposure)", false},
    {"--marcher", "/render/marcher/method",
     "equidistant, stratified, random_offset or delta (render.marcher.method)", true},
    {"--step", "/render/marcher/step", "Marching step in voxels (render.marcher.step)",
     false},
    {"--mutations-per-pixel", "/render/mutations_per_pixel",
     "mlt: mutations per pixel over all chains (render.mutations_per_pixel)", false},
    {"--bootstrap-samples", "/render/bootstrap_samples",
     "mlt: BDPT samples that estimate b and seed the chains (render.bootstrap_samples)",
     false},
    {"--chains", "/render/chains",
     "mlt: independent Markov chains, 0 = automatic (render.chains)", false},
    {"--mutation-weights", "/render/mutation_weights",
     "mlt: comma-separated weights of the mutations, in the order of "
     "render.mutation_weights "
     "in docs/scene-format.md (bidirectional,sensor,light,propagation)",
     false},
    {"--dmin", "/render/dmin", "mlt: smallest perturbation, pixels (render.dmin)", false},
    {"--max-memory", "/render/max_memory",
     "Refuse a render estimated to need more than this many MB (render.max_memory; 0 = "
     "the memory available)",
     false},
    {"--dmax", "/render/dmax",
     "mlt: largest perturbation, pixels; 0 = 5% of width + height (render.dmax)", false},
    {"--frames", "/render/frames",
     "Render frames A to B (every STEP-th): A-B[:STEP]; strings of the scene and the "
     "output names may hold {frame} or {frame:04} (render.frames)",
     true},
};
constexpr size_t kSceneFlagCount = sizeof kSceneFlags / sizeof kSceneFlags[0];

struct Options {
    std::vector<std::string> scenes;
    std::string exr, png;
    std::array<std::optional<std::string>, kSceneFlagCount> flags;
    std::vector<std::string> sets;
    std::string shard;             ///< "I/N", empty = the whole render
    std::string look, printScene;  ///< --look FILE.vdb, --print-scene FILE.json
    bool quiet = false, force = false, resume = false;
};

void AddOptions(CLI::App& app, Options& o) {
    app.add_option("scene", o.scenes,
                   "Scene files (JSON, see docs/scene-format.md); several are a batch");
    app.add_option("--look", o.look,
                   "FILE.vdb: render a .vdb with no scene file: camera framed on its "
                   "grids, sun, sky and ground, density scaled from its values "
                   "(README.md); 30 s at 480 x 320 unless --spp or --time-limit");
    app.add_option("--print-scene", o.printScene,
                   "With --look: also write the scene it renders here (JSON, to edit and "
                   "render again)");
    app.add_option(
        "-o,--output", o.exr,
        "Output EXR (default: <scene name>.exr, or <scene name>.{frame:04}.exr "
        "for frames)");
    app.add_flag("--force", o.force,
                 "Render frames even when their image exists, is complete and was made "
                 "from the same scene, settings and version");
    app.add_option("--png", o.png, "Also write an sRGB PNG preview here");
    app.add_flag("--resume", o.resume,
                 "Continue the render that a Ctrl-C or time limit stopped, from the "
                 "checkpoint beside its output (<output>.ckpt; pt, bdpt, mlt): the image "
                 "is then the uninterrupted render's, bit for bit");
    app.add_option("--shard", o.shard,
                   "I/N: render part I (0 to N-1) of N of the render (N at most 8) into "
                   "a shard file (default <scene name>.shard-I-of-N.mlts) for mlt-merge "
                   "(docs/farm.md)");
    for (size_t i = 0; i < kSceneFlagCount; ++i)
        app.add_option(kSceneFlags[i].name, o.flags[i], kSceneFlags[i].help);
    app.add_option(
        "--set", o.sets,
        "POINTER=VALUE: replace a value of the scene file before parsing, e.g. "
        "--set /media/0/file=/data/smoke.vdb (VALUE is JSON, or else a string)");
    app.add_flag("-q,--quiet", o.quiet, "No progress output");
}

/// "B,S,L,P" (one number per row of kMutationKinds) as the JSON object of
/// render.mutation_weights; the parser checks the values.
std::string MutationWeightsJson(const std::string& text) {
    std::ostringstream json;
    std::stringstream ss(text);
    std::string item;
    size_t i = 0;
    json << "{";
    for (; std::getline(ss, item, ','); ++i) {
        char* end = nullptr;
        double v = std::strtod(item.c_str(), &end);
        if (i >= mlt::kMutationKinds.size() || item.empty() || *end != '\0' ||
            !std::isfinite(v))
            break;
        char number[32];
        std::snprintf(number, sizeof number, "%.17g", v);
        json << (i ? ", " : "") << '"' << mlt::kMutationKinds[i].name << "\": " << number;
    }
    if (i != mlt::kMutationKinds.size() || ss.good() || text.empty() ||
        text.back() == ',')
        throw mlt::InputError("", "--mutation-weights",
                              "expected " + std::to_string(mlt::kMutationKinds.size()) +
                                  " comma-separated numbers, got '" + text + "'");
    json << "}";
    return json.str();
}

/// A JSON string literal holding `text`.
std::string JsonString(const std::string& text) {
    std::string s = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') s += '\\';
        if (static_cast<unsigned char>(c) < 0x20) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\u%04x", c);
            s += esc;
            continue;
        }
        s += c;
    }
    return s + "\"";
}

/// --set values first, then the flags (which win), in the order of kSceneFlags.
std::vector<mlt::SceneOverride> Overrides(const Options& o) {
    std::vector<mlt::SceneOverride> overrides;
    for (const std::string& s : o.sets) {
        size_t eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            throw mlt::InputError("", "--set", "expected POINTER=VALUE, got '" + s + "'");
        overrides.push_back({s.substr(0, eq), s.substr(eq + 1), ""});
    }
    for (size_t i = 0; i < kSceneFlagCount; ++i) {
        if (!o.flags[i]) continue;
        const SceneFlag& f = kSceneFlags[i];
        std::string value = f.text ? JsonString(*o.flags[i])
                            : std::string(f.name) == "--mutation-weights"
                                ? MutationWeightsJson(*o.flags[i])
                                : *o.flags[i];
        overrides.push_back({f.pointer, value, f.name});
    }
    return overrides;
}

/// "error/rel_rmse" and "error/rel_mse": the image's own estimate of its error, from
/// its variance layer (docs/accuracy.md; none without the layer: "error/method", set
/// by the integrator, says why), "error/reliable" whether it can be trusted,
/// "error/rel_rmse_bound90" its 90% upper bound (what --target-error stops on) from
/// "error/dof", its effective degrees of freedom.
void AddErrorMetadata(const mlt::RenderStats& st, double target, mlt::Image& img) {
    img.metadata["error/reliable"] = st.error.Reliability();
    if (target > 0) img.metadata["error/target"] = std::to_string(target);
    img.metadata["mlt/stopped_by"] = mlt::ToString(st.stoppedBy);
    if (!st.error.valid) return;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", st.error.relRmse);
    img.metadata["error/rel_rmse"] = buf;
    std::snprintf(buf, sizeof buf, "%.6g", st.error.relMse);
    img.metadata["error/rel_mse"] = buf;
    std::snprintf(buf, sizeof buf, "%.6g", st.error.relRmseBound);
    img.metadata["error/rel_rmse_bound90"] = buf;
    std::snprintf(buf, sizeof buf, "%.4g", st.error.dof);
    img.metadata["error/dof"] = buf;
}

/// ", est. rel. RMSE 0.042" for the stats line ("(unreliable)" after it when it is),
/// or ", no error estimate".
std::string ErrorNote(const mlt::Image& img) {
    auto it = img.metadata.find("error/rel_rmse");
    if (it == img.metadata.end()) return ", no error estimate";
    auto r = img.metadata.find("error/reliable");
    const bool reliable = r != img.metadata.end() && r->second == "yes";
    return ", est. rel. RMSE " + it->second + (reliable ? "" : " (unreliable)");
}

/// ", stopped by the target error" etc. for the stats line; nothing when the render
/// took what it was asked for.
std::string StopNote(const mlt::RenderStats& st, const mlt::RenderDesc& rd) {
    const bool mlt = rd.integrator == "mlt";
    switch (st.stoppedBy) {
        case mlt::StopReason::Done:
            if (!(rd.targetError > 0)) return "";
            return std::string(", stopped by the ") +
                   (mlt ? "mutations_per_pixel" : "spp") + " cap before the target error";
        case mlt::StopReason::TargetError:
            return ", target error reached";
        case mlt::StopReason::TimeLimit:
            return ", stopped by the time limit";
        case mlt::StopReason::Cancelled:
            return ", interrupted";
    }
    return "";
}

void AddMetadata(const mlt::SceneDesc& desc, const mlt::RenderStats& st, int threads,
                 mlt::Image& img) {
    AddErrorMetadata(st, desc.render.targetError, img);
    auto& m = img.metadata;
    m["mlt/version"] = mlt::Version();
    m["mlt/scene"] = desc.file;
    m["mlt/input_hash"] = desc.hash;
    if (desc.frame) m["mlt/frame"] = std::to_string(*desc.frame);
    m["mlt/integrator"] = desc.render.integrator;
    m["mlt/seed"] = std::to_string(desc.render.seed);
    const auto used = m.find("auto/choice");
    if ((used == m.end() ? desc.render.integrator : used->second) != "mlt")
        m["mlt/sampler"] = desc.render.sampler;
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
    auto choice = m.find("auto/choice");
    if ((choice == m.end() ? desc.render.integrator : choice->second) == "mlt") {
        const mlt::RenderDesc& r = desc.render;
        m["mlt/mutations_per_pixel"] = std::to_string(r.mutationsPerPixel);
        std::ostringstream w;
        for (const mlt::MutationKind& k : mlt::kMutationKinds)
            w << (k.type == mlt::MutationType(0) ? "" : ",")
              << r.mutationWeights[size_t(k.type)];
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
    std::fprintf(stderr,
                 "mlt: b = %s from %s bootstrap samples, %s chains, %s mutations "
                 "(%s per second), %s rejected NaN/Inf contributions\n",
                 get("b").c_str(), get("bootstrap_samples").c_str(),
                 get("chains").c_str(), get("mutations").c_str(),
                 get("mutations_per_second").c_str(), get("rejected_nan_inf").c_str());
    std::fprintf(stderr, "mlt: acceptance");
    for (const mlt::MutationKind& k : mlt::kMutationKinds)
        std::fprintf(stderr, " %s %s (of %s)", k.name,
                     get(std::string("acceptance/") + k.name).c_str(),
                     get(std::string("proposed/") + k.name).c_str());
    std::fprintf(stderr, "\n");
}

/// The pilots of `auto` (auto_select.h) and its choice, one line each.
void PrintAutoPilots(const mlt::Image& img) {
    for (const auto& [key, value] : img.metadata)
        if (key.rfind("auto/pilot/", 0) == 0)
            std::fprintf(stderr, "auto: pilot %s: %s\n", key.substr(11).c_str(),
                         value.c_str());
    std::fprintf(stderr, "auto: chose %s\n", img.metadata.at("auto/choice").c_str());
}

/// One image to make: a scene file, maybe a frame of it, and where it goes.
struct Job {
    std::string scene;  ///< its file, or the label of `text`
    std::optional<int> frame;
    std::string exr, png;
    std::string text = {};        ///< the scene's JSON when it is not read from a file
    std::string printScene = {};  ///< where to write the scene as rendered (--look)
};

/// The scene of `job`, from its file or its text.
mlt::SceneDesc ParseJob(const Job& job,
                        const std::vector<mlt::SceneOverride>& overrides) {
    if (job.text.empty()) return mlt::ParseSceneFile(job.scene, overrides, job.frame);
    return mlt::ParseSceneString(job.text, job.scene, "", overrides, job.frame);
}

/// Writes the scene of `job` with the overrides applied to job.printScene, atomically.
void PrintScene(const Job& job, const std::vector<mlt::SceneOverride>& overrides) {
    const std::string text = mlt::ApplySceneOverrides(job.text, job.scene, overrides);
    mlt::WriteFileAtomically(job.printScene, [&](const std::string& tmp) {
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        const bool ok = f && std::fwrite(text.data(), 1, text.size(), f) == text.size();
        if ((f && std::fclose(f) != 0) || !ok)
            throw mlt::InputError(job.printScene, "--print-scene",
                                  "cannot write the scene");
    });
}

/// Whether `exr` is a complete image (or `shard` file) of the scene `desc` describes
/// (same hash, not interrupted), so that a batch rerun may skip it.
bool AlreadyRendered(const std::string& exr, const mlt::SceneDesc& desc, bool shard) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(exr, ec)) return false;
    try {
        if (shard) {
            const mlt::ShardFile f = mlt::ReadShardFile(exr);
            auto it = f.header.find("meta/mlt/input_hash");
            return it != f.header.end() && it->second == desc.hash &&
                   f.header.at("interrupted") == "false";
        }
        const mlt::Image img = mlt::ReadExr(exr);
        auto get = [&](const char* key) {
            auto it = img.metadata.find(key);
            return it == img.metadata.end() ? std::string() : it->second;
        };
        return get("mlt/input_hash") == desc.hash && get("mlt/interrupted") == "false";
    } catch (const mlt::InputError&) {
        return false;  // unreadable: render it again
    }
}

/// The shard of `--shard I/N`; the whole render when not given.
mlt::Shard ParseShard(const std::string& text) {
    mlt::Shard shard;
    if (text.empty()) return shard;
    int i = -1, n = 0, used = 0;
    if (std::sscanf(text.c_str(), "%d/%d%n", &i, &n, &used) != 2 ||
        used != int(text.size()) || n < 1 || i < 0 || i >= n)
        throw mlt::InputError("", "--shard",
                              "'" + text + "' is not I/N with 0 <= I < N (e.g. 0/4)");
    shard.index = i;
    shard.count = n;
    return shard;
}

/// The rules a sharded render must keep (docs/farm.md), checked before any work.
void CheckShard(const mlt::Shard& shard, const mlt::SceneDesc& desc) {
    const mlt::RenderDesc& r = desc.render;
    if (r.integrator != "pt" && r.integrator != "bdpt" && r.integrator != "mlt")
        throw mlt::InputError(desc.file, "--shard",
                              "shards are made by pt, bdpt and mlt, not by " +
                                  r.integrator + " (name the integrator)");
    if (r.targetError > 0)
        throw mlt::InputError(desc.file, "--shard",
                              "a shard cannot stop on a target error (the error is the "
                              "merged image's): drop render.target_error");
    // mlt: chain groups, min(8, chains) (at least 16 chains unless render.chains).
    const bool mlt = r.integrator == "mlt";
    const int groups = std::min(mlt ? (r.chains > 0 ? r.chains : 16) : r.spp,
                                mlt::SampleGroups::kMaxGroups);
    if (shard.count > groups)
        throw mlt::InputError(
            desc.file, "--shard",
            "N = " + std::to_string(shard.count) + " is more than the " +
                std::to_string(groups) +
                (mlt ? " chain groups of the render (at most 8, at most render.chains)"
                     : " sample groups of the render (at most 8, at most spp)"));
}

/// The shard file of a render: its groups, what render it belongs to, its statistics
/// and the image metadata.
void WriteShard(const std::string& path, const mlt::Shard& shard,
                const mlt::SceneDesc& desc, const mlt::RenderResult& result) {
    mlt::ShardFile f;
    auto& h = f.header;
    h["version"] = mlt::Version();
    h["render_hash"] = desc.renderHash;
    h["scene"] = desc.file;
    h["integrator"] = desc.render.integrator;
    h["seed"] = std::to_string(desc.render.seed);
    h["shard_index"] = std::to_string(shard.index);
    h["shard_count"] = std::to_string(shard.count);
    h["samples"] = std::to_string(result.stats.samples);
    h["rays"] = std::to_string(result.stats.rays);
    h["bad_samples"] = std::to_string(result.stats.badSamples);
    h["seconds"] = std::to_string(result.stats.seconds);
    h["interrupted"] = result.stats.interrupted ? "true" : "false";
    for (const auto& [key, value] : result.image.metadata) h["meta/" + key] = value;
    for (const auto& [key, value] : result.shard.header) h[key] = value;
    f.parts = result.shard.parts;
    mlt::WriteShardFile(path, f);
}

/// The checkpoint beside an output (docs/farm.md).
std::string CheckpointPath(const std::string& output) { return output + ".ckpt"; }

/// Whether the integrator `desc` names can checkpoint its render (not auto, whose
/// choice depends on timing).
bool Checkpoints(const mlt::SceneDesc& desc) {
    const std::string& i = desc.render.integrator;
    return i == "pt" || i == "bdpt" || i == "mlt";
}

/// With --resume, the checkpoint of this render if there is one; InputError naming the
/// checkpoint when it is of another render.
std::optional<mlt::RenderState> ReadCheckpoint(const std::string& output,
                                               const mlt::SceneDesc& desc,
                                               const std::string& shard) {
    const std::string path = CheckpointPath(output);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return std::nullopt;
    if (!Checkpoints(desc))
        throw mlt::InputError(desc.file, "--resume",
                              desc.render.integrator +
                                  " renders cannot resume yet (pt and "
                                  "bdpt can)");
    const mlt::ShardFile f = mlt::ReadShardFile(path);
    const std::pair<const char*, std::string> expect[] = {
        {"kind", "checkpoint"},
        {"version", mlt::Version()},
        {"render_hash", desc.renderHash},
        {"integrator", desc.render.integrator},
        {"shard", shard}};
    for (const auto& [key, value] : expect)
        if (f.Get(key, path) != value)
            throw mlt::InputError(path, key,
                                  "the checkpoint is of another render ('" +
                                      f.Get(key, path) + "', this render: '" + value +
                                      "'): nothing was overwritten");
    mlt::RenderState state;
    for (const auto& [key, value] : f.header)
        if (key.rfind("state/", 0) == 0) state.header[key.substr(6)] = value;
    state.parts = f.parts;
    return state;
}

/// Writes `state` (a stopped render's) beside `output`, atomically.
void WriteCheckpoint(const std::string& output, const mlt::SceneDesc& desc,
                     const std::string& shard, const mlt::RenderState& state) {
    mlt::ShardFile f;
    f.header = {{"kind", "checkpoint"},
                {"version", mlt::Version()},
                {"render_hash", desc.renderHash},
                {"integrator", desc.render.integrator},
                {"shard", shard},
                {"scene", desc.file}};
    for (const auto& [key, value] : state.header) f.header["state/" + key] = value;
    f.parts = state.parts;
    mlt::WriteShardFile(CheckpointPath(output), f);
}

/// Renders one job; false when it was skipped (already rendered). `surfaces`, when
/// given, are the previous job's shapes and ray caster, shared when this job's shapes
/// are the same (frames that differ only in media), and become this job's.
bool RenderJob(const Options& o, const std::vector<mlt::SceneOverride>& overrides,
               const Job& job, std::shared_ptr<const mlt::Surfaces>* surfaces = nullptr) {
    mlt::SceneDesc desc = ParseJob(job, overrides);
    if (!job.frame && !desc.framePlaceholder.empty())
        throw mlt::InputError(desc.file, desc.framePlaceholder,
                              "holds a frame placeholder: give the frames to render "
                              "(--frames A-B or render.frames)");
    const mlt::Shard shard = ParseShard(o.shard);
    if (!o.shard.empty()) CheckShard(shard, desc);
    if (job.frame && !o.force && AlreadyRendered(job.exr, desc, !o.shard.empty()))
        return false;
    try {
        mlt::CheckRenderMemory(desc);
    } catch (const mlt::InputError& e) {
        throw mlt::NamingFlag(e, desc.file, overrides);
    }
    auto integrator =
        mlt::MakeIntegrator(desc.render.integrator, desc.file, "/render/integrator");
    std::vector<mlt::app::OutputFile> outputs = {{job.exr, "--output"}};
    if (Checkpoints(desc)) outputs.push_back({CheckpointPath(job.exr), "--output"});
    if (!job.png.empty()) outputs.push_back({job.png, "--png"});
    if (!job.printScene.empty()) outputs.push_back({job.printScene, "--print-scene"});
    mlt::app::CheckOutputs(outputs, desc);
    std::optional<mlt::RenderState> resume;
    if (o.resume) resume = ReadCheckpoint(job.exr, desc, o.shard);
    mlt::app::SetPhase(mlt::app::Phase::Loading);
    // Other shapes: the old ray caster goes before the new one is built.
    if (surfaces && *surfaces && (*surfaces)->hash != desc.surfaceHash) surfaces->reset();
    const auto buildStart = std::chrono::steady_clock::now();
    std::unique_ptr<const mlt::Scene> scene =
        mlt::Scene::Build(desc, surfaces ? *surfaces : nullptr);
    const double buildSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - buildStart)
            .count();
    const bool reused = surfaces && *surfaces == scene->SharedSurfaces();
    if (!job.printScene.empty()) PrintScene(job, overrides);
    if (surfaces) *surfaces = scene->SharedSurfaces();

    mlt::ThreadPool pool(desc.render.threads);
    mlt::app::Progress progress(o.quiet);
    mlt::RenderControl control;
    control.cancel = &mlt::app::CancelFlag();
    control.timeLimit = desc.render.timeLimit;
    control.shard = shard;
    control.shard.active = !o.shard.empty();
    control.checkpoint = Checkpoints(desc);
    if (resume) control.resume = &*resume;
    control.progress = [&](double f) { progress.Update(f); };
    control.error = [&](const mlt::ErrorFigure& f) {
        progress.SetError(f.relRmse, f.reliable);
    };
    mlt::app::SetPhase(mlt::app::Phase::Rendering);
    mlt::RenderResult result = integrator->Render(*scene, pool, control);
    progress.Finish();

    mlt::app::SetPhase(mlt::app::Phase::Writing);
    AddMetadata(desc, result.stats, pool.Threads(), result.image);
    result.image.metadata["mlt/scene_build_time_s"] = std::to_string(buildSeconds);
    result.image.metadata["mlt/surfaces_reused"] = reused ? "true" : "false";
    if (!o.shard.empty()) {
        WriteShard(job.exr, shard, desc, result);
    } else {
        mlt::WriteExr(job.exr, result.image);
        if (!job.png.empty()) mlt::WritePng(job.png, result.image, desc.film.exposure);
    }
    // The checkpoint after the image: a crash between the two leaves the old one, which
    // still resumes to the same image.
    std::error_code ec;
    if (!result.checkpoint.Empty())
        WriteCheckpoint(job.exr, desc, o.shard, result.checkpoint);
    else if (Checkpoints(desc))
        std::filesystem::remove(CheckpointPath(job.exr), ec);
    const mlt::RenderStats& st = result.stats;
    std::string used = desc.render.integrator;
    if (auto it = result.image.metadata.find("auto/choice");
        it != result.image.metadata.end())
        used = it->second;
    if (!o.quiet && used != desc.render.integrator) PrintAutoPilots(result.image);
    if (!o.quiet)
        std::fprintf(
            stderr,
            "%s: %.1f spp in %.2f s (%.2f M rays/s), %llu bad samples%s%s -> %s\n",
            used.c_str(), st.sppDone, st.seconds,
            st.rays / std::max(1e-9, st.seconds) * 1e-6,
            (unsigned long long)st.badSamples, ErrorNote(result.image).c_str(),
            StopNote(st, desc.render).c_str(), job.exr.c_str());
    if (!o.quiet && used == "mlt") PrintMltStats(result.image);
    return true;
}

/// `name` for frame `frame`: its placeholders replaced, the flag named on a bad one.
std::string FrameName(const std::string& name, int frame, const char* flag) {
    std::optional<std::string> s = mlt::SubstituteFrame(name, frame);
    if (!s)
        throw mlt::InputError("", flag,
                              "bad frame placeholder in '" + name +
                                  "': write {frame} or {frame:0N}, N from 1 to 9");
    return *s;
}

/// The jobs of one scene file: one image, or one per frame of render.frames.
std::vector<Job> JobsOf(const Options& o,
                        const std::vector<mlt::SceneOverride>& overrides,
                        const std::string& scene, bool batch) {
    const mlt::SceneDesc desc = mlt::ParseSceneFile(scene, overrides);
    const std::string stem = std::filesystem::path(scene).stem().string();
    std::string ext = ".exr";
    if (!o.shard.empty()) {
        const mlt::Shard shard = ParseShard(o.shard);
        ext = ".shard-" + std::to_string(shard.index) + "-of-" +
              std::to_string(shard.count) + ".mlts";
    }
    if (!desc.render.frames)
        return {{scene, std::nullopt, o.exr.empty() ? stem + ext : o.exr, o.png}};
    const std::vector<int> frames = mlt::FrameNumbers(*desc.render.frames);
    const std::string exr = o.exr.empty() ? stem + ".{frame:04}" + ext : o.exr;
    for (const auto& [name, flag] : {std::pair(exr, "--output"), {o.png, "--png"}})
        if ((frames.size() > 1 || batch) && !name.empty() &&
            !mlt::HasFramePlaceholder(name))
            throw mlt::InputError("", flag,
                                  "'" + name +
                                      "' names one file for several frames: "
                                      "put {frame} or {frame:04} in it");
    std::vector<Job> jobs;
    for (int f : frames)
        jobs.push_back({scene, f, FrameName(exr, f, "--output"),
                        o.png.empty() ? "" : FrameName(o.png, f, "--png")});
    return jobs;
}

/// One line of a batch's summary.
struct BatchRow {
    std::string what;    ///< scene, and frame
    std::string status;  ///< done | skipped | failed
    double seconds = 0;
};

std::string JobName(const Job& job) {
    return job.frame ? job.scene + " frame " + std::to_string(*job.frame) : job.scene;
}

/// Runs `job`, reporting its error, if any, in one line; a failure does not stop the
/// batch.
BatchRow RunBatchJob(const Options& o, const std::vector<mlt::SceneOverride>& overrides,
                     const Job& job, std::shared_ptr<const mlt::Surfaces>* surfaces) {
    const auto start = std::chrono::steady_clock::now();
    BatchRow row{JobName(job), "failed", 0};
    try {
        row.status = RenderJob(o, overrides, job, surfaces) ? "done" : "skipped";
    } catch (const mlt::InputError& e) {
        std::fprintf(stderr, "mlt-render: %s\n", e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mlt-render: internal error: %s\n", e.what());
    }
    row.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return row;
}

/// Every frame of every scene, then a summary; exit 1 if any failed.
int RunBatch(const Options& o, const std::vector<mlt::SceneOverride>& overrides) {
    std::vector<BatchRow> rows;
    std::shared_ptr<const mlt::Surfaces> surfaces;  // the last frame's, for the next
    for (const std::string& scene : o.scenes) {
        std::vector<Job> jobs;
        try {
            jobs = JobsOf(o, overrides, scene, o.scenes.size() > 1);
        } catch (const mlt::InputError& e) {
            std::fprintf(stderr, "mlt-render: %s\n", e.what());
            rows.push_back({scene, "failed", 0});
        }
        for (const Job& job : jobs) {
            if (mlt::app::CancelFlag()) break;
            rows.push_back(RunBatchJob(o, overrides, job, &surfaces));
        }
    }
    int done = 0, skipped = 0, failed = 0;
    for (const BatchRow& r : rows)
        (r.status == "done" ? done : r.status == "skipped" ? skipped : failed) += 1;
    std::fprintf(stderr, "batch: %d done, %d skipped, %d failed\n", done, skipped,
                 failed);
    for (const BatchRow& r : rows)
        std::fprintf(stderr, "  %s: %s (%.2f s)\n", r.what.c_str(), r.status.c_str(),
                     r.seconds);
    const int interrupted = mlt::app::InterruptExitCode();
    return interrupted ? interrupted : failed ? 1 : 0;
}

/// The flag `name`'s value when it was given.
const std::optional<std::string>& Flag(const Options& o, const std::string& name) {
    for (size_t i = 0; i < kSceneFlagCount; ++i)
        if (kSceneFlags[i].name == name) return o.flags[i];
    static const std::optional<std::string> none;
    return none;
}

/// --look: the scene of a .vdb (look_scene.h), rendered as one job. The summary goes
/// to stdout, notes (a level set) to stderr.
int RunLook(const Options& o, const std::vector<mlt::SceneOverride>& overrides) {
    if (Flag(o, "--frames"))
        throw mlt::InputError("", "--frames",
                              "a --look render is one image (see --help)");
    mlt::LookOptions options;
    if (const auto& w = Flag(o, "--width"); w && std::atoi(w->c_str()) > 0) {
        options.width = std::atoi(w->c_str());
        options.height = std::max(1, int(std::lround(options.width * 2.0 / 3)));
    }
    for (const char* budget :
         {"--spp", "--time-limit", "--target-error", "--mutations-per-pixel"})
        if (Flag(o, budget)) options.timeLimit = 0;
    const mlt::LookScene look =
        mlt::MakeLookScene(o.look, mlt::ReadLookGrids(o.look), options);
    for (const std::string& note : look.notes)
        std::fprintf(stderr, "mlt-render: note: %s\n", note.c_str());
    std::printf("%s\n", look.summary.c_str());
    std::fflush(stdout);
    std::string exr = o.exr;
    if (exr.empty()) {
        exr = std::filesystem::path(o.look).stem().string();
        const mlt::Shard shard = ParseShard(o.shard);
        exr += o.shard.empty() ? ".exr"
                               : ".shard-" + std::to_string(shard.index) + "-of-" +
                                     std::to_string(shard.count) + ".mlts";
    }
    RenderJob(o, overrides,
              {"--look " + o.look, std::nullopt, exr, o.png, look.json, o.printScene});
    return mlt::app::InterruptExitCode();
}

int Run(const Options& o) {
    const std::vector<mlt::SceneOverride> overrides = Overrides(o);
    if (!o.look.empty() && !o.scenes.empty())
        throw mlt::InputError(
            "", "--look", "give a scene file or --look FILE.vdb, not both (see --help)");
    if (!o.printScene.empty() && o.look.empty())
        throw mlt::InputError(
            "", "--print-scene",
            "writes the scene of --look FILE.vdb; give --look (see --help)");
    if (!o.look.empty()) return RunLook(o, overrides);
    if (o.scenes.empty())
        throw mlt::InputError("", "scene",
                              "give a scene file (or --look FILE.vdb) (see --help)");
    if (o.scenes.size() > 1 && (!o.exr.empty() || !o.png.empty()))
        throw mlt::InputError("", o.exr.empty() ? "--png" : "--output",
                              "names one file, but several scenes are given (each "
                              "gets <scene name>.exr)");
    if (o.scenes.size() == 1) {
        std::vector<Job> jobs = JobsOf(o, overrides, o.scenes[0], false);
        if (jobs.size() == 1 && !jobs[0].frame) {
            RenderJob(o, overrides, jobs[0]);  // one image: errors end the run
            return mlt::app::InterruptExitCode();
        }
    }
    return RunBatch(o, overrides);
}

}  // namespace

int main(int argc, char** argv) {
    mlt::app::InstallInterruptHandlers();
    CLI::App app{
        "mlt-render: physically based rendering of scenes with participating media"};
    Options o;
    AddOptions(app, o);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help
        // Command-line errors as every other input error: one line, exit code 1.
        std::fprintf(stderr, "mlt-render: %s (see --help)\n", e.what());
        return 1;
    }
    try {
        return Run(o);
    } catch (const mlt::InputError& e) {
        std::fprintf(stderr, "mlt-render: %s\n", e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mlt-render: internal error: %s\n", e.what());
    }
    return 1;
}
