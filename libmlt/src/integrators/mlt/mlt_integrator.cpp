#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "mlt/core/error.h"
#include "mlt/integrators/mlt.h"
#include "mlt/integrators/mlt/bootstrap.h"
#include "mlt/integrators/mlt/chain.h"
#include "mlt/integrators/mlt/chain_groups.h"
#include "mlt/integrators/mlt/compose.h"
#include "mlt/integrators/mlt/direct.h"
#include "mlt/integrators/mlt/medium_emission.h"
#include "mlt/integrators/mlt/mlt_state.h"
#include "mlt/integrators/shard_file.h"
#include "mlt/integrators/stop.h"
#include "mlt/io/metrics.h"

namespace mlt {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
}

constexpr uint64_t kChainTag = 0x6d6c742d63686e73ULL;  // "mlt-chns"
/// The checkpoint part of a render stopped before its chains ran (Render).
constexpr const char* kStartupPart = "startup";

MltSettings MakeSettings(const Scene& scene) {
    const RenderDesc& rd = scene.Render();
    const Camera& c = scene.GetCamera();
    MltSettings s;
    s.maxVertices = rd.maxDepth + 2;
    s.dmin = rd.dmin;
    s.dmax = rd.dmax > 0 ? rd.dmax : 0.05f * float(c.Width() + c.Height());
    s.dmax = std::max(s.dmax, 2 * s.dmin);
    return s;
}

/// The number of chains: the scene's, or enough to keep every thread busy and each
/// chain a few thousand mutations long. Never depends on the thread count.
int ChainCount(const RenderDesc& rd, uint64_t mutations) {
    if (rd.chains > 0) return int(std::min<uint64_t>(uint64_t(rd.chains), mutations));
    uint64_t n = std::clamp<uint64_t>(mutations / 4096, 16, 1024);
    return int(std::max<uint64_t>(1, std::min(n, mutations)));
}

struct ChainOutcome {
    std::unique_ptr<SplatBuffer> splats;
    ChainStats stats;
};

/// The inputs every chain task shares.
struct ChainJob {
    const MltContext& ctx;
    const MutationSet& mutations;
    const Bootstrap& bootstrap;
    uint64_t seed;
    uint64_t total;  // mutations over all chains
    int chains;
    const Stop& stop;
    std::atomic<uint64_t>* done;
    const RenderControl* control;
    bool uncapped;  // chains run until the stop or the target error
    Shard shard;    // only the chains of its groups run
    /// Called after each whole round has been added (under RunChains' lock); true
    /// ends the render there (the target error is reached).
    std::function<bool()> roundEnd;
    std::atomic<bool> reached{false};  // roundEnd said so: nothing more is added
    double progressTotal = 0;          // the mutations of the chains that run
    bool wholeSegments = false;        // a stop waits for the segments running (resume)

    bool Stopping() const { return stop() || reached.load(std::memory_order_relaxed); }
};

/// Mutations per chain per round: every chain advances by this much before any goes
/// further, so a time limit stops all chains at about the same length (the image then
/// has every chain's light, not a few long chains'), and a round's splat buffers stay
/// small lists (at most 2 splats per mutation).
constexpr uint64_t kRoundMutations = 4096;

/// Chain c's mutations in all.
uint64_t Share(const ChainJob& job, int c) {
    if (job.uncapped) return std::numeric_limits<uint64_t>::max() / 2;
    return job.total / uint64_t(job.chains) +
           (uint64_t(c) < job.total % uint64_t(job.chains) ? 1 : 0);
}

/// A chain between rounds: empty until its first round draws its start from the pool.
struct ChainSlot {
    std::unique_ptr<Chain> chain;
    uint64_t done = 0;  ///< mutations run
    bool dead = false;  ///< no start path (cannot happen for a pool sample)
};

/// The states of `slots` for a checkpoint, and back (mlt_state.h).
std::vector<ChainState> SlotStates(const std::vector<ChainSlot>& slots) {
    std::vector<ChainState> states(slots.size());
    for (size_t c = 0; c < slots.size(); ++c) {
        states[c].dead = slots[c].dead;
        states[c].done = slots[c].done;
        if (slots[c].chain) {
            states[c].started = true;
            states[c].path = slots[c].chain->Current();
            states[c].rng = slots[c].chain->Random();
        }
    }
    return states;
}

void RestoreSlots(std::vector<ChainState> states, const MltContext& ctx,
                  const MutationSet& mutations, std::vector<ChainSlot>* slots) {
    if (states.size() != slots->size())
        throw InputError("", "checkpoint", "chains of another count");
    for (size_t c = 0; c < states.size(); ++c) {
        ChainSlot& s = (*slots)[c];
        s.dead = states[c].dead;
        s.done = states[c].done;
        if (states[c].started)
            s.chain = std::make_unique<Chain>(ctx, mutations, std::move(states[c].path),
                                              states[c].rng);
    }
}

/// A round of chain c: its next kRoundMutations mutations (fewer at its end or on
/// a stop), the first round starting it from the pool.
ChainOutcome RunSegment(const ChainJob& job, int c, ChainSlot* slot) {
    const Camera& camera = job.ctx.scene.GetCamera();
    ChainOutcome out;
    out.splats = std::make_unique<SplatBuffer>(camera.Width(), camera.Height());
    if (!slot->chain && !slot->dead) {
        Rng rng(HashSeed(job.seed, kChainTag, uint64_t(c)));
        const double u1 = UniformDouble(rng), u2 = UniformDouble(rng);
        std::optional<MltPath> start =
            StartPath(job.ctx, job.bootstrap, job.seed, u1, u2, &out.stats.rays);
        slot->dead = !start;
        if (start)
            slot->chain =
                std::make_unique<Chain>(job.ctx, job.mutations, std::move(*start), rng);
    }
    if (slot->dead) return out;
    const uint64_t begin = slot->done;
    const uint64_t end = std::min(Share(job, c), begin + kRoundMutations);
    for (uint64_t i = begin; i < end; ++i) {
        if (i % 256 == 0 && i > begin) {
            uint64_t d = job.done->fetch_add(256) + 256;
            if (job.control->progress && !job.uncapped)
                job.control->progress(double(d) / job.progressTotal);
            if (job.Stopping() && !job.wholeSegments) break;
        }
        slot->chain->Step(out.splats.get());
        ++slot->done;
    }
    ChainStats st = slot->chain->TakeStats();
    st.rays += out.stats.rays;
    out.stats = st;
    return out;
}

/// Runs every chain in rounds, as one sequence of tasks t = round * chains + chain, and
/// adds each task's splats to its chain's group in task order. The workers claim tasks in
/// order; a finished task waits until every earlier one has been added, so the sums
/// (hence the image) never depend on the threads. A task starts only within `window` of
/// the next one to be added, window <= chains: task t - chains (the same chain's previous
/// round) has then been added, so its state is ready, and there is no barrier between
/// rounds. Up to 8 tasks per thread are in flight (a task's buffer is a list of at most
/// 8192 splats, 128 KB), so that a slow segment seldom stalls the others.
/// (chain_groups.h: the image is resolved from the groups.) A shard runs only the
/// chains of its groups; the others' tasks are empty.
/// After each whole round, job.roundEnd may end the render: the later tasks are then
/// not added, so the image holds whole rounds.
/// `slots` (one per chain) and `merged` (the tasks added) say where the chains stand:
/// they start from there (all empty and 0 for a new render) and end where they stop.
/// With job.wholeSegments, a stop lets the tasks running finish, and all of them are
/// added: every chain's state is then that after its last task added (a checkpoint).
void RunChains(ChainJob& job, ThreadPool& pool, ChainGroups* groups, ChainStats* stats,
               std::vector<ChainSlot>* chainSlots, int64_t* mergedTasks) {
    std::vector<ChainSlot>& slots = *chainSlots;
    const int64_t rounds =
        job.uncapped ? std::numeric_limits<int64_t>::max() / (2 * job.chains)
                     : int64_t((Share(job, 0) + kRoundMutations - 1) / kRoundMutations);
    const int64_t tasks = rounds * job.chains;
    const int64_t window = std::min<int64_t>(8 * pool.Threads(), job.chains);
    std::mutex mutex;
    std::condition_variable added;
    int64_t next = *mergedTasks, merged = *mergedTasks;
    std::map<int64_t, ChainOutcome> finished;
    std::exception_ptr error;
    pool.ParallelFor(pool.Threads(), [&](int64_t) {
        for (;;) {
            int64_t t;
            {
                std::unique_lock<std::mutex> lock(mutex);
                if (next >= tasks || error || job.Stopping()) return;
                t = next++;
                added.wait(lock, [&] { return error || t < merged + window; });
                if (error) return;
            }
            const int c = int(t % job.chains);
            ChainOutcome o;
            try {
                if (slots[size_t(c)].done < Share(job, c) &&
                    job.shard.Owns(groups->GroupOf(c)))
                    o = RunSegment(job, c, &slots[size_t(c)]);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mutex);
                if (!error) error = std::current_exception();
            }
            std::lock_guard<std::mutex> lock(mutex);
            try {
                finished.emplace(t, std::move(o));
                for (auto it = finished.find(merged);
                     it != finished.end() && !job.reached; it = finished.find(merged)) {
                    if (it->second.splats)
                        groups->Add(int(merged % job.chains), *it->second.splats,
                                    it->second.stats.mutations);
                    stats->Add(it->second.stats);
                    finished.erase(it);
                    ++merged;
                    if (merged % job.chains == 0 && job.roundEnd && job.roundEnd())
                        job.reached = true;
                }
            } catch (...) {  // out of memory: stop every worker (waiters see `error`)
                if (!error) error = std::current_exception();
            }
            added.notify_all();
        }
    });
    if (error) std::rethrow_exception(error);
    *mergedTasks = merged;
}

/// "error/method": which estimates the variance layer adds up (docs/accuracy.md).
std::string ErrorMethod(bool layer, int chainGroups, bool emission) {
    if (!layer)
        return "none (fewer than 2 chain groups, or a pixel of the direct or emission "
               "image with fewer than 2 samples)";
    std::string m;
    if (chainGroups > 0)
        m = "chain replicas (" + std::to_string(chainGroups) + ") + bootstrap + ";
    return m + "direct" + (emission ? " + medium emission" : "");
}

void AddMetadata(const Bootstrap& bs, int chains, const ChainStats& st,
                 double chainSeconds, const RenderStats& direct, Image* img) {
    auto& m = img->metadata;
    auto num = [](double v) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.9g", v);
        return std::string(buf);
    };
    m["mlt/b"] = num(bs.b);
    m["mlt/b_rel_stderr"] = num(bs.b > 0 ? std::sqrt(bs.bVariance) / bs.b : 0.0);
    m["mlt/bootstrap_samples"] = std::to_string(bs.samples);
    m["mlt/pool_samples"] = std::to_string(bs.pool.size());
    m["mlt/chains"] = std::to_string(chains);
    m["mlt/mutations"] = std::to_string(st.mutations);
    m["mlt/mutations_per_second"] =
        num(double(st.mutations) / std::max(1e-9, chainSeconds));
    m["mlt/rejected_nan_inf"] = std::to_string(st.bad + bs.bad);
    m["mlt/direct_spp"] = num(direct.sppDone);
    for (int t = 0; t < kMutationTypes; ++t) {
        const MutationCounts& c = st.byType[size_t(t)];
        std::string key = std::string("mlt/acceptance/") + ToString(MutationType(t));
        m[key] = c.proposed ? num(double(c.accepted) / double(c.proposed)) : "n/a";
        m[std::string("mlt/proposed/") + ToString(MutationType(t))] =
            std::to_string(c.proposed);
    }
}

/// The mean over pixels and channels of `img` (0 when empty).
double ChannelMean(const Image& img) {
    const RGB m = ComputeStats(img).mean;
    return (double(m.r) + m.g + m.b) / 3;
}

/// The relative RMSE that `img`'s variance adds to an image of mean `mean`.
double ShareOfError(const Image& img, double mean) {
    if (!img.HasVariance() || !(mean > 0)) return 0;
    double sum = 0;
    for (const RGB& v : img.variance) sum += double(v.r) + v.g + v.b;
    return std::sqrt(sum / (3.0 * double(img.variance.size()))) / mean;
}

/// The largest stratified sample count of the direct and emission images under a
/// target error (64 x 64 strata).
constexpr int kMaxRefinedSpp = 4096;

/// Under a target error E, the direct image (and the emission image) get more samples
/// until each adds at most E / 2 to the relative RMSE of the image (of mean about the
/// images' means plus b): otherwise the chains could never reach E. Each re-render
/// takes the square number of samples that the 1/n law predicts (at least 4 times, at
/// most 16 times as many), up to kMaxRefinedSpp; it ends early at half the time limit.
void RefineForTarget(const MltContext& ctx, const Bootstrap& bs, ThreadPool& pool,
                     const Stop& stop, RenderResult* direct, MediumEmission* emission) {
    const Scene& scene = ctx.scene;
    const RenderDesc& rd = scene.Render();
    const double goal = rd.targetError / 2;
    const double mean = ChannelMean(direct->image) + ChannelMean(emission->image) + bs.b;
    const Stop phase = stop.Phase(0.5);
    auto next = [&](int spp, double share) {
        const double want = std::clamp(spp * Sqr(share / goal), 4.0 * spp, 16.0 * spp);
        const int side =
            int(std::ceil(std::sqrt(std::min(want, double(kMaxRefinedSpp)))));
        return side * side;
    };
    for (int spp = DirectSpp(scene); spp < kMaxRefinedSpp && !phase();) {
        const double share = ShareOfError(direct->image, mean);
        if (share <= goal) break;
        spp = next(spp, share);
        *direct = RenderDirect(ctx, rd.seed, spp, pool, phase);
    }
    for (int spp = MediumEmissionSpp(scene);
         spp > 0 && spp < kMaxRefinedSpp && !phase();) {
        const double share = ShareOfError(emission->image, mean);
        if (share <= goal) break;
        spp = next(spp, share);
        *emission = RenderMediumEmission(scene, rd.seed, spp, pool, phase);
    }
}

/// What the image is made of: the chains' groups and the images rendered before them.
struct Parts {
    const ChainGroups& groups;
    const Bootstrap& bs;
    const RenderResult& direct;
    const MediumEmission& emission;
    bool chainsHadWork;  // b > 0 and mutations asked for: else the chains' image is 0
};

std::pair<Image, ErrorFigure> Compose(const Parts& p) {
    return ComposeMltImage({p.groups, p.bs.b, p.bs.bVariance, p.direct.image,
                            p.emission.image, p.chainsHadWork});
}

/// The round check of RunChains: the figure reported, the progress (uncapped), and
/// whether the target error is reached.
bool RoundEnd(const Parts& p, const Stop& stop, const RenderControl& control,
              double target, bool uncapped) {
    const ErrorFigure f = Compose(p).second;
    if (control.error) control.error(f);
    if (control.progress && uncapped)
        control.progress(TargetProgress(f, target, stop.TimeFraction()));
    return MeetsTarget(f, target);
}

}  // namespace

uint64_t MltBootstrapSamples(const RenderDesc& rd, uint64_t pixels) {
    uint64_t n = uint64_t(rd.bootstrapSamples);
    if (n == 0) {
        const double mutations = rd.mutationsPerPixel * double(pixels);
        n = uint64_t(std::clamp(mutations / 200, 4096.0, 100000.0));
    }
    // Whole rounds of the image: stratified bootstrap samples.
    if (pixels > 0 && n >= pixels) n = (n + pixels - 1) / pixels * pixels;
    return n;
}

RenderResult Mlt::Render(const Scene& scene, ThreadPool& pool,
                         const RenderControl& control) {
    const auto start = Clock::now();
    const RenderDesc& rd = scene.Render();
    const Camera& camera = scene.GetCamera();
    const double pixels = double(camera.Width()) * camera.Height();
    const Stop stop(control, start);
    const bool uncapped = Uncapped(rd, control, true);

    CellMedia media(scene.Media(), rd.marcher.step);
    MltContext ctx{scene, media, MakeSettings(scene)};
    const uint64_t pixelCount = uint64_t(pixels);
    const uint64_t bootstrapSamples = MltBootstrapSamples(rd, pixelCount);
    ctx.settings.stratifyBootstrap = bootstrapSamples >= pixelCount;
    RenderResult result;
    // Under a time limit the phases before the chains end at the shares of MltStartup
    // (mlt.h), so that the chains have nine tenths of it or more. Each phase first
    // completes one pass over the image (the bootstrap one round of its stratified
    // samples, so that b stays unbiased) unless that takes half the limit.
    // A resumed render takes them, and where its chains stand, from its checkpoint;
    // one stopped before its chains ran has a checkpoint of kStartupPart alone, and its
    // resumption runs them in full, as the uninterrupted render does.
    const RenderState* resume = control.resume;
    const bool rerunStartup = resume && resume->parts.count(kStartupPart);
    if (rerunStartup) resume = nullptr;
    auto part = [&](const char* name) -> const std::string& {
        auto it = resume->parts.find(name);
        if (it == resume->parts.end())
            throw InputError("", "checkpoint", std::string("no part ") + name);
        return it->second;
    };
    auto share = [&](double fraction) {
        return rerunStartup ? stop.Phase(1.0) : stop.Phase(fraction);
    };
    RenderResult direct;
    MediumEmission emission;
    Bootstrap bs;
    double bootstrapSeconds = 0;
    if (resume) {
        direct = LoadDirect(part("direct"), "checkpoint");
        emission = LoadEmission(part("emission"), "checkpoint");
        bs = LoadBootstrap(part("bootstrap"), "checkpoint");
    } else {
        direct = RenderDirect(ctx, rd.seed, DirectSpp(scene), pool,
                              share(MltStartup::kDirect));
        emission = RenderMediumEmission(scene, rd.seed, MediumEmissionSpp(scene), pool,
                                        share(MltStartup::kEmission));
        const auto bootstrapStart = Clock::now();
        const Stop firstRound = stop.Phase(MltStartup::kFirstRound);
        bs = RunBootstrap(ctx, rd.seed, bootstrapSamples, pool,
                          share(MltStartup::kBootstrap),
                          std::min(bootstrapSamples, pixelCount), &firstRound);
        bootstrapSeconds = Seconds(bootstrapStart);
        if (rd.targetError > 0) RefineForTarget(ctx, bs, pool, stop, &direct, &emission);
    }
    const double startupSeconds = Seconds(start);
    // Only once the phases before the chains are whole does a checkpoint hold them: a
    // resumed render with a cut phase would not be the uninterrupted render.
    const bool phasesWhole = !direct.stats.interrupted && !emission.interrupted &&
                             bs.samples >= bootstrapSamples;
    // The chain count comes from the mutations asked for (or the default) also when
    // uncapped, so that it does not depend on how the render stops.
    const uint64_t nominal = uint64_t(std::llround(rd.mutationsPerPixel * pixels));
    const uint64_t total = uncapped ? std::numeric_limits<uint64_t>::max() : nominal;
    const int chains = ChainCount(rd, std::max<uint64_t>(1, nominal));
    ChainGroups groups(camera.Width(), camera.Height(), chains);
    ChainStats st;
    double earlierSeconds = 0;
    if (resume) {
        groups = ChainGroups::Load(part("chain_groups"), "checkpoint");
        st = LoadChainStats(part("chain_stats"), "checkpoint");
        earlierSeconds = std::stod(resume->header.at("mlt_seconds"));
        if (groups.Groups() != std::clamp(chains, 1, ChainGroups::kMaxGroups))
            throw InputError("", "checkpoint", "does not fit this render");
    }
    const bool chainsHadWork = bs.b > 0 && total > 0;
    const Parts parts{groups, bs, direct, emission, chainsHadWork};
    bool reached = false;
    const auto chainStart = Clock::now();
    if (bs.b > 0 && !bs.pool.empty() && total > 0) {
        MutationSet mutations(rd.mutationWeights);
        std::atomic<uint64_t> done{0};
        std::function<bool()> roundEnd;
        if (rd.targetError > 0 || control.error)
            roundEnd = [&] {
                return RoundEnd(parts, stop, control, rd.targetError, uncapped);
            };
        ChainJob job{ctx,  mutations, bs,       rd.seed,  total,         chains,
                     stop, &done,     &control, uncapped, control.shard, roundEnd};
        int owned = 0;
        for (int c = 0; c < chains; ++c) owned += control.shard.Owns(groups.GroupOf(c));
        job.progressTotal = double(total) * owned / chains;
        job.wholeSegments = control.checkpoint;
        std::vector<ChainSlot> slots(static_cast<size_t>(chains));
        int64_t tasks = 0;
        if (resume) {
            tasks = int64_t(std::stoll(resume->header.at("mlt_tasks")));
            RestoreSlots(LoadChainStates(part("chains"), scene, "checkpoint"), ctx,
                         mutations, &slots);
            for (const ChainSlot& c : slots) done += c.done;
        }
        RunChains(job, pool, &groups, &st, &slots, &tasks);
        reached = job.reached;
        if (control.checkpoint && stop.Stopped() && !reached && phasesWhole) {
            RenderState& ck = result.checkpoint;
            ck.parts["direct"] = SaveDirect(direct);
            ck.parts["emission"] = SaveEmission(emission);
            ck.parts["bootstrap"] = SaveBootstrap(bs);
            ck.parts["chain_groups"] = groups.Save();
            ck.parts["chain_stats"] = SaveChainStats(st);
            ck.parts["chains"] = SaveChainStates(SlotStates(slots), scene);
            ck.header["mlt_tasks"] = std::to_string(tasks);
        }
    }
    if (control.checkpoint && !phasesWhole && !reached)
        result.checkpoint.parts[kStartupPart] =
            "run the phases before the chains in full";
    const double chainSeconds = Seconds(chainStart);
    auto [image, figure] = Compose(parts);
    result.image = std::move(image);
    result.image.metadata["error/method"] =
        ErrorMethod(result.image.HasVariance(), chainsHadWork ? groups.Groups() : 0,
                    !emission.image.pixels.empty());
    AddMetadata(bs, chains, st, chainSeconds, direct.stats, &result.image);
    if (!resume) {  // a resumed render did its start-up before
        result.image.metadata["mlt/startup_seconds"] = std::to_string(startupSeconds);
        result.image.metadata["mlt/bootstrap_seconds"] = std::to_string(bootstrapSeconds);
        result.image.metadata["mlt/direct_seconds"] =
            std::to_string(direct.stats.seconds);
    }
    emission.AddMetadata(&result.image);
    if (control.shard.active) {
        result.shard.parts["chain_groups"] = groups.Save();
        result.shard.parts["direct"] = PackImage(direct.image);
        result.shard.parts["emission"] = PackImage(emission.image);
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", bs.b);
        result.shard.header["mlt_b"] = buf;
        std::snprintf(buf, sizeof buf, "%.17g", bs.bVariance);
        result.shard.header["mlt_b_variance"] = buf;
        result.shard.header["mlt_chains_had_work"] = chainsHadWork ? "true" : "false";
    }

    RenderStats& rs = result.stats;
    rs.samples = st.mutations;
    rs.sppDone = double(st.mutations) / pixels;
    rs.rays = direct.stats.rays + bs.rays + st.rays + emission.rays;
    rs.badSamples = direct.stats.badSamples + st.bad + bs.bad + emission.bad;
    rs.error = figure;
    // A phase cut short by its share of the time limit counts as interrupted too.
    rs.interrupted = !reached && (stop.Stopped() || direct.stats.interrupted ||
                                  emission.interrupted || bs.samples < bootstrapSamples);
    rs.stoppedBy = reached                                  ? StopReason::TargetError
                   : !rs.interrupted                        ? StopReason::Done
                   : stop.Reason() == StopReason::Cancelled ? StopReason::Cancelled
                                                            : StopReason::TimeLimit;
    rs.seconds = earlierSeconds + Seconds(start);
    if (!result.checkpoint.Empty()) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", rs.seconds);
        result.checkpoint.header["mlt_seconds"] = buf;
    }
    return result;
}

}  // namespace mlt
