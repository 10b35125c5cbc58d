// Media benchmark: ray-marching strategies on cloud-box, the cost of empty space, and
// the marcher's step rate against a bare OpenVDB march. Prints figures and ratios;
// asserts nothing. Targets (issue text): random offset >= 1.3x the efficiency
// (1 / (MSE x time)) of stratified; a grid with 5% occupancy of its bounds >= 5x
// faster than the same grid marched densely; the marcher >= 50% of the bare rate.
//
// OpenVDB is included here (and only here in bench/) so that the marcher is measured
// against the library itself, as raycast_bench does with Embree.
//
// Usage: media_bench [reference wall seconds, default 45] [sections to run, default 123]
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/integrators/path_tracer.h"
#include "mlt/io/metrics.h"
#include "mlt/media/media.h"
#include "mlt/media/media_set.h"
#include "mlt/media/vdb_generate.h"
#include "mlt/parallel/parallel.h"
#include "mlt/scene/scene_parser.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a) {
    return std::chrono::duration<double>(Clock::now() - a).count();
}

/// CPU seconds of the whole process (all threads): much less sensitive than wall time
/// to other programs competing for the two cores.
double ProcessCpuSeconds() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/// CPU seconds of the calling thread: the single-threaded timings use it, so that
/// time spent waiting for a core taken by another program is not counted.
double ThreadCpuSeconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::string LoadAverage() {
    double l[3] = {0, 0, 0};
    if (getloadavg(l, 3) != 3) return "unknown";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", l[0], l[1], l[2]);
    return buf;
}

/// A temporary folder, removed with its contents at the end of the program.
struct TempDir {
    fs::path path;
    TempDir() {
        path =
            fs::temp_directory_path() / ("mlt_media_bench_" + std::to_string(getpid()));
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

//////////////////////////////////////// Medium decorators

/// Forwards everything to `inner`.
class ForwardingMedium : public mlt::Medium {
public:
    explicit ForwardingMedium(mlt::MediumPtr inner) : inner_(std::move(inner)) {}
    mlt::AABB Bounds() const override { return inner_->Bounds(); }
    mlt::MediumCoefficients At(const mlt::Vec3& p) const override {
        return inner_->At(p);
    }
    void AppendSpans(const mlt::Ray& ray, float tMin, float tMax,
                     std::vector<mlt::MediumSpan>* spans) const override {
        inner_->AppendSpans(ray, tMin, tMax, spans);
    }
    const mlt::PhaseFunction& Phase() const override { return inner_->Phase(); }
    float VoxelSize() const override { return inner_->VoxelSize(); }
    bool IsHomogeneous() const override { return inner_->IsHomogeneous(); }
    bool Emits() const override { return inner_->Emits(); }
    std::string ToString() const override {
        return "Forwarding{" + inner_->ToString() + "}";
    }

protected:
    mlt::MediumPtr inner_;
};

/// Dense marching: one span over the whole clip of the ray by Bounds(), with the
/// global majorant, so that the marcher visits every step of the box.
class DenseMedium : public ForwardingMedium {
public:
    DenseMedium(mlt::MediumPtr inner, float majorant)
        : ForwardingMedium(std::move(inner)), majorant_(majorant) {}
    void AppendSpans(const mlt::Ray& ray, float tMin, float tMax,
                     std::vector<mlt::MediumSpan>* spans) const override {
        const mlt::AABB b = inner_->Bounds();
        float t0 = tMin, t1 = tMax;
        for (int a = 0; a < 3; ++a) {
            const float inv = 1 / ray.d[a];
            float tn = (b.lo[a] - ray.o[a]) * inv, tf = (b.hi[a] - ray.o[a]) * inv;
            if (tn > tf) std::swap(tn, tf);
            t0 = std::max(t0, tn);
            t1 = std::min(t1, tf);
        }
        if (t1 > t0) spans->push_back({t0, t1, majorant_, false});
    }

private:
    float majorant_;
};

/// Counts At() calls (single-threaded use only).
class CountingMedium : public ForwardingMedium {
public:
    using ForwardingMedium::ForwardingMedium;
    mlt::MediumCoefficients At(const mlt::Vec3& p) const override {
        ++calls;
        return inner_->At(p);
    }
    mutable uint64_t calls = 0;
};

std::shared_ptr<const mlt::VdbMedium> LoadVdb(const std::string& file,
                                              float densityScale) {
    mlt::VdbMediumParams p;
    p.file = file;
    p.densityScale = densityScale;
    p.sigmaSMul = mlt::RGB(1);
    p.sigmaAMul = mlt::RGB(0);
    p.phase = std::make_shared<mlt::IsotropicPhase>();
    return mlt::VdbMedium::Load(p);
}

mlt::MarchSettings Settings(mlt::MarchMethod method, float step) {
    mlt::MarchSettings s;
    s.method = method;
    s.stepVoxels = step;
    return s;
}

mlt::MediaSet MakeSet(mlt::MediumPtr m, mlt::MarchMethod method, float step) {
    return mlt::MediaSet({std::move(m)}, Settings(method, step));
}

/// Rays from a sphere of radius `radius` around the box's centre towards uniform
/// points of the box (unit directions, infinite tMax).
std::vector<mlt::Ray> RaysThroughBox(const mlt::AABB& box, float radius, int n,
                                     uint64_t seed) {
    mlt::Rng rng(seed);
    std::vector<mlt::Ray> rays;
    rays.reserve(n);
    const mlt::Vec3 c = box.Center();
    for (int i = 0; i < n; ++i) {
        mlt::Vec3 o = c + radius * mlt::SampleUniformSphere(rng.Uniform2());
        mlt::Vec3 target = box.lo + box.Extent() * mlt::Vec3(rng.Uniform(), rng.Uniform(),
                                                             rng.Uniform());
        rays.emplace_back(o, mlt::Normalize(target - o));
    }
    return rays;
}

/// Seconds for Transmittance over all rays (single thread), and the mean T.
struct TrRun {
    double seconds, meanT;
};
TrRun TimeTransmittance(const mlt::MediaSet& set, const std::vector<mlt::Ray>& rays) {
    mlt::Rng rng(42);
    double sum = 0;
    const double t0 = ThreadCpuSeconds();
    for (const mlt::Ray& r : rays) sum += set.Transmittance(r, mlt::kInfinity, rng).r;
    return {ThreadCpuSeconds() - t0, sum / rays.size()};
}

/// CPU seconds of CollectSpans alone over all rays (meanT: mean span count).
TrRun TimeSpans(const mlt::MediaSet& set, const std::vector<mlt::Ray>& rays) {
    std::vector<mlt::MediaSet::Span> spans;
    double count = 0;
    const double t0 = ThreadCpuSeconds();
    for (const mlt::Ray& r : rays) {
        set.CollectSpans(r, mlt::kInfinity, &spans);
        count += spans.size();
    }
    return {ThreadCpuSeconds() - t0, count / rays.size()};
}

/// Keeps the faster run (the machine is shared: the fastest is the least disturbed).
void KeepFaster(TrRun* best, const TrRun& r) {
    if (best->seconds == 0 || r.seconds < best->seconds) *best = r;
}

constexpr int kRepeats = 3;  ///< timed runs of each variant, interleaved

//////////////////////////////////////// 1. Strategies on cloud-box

constexpr int kFilm = 96;
constexpr int kTestSpp = 32;
const float kSteps[] = {0.5f, 2.0f, 8.0f};
const mlt::MarchMethod kMarchers[] = {mlt::MarchMethod::Equidistant,
                                      mlt::MarchMethod::Stratified,
                                      mlt::MarchMethod::RandomOffset};

/// A render and the CPU seconds it took.
struct Run {
    mlt::RenderResult r;
    double cpu = 0;
};

Run RenderCloud(mlt::SceneDesc desc, mlt::MarchMethod method, float step, int spp,
                uint64_t seed, mlt::ThreadPool& pool) {
    desc.film.width = desc.film.height = kFilm;
    desc.render.spp = spp;
    desc.render.seed = seed;
    desc.render.marcher.method = mlt::ToString(method);
    desc.render.marcher.step = step;
    auto scene = mlt::Scene::Build(desc);
    mlt::PathTracer pt;
    Run run;
    const double cpu0 = ProcessCpuSeconds();
    run.r = pt.Render(*scene, pool, mlt::RenderControl{});
    run.cpu = ProcessCpuSeconds() - cpu0;
    return run;
}

/// mean over pixels and channels of f(a - r, b - r)
template <typename F>
double MeanOf(const mlt::Image& a, const mlt::Image& b, const mlt::Image& r, F f) {
    double s = 0;
    for (size_t i = 0; i < r.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            s += f(double(a.pixels[i][c]) - r.pixels[i][c],
                   double(b.pixels[i][c]) - r.pixels[i][c]);
    return s / (3.0 * r.pixels.size());
}

double BlockMse(const mlt::Image& a, const mlt::Image& r, int block) {
    std::vector<double> x = mlt::BlockMeans(a, block, mlt::kLuminanceChannel);
    std::vector<double> y = mlt::BlockMeans(r, block, mlt::kLuminanceChannel);
    double s = 0;
    for (size_t i = 0; i < x.size(); ++i) s += (x[i] - y[i]) * (x[i] - y[i]);
    return s / x.size();
}

/// Errors of two renders (seeds 1 and 2) of one configuration against the reference.
struct Errors {
    double seconds;     ///< mean render time (RenderStats.seconds, wall)
    double cpu;         ///< mean CPU seconds of the render
    double mse;         ///< mean of CompareImages(., ref).rmse^2 over the two seeds
    double bias2;       ///< mean((A - R)(B - R)): bias^2 + the reference's variance
    double variance;    ///< mean((A - B)^2) / 2: Monte Carlo variance per value
    double meanDiff;    ///< mean over the seeds of mean(image) - mean(ref)
    double meanDiffSe;  ///< its standard error, sqrt(variance / pixels / 2)
    double blockRatio;  ///< luminance MSE of 2x2 block means / of pixels
    double blockBias2;  ///< cross-seed bias^2 of 2x2 luminance block means
    double Efficiency() const { return 1 / (mse * cpu); }
    double WallEfficiency() const { return 1 / (mse * seconds); }
};

Errors Measure(const Run& ra, const Run& rb, const mlt::Image& ref) {
    const mlt::RenderResult& a = ra.r;
    const mlt::RenderResult& b = rb.r;
    Errors e;
    e.seconds = 0.5 * (a.stats.seconds + b.stats.seconds);
    e.cpu = 0.5 * (ra.cpu + rb.cpu);
    mlt::ImageDiff da = mlt::CompareImages(a.image, ref),
                   db = mlt::CompareImages(b.image, ref);
    e.mse = 0.5 * (da.rmse * da.rmse + db.rmse * db.rmse);
    e.bias2 = MeanOf(a.image, b.image, ref, [](double x, double y) { return x * y; });
    e.variance = MeanOf(a.image, b.image, ref,
                        [](double x, double y) { return 0.5 * (x - y) * (x - y); });
    e.meanDiff = 0.5 * (da.meanDiff + db.meanDiff);
    e.meanDiffSe = std::sqrt(e.variance / ref.pixels.size() / 2);
    e.blockRatio = 0.5 * (BlockMse(a.image, ref, 2) / BlockMse(a.image, ref, 1) +
                          BlockMse(b.image, ref, 2) / BlockMse(b.image, ref, 1));
    std::vector<double> xa = mlt::BlockMeans(a.image, 2, mlt::kLuminanceChannel);
    std::vector<double> xb = mlt::BlockMeans(b.image, 2, mlt::kLuminanceChannel);
    std::vector<double> xr = mlt::BlockMeans(ref, 2, mlt::kLuminanceChannel);
    double s = 0;
    for (size_t i = 0; i < xr.size(); ++i) s += (xa[i] - xr[i]) * (xb[i] - xr[i]);
    e.blockBias2 = s / xr.size();
    return e;
}

/// `delta` is the unbiased row: its bias2 and blk bias2 are the reference's noise
/// (plus estimator noise), subtracted from the others' to leave the marching bias.
void PrintRow(const char* name, float step, const Errors& e, const Errors& delta) {
    char stepText[16] = "-";
    if (step > 0) std::snprintf(stepText, sizeof stepText, "%.1f", step);
    std::printf(
        "  %-13s %4s %6.2f %6.2f %9.3e %9.3e %+10.2e %7.1f %+9.2e +-%.1e %5.2f %+10.2e\n",
        name, stepText, e.seconds, e.cpu, e.mse, e.variance, e.bias2 - delta.bias2,
        e.Efficiency(), e.meanDiff, e.meanDiffSe, e.blockRatio,
        e.blockBias2 - delta.blockBias2);
}

mlt::SceneDesc CloudBoxDesc(const TempDir& tmp) {
    const std::string path = MLT_SOURCE_DIR "/scenes/cloud-box.json";
    mlt::SceneDesc desc = mlt::ParseSceneFile(path);
    if (!fs::exists(desc.media.at(0).Vdb()->file)) {
        const std::string vdb = (tmp.path / "cloud.vdb").string();
        std::printf("  %s missing: generated a 96^3 cloud at %s\n",
                    desc.media[0].Vdb()->file.c_str(), vdb.c_str());
        mlt::WriteProceduralVolume(mlt::ProceduralVolume::Cloud, 96, vdb);
        desc = mlt::ParseSceneFile(path, {{"/media/0/file", vdb}});
    }
    std::printf("  scene %s, medium %s\n", path.c_str(),
                desc.media[0].Vdb()->file.c_str());
    return desc;
}

void PrintStrategyNotes(const std::vector<std::vector<Errors>>& table,
                        const Errors& delta, int refSpp, size_t pixels);
void TransmittanceLayers(const mlt::SceneDesc& desc);

void StrategiesSection(const TempDir& tmp, double refBudget) {
    std::printf(
        "\n== 1. Marching strategies on cloud-box (%dx%d, %d spp, 2 threads, seeds 1 and "
        "2)\n",
        kFilm, kFilm, kTestSpp);
    mlt::SceneDesc desc = CloudBoxDesc(tmp);
    mlt::ThreadPool pool(0);
    // Delta tracking first: its cost per spp sets the reference's spp.
    Run d1 = RenderCloud(desc, mlt::MarchMethod::Delta, 1, kTestSpp, 1, pool);
    Run d2 = RenderCloud(desc, mlt::MarchMethod::Delta, 1, kTestSpp, 2, pool);
    const double secPerSpp = 0.5 * (d1.r.stats.seconds + d2.r.stats.seconds) / kTestSpp;
    const int refSpp = std::clamp(int(refBudget / secPerSpp) / 16 * 16, 256, 16384);
    Run ref = RenderCloud(desc, mlt::MarchMethod::Delta, 1, refSpp, 1000, pool);
    const mlt::Image& refImage = ref.r.image;
    std::printf(
        "  reference: delta tracking, %d spp, seed 1000, %.1f s wall, %.1f s CPU"
        " (load %s)\n",
        refSpp, ref.r.stats.seconds, ref.cpu, LoadAverage().c_str());

    Errors delta = Measure(d1, d2, refImage);
    std::printf("  %-13s %4s %6s %6s %9s %9s %10s %7s %9s %7s %5s %10s\n", "method",
                "step", "wall s", "CPU s", "MSE", "variance", "bias2", "eff", "mean diff",
                "(se)", "b/px", "blk bias2");
    PrintRow("delta", 0, delta, delta);
    // Interleaved in time (step, seed, method) so that a change of the machine's load
    // falls on all three marchers alike.
    const size_t nm = std::size(kMarchers), ns = std::size(kSteps);
    std::vector<Run> runs(nm * ns * 2);
    for (size_t s = 0; s < ns; ++s)
        for (int seed = 1; seed <= 2; ++seed)
            for (size_t m = 0; m < nm; ++m)
                runs[(m * ns + s) * 2 + seed - 1] =
                    RenderCloud(desc, kMarchers[m], kSteps[s], kTestSpp, seed, pool);
    std::vector<std::vector<Errors>> table(nm);
    for (size_t m = 0; m < nm; ++m)
        for (size_t s = 0; s < ns; ++s) {
            const size_t i = (m * ns + s) * 2;
            table[m].push_back(Measure(runs[i], runs[i + 1], refImage));
            PrintRow(mlt::ToString(kMarchers[m]).c_str(), kSteps[s], table[m].back(),
                     delta);
        }
    PrintStrategyNotes(table, delta, refSpp, refImage.pixels.size());
    TransmittanceLayers(desc);
}

void PrintStrategyNotes(const std::vector<std::vector<Errors>>& table,
                        const Errors& delta, int refSpp, size_t pixels) {
    const double refVariance = delta.variance * kTestSpp / refSpp;
    std::printf(
        "  reference noise (delta variance x %d/%d): %.2e per value, part of every MSE;"
        " the bias2 of delta\n  (%.2e) is that plus estimator noise, %.1e (sd) at"
        " this spp\n",
        kTestSpp, refSpp, refVariance, delta.bias2, delta.variance / std::sqrt(pixels));
    std::printf(
        "  efficiency = 1 / (MSE x CPU s); ratio random_offset / stratified"
        " (target >= 1.3x):\n");
    for (size_t s = 0; s < std::size(kSteps); ++s) {
        const Errors& st = table[1][s];
        const Errors& ro = table[2][s];
        std::printf(
            "    step %.1f: %.2fx  (MSE st/ro %.3f, CPU time st/ro %.3f; with wall"
            " time %.2fx);  random_offset / delta %.2fx\n",
            kSteps[s], ro.Efficiency() / st.Efficiency(), st.mse / ro.mse,
            st.cpu / ro.cpu, ro.WallEfficiency() / st.WallEfficiency(),
            ro.Efficiency() / delta.Efficiency());
    }
    const char* notes[] = {
        "notes: MSE (vs the reference, mean of the two seeds) = bias^2 + variance +",
        "reference noise. variance = mean((A-B)^2)/2 over the two seeds' images A, B.",
        "bias2 = mean((A-R)(B-R)) minus delta's: the marching bias^2 per value; its",
        "noise is about 1.4x the sd above (it can be < 0). mean diff = mean(image) -",
        "mean(reference), averaged over the seeds, with its standard error; the",
        "reference's own mean error is common to all rows. b/px = luminance MSE of 2x2",
        "block means / of pixels: 0.25 for per-pixel noise, towards 1 for structured",
        "error (the layers of fig. 3); blk bias2 = cross-seed bias^2 of the 2x2",
        "luminance block means, minus delta's. Wall times depend on the machine's load,",
        "CPU times much less (both include other programs' effect on caches, clocks)."};
    for (const char* line : notes) std::printf("  %s\n", line);
}

/// Transmittance of every camera ray to the first surface, one estimate per pixel
/// centre (stream `seed`), single thread; seconds in *seconds.
std::vector<double> CameraTransmittance(const mlt::Scene& scene, const mlt::MediaSet& set,
                                        uint64_t seed, double* seconds) {
    const int w = scene.Film().width, h = scene.Film().height;
    std::vector<mlt::Ray> rays;
    std::vector<float> tMax;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            mlt::Ray r = scene.GetCamera().GenerateRay(mlt::Vec2(x + 0.5f, y + 0.5f));
            r.d = mlt::Normalize(r.d);
            std::optional<mlt::SurfaceInteraction> si = scene.Intersect(r);
            rays.push_back(r);
            tMax.push_back(si ? si->t : mlt::kInfinity);
        }
    std::vector<double> T(rays.size());
    const double t0 = ThreadCpuSeconds();
    for (size_t i = 0; i < rays.size(); ++i) {
        mlt::Rng rng(mlt::HashSeed(seed, i));
        T[i] = set.Transmittance(rays[i], tMax[i], rng).r;
    }
    *seconds = ThreadCpuSeconds() - t0;
    return T;
}

/// Means of 2x2 blocks of a w x h image (w, h even).
std::vector<double> Blocks2(const std::vector<double>& v, int w, int h) {
    std::vector<double> b;
    for (int y = 0; y + 1 < h; y += 2)
        for (int x = 0; x + 1 < w; x += 2)
            b.push_back(0.25 * (v[y * w + x] + v[y * w + x + 1] + v[(y + 1) * w + x] +
                                v[(y + 1) * w + x + 1]));
    return b;
}

double Mse(const std::vector<double>& a, const std::vector<double>& r) {
    double s = 0;
    for (size_t i = 0; i < a.size(); ++i) s += (a[i] - r[i]) * (a[i] - r[i]);
    return s / a.size();
}

/// Figure 3's layers, without the path tracer's noise: the transmittance of the camera
/// rays to the first surface, per pixel, against a converged march (equidistant, 1/16
/// voxel). Equidistant's error is a deterministic function of the ray (so shared by
/// both seeds by construction, and structured: b/px well above 0.25); random offset
/// and stratified turn it into per-pixel noise.
void TransmittanceLayers(const mlt::SceneDesc& base) {
    mlt::SceneDesc desc = base;
    desc.film.width = desc.film.height = 128;
    auto scene = mlt::Scene::Build(desc);
    const std::vector<mlt::MediumPtr>& media = scene->Media().Media();
    const int w = desc.film.width, h = desc.film.height;
    double sec;
    const std::vector<double> ref = CameraTransmittance(
        *scene, mlt::MediaSet(media, Settings(mlt::MarchMethod::Equidistant, 1.0f / 16)),
        0, &sec);
    const std::vector<double> refBlocks = Blocks2(ref, w, h);
    size_t seen = 0;
    for (double t : ref) seen += t < 1;
    std::printf(
        "\n  1b. Layers (fig. 3): transmittance of the %dx%d camera rays to the first"
        " surface (%.0f%% of them\n  cross the medium), one estimate per pixel, vs"
        " equidistant at 1/16 voxel (%.1f s), 1 thread, CPU time\n",
        w, h, 100.0 * seen / ref.size(), sec);
    std::printf("  %-13s %4s %8s %10s %9s %10s %6s %8s %9s\n", "method", "step", "time s",
                "MSE", "rms (x)", "shared", "b/px", "eff", "mean diff");
    for (float step : kSteps)
        for (mlt::MarchMethod m : kMarchers) {
            const mlt::MediaSet set(media, Settings(m, step));
            double s1, s2;
            const std::vector<double> a = CameraTransmittance(*scene, set, 1, &s1);
            const std::vector<double> b = CameraTransmittance(*scene, set, 2, &s2);
            double shared = 0, diff = 0;
            for (size_t i = 0; i < ref.size(); ++i) {
                shared += (a[i] - ref[i]) * (b[i] - ref[i]);
                diff += 0.5 * (a[i] + b[i]) - ref[i];
            }
            const double mse = 0.5 * (Mse(a, ref) + Mse(b, ref)), t = std::min(s1, s2);
            const double blocks = 0.5 * (Mse(Blocks2(a, w, h), refBlocks) +
                                         Mse(Blocks2(b, w, h), refBlocks));
            std::printf("  %-13s %4.1f %8.3f %10.3e %9.2e %9.0f%% %6.2f %8.3g %+9.2e\n",
                        mlt::ToString(m).c_str(), step, t, mse,
                        std::sqrt(mse * ref.size() / seen),
                        100 * shared / ref.size() / mse, blocks / mse, 1 / (mse * t),
                        diff / ref.size());
        }
    std::printf(
        "  MSE over all pixels; rms (x) = root mean square error of T over the pixels"
        " that cross the medium.\n");
    std::printf(
        "  shared = mean((A-R)(B-R)) / MSE over the seeds' images A, B: the share of"
        " the error that is\n  the same for both seeds (bias); b/px = MSE of 2x2 block"
        " means / MSE of pixels (0.25 for\n  per-pixel noise, 1 for smooth structure);"
        " eff = 1 / (MSE x time), time the faster seed.\n");
}

//////////////////////////////////////// 2. Empty space

/// 27 blobs (1 - (d/r)^2 inside radius r) on a jittered 3x3x3 lattice in a cube of
/// side n voxels, r chosen so that about 5% of the blobs' bounding box is non-zero.
struct BlobField {
    int n;
    float r;
    std::vector<mlt::Vec3> centres;
    float operator()(int i, int j, int k) const {
        float v = 0;
        for (const mlt::Vec3& c : centres) {
            const float d2 =
                mlt::DistanceSquared(mlt::Vec3(i + 0.5f, j + 0.5f, k + 0.5f), c);
            v = std::max(v, 1 - d2 / (r * r));
        }
        return v;
    }
};

BlobField MakeBlobs(int n, double occupancy) {
    BlobField f{n, float(n * std::cbrt(occupancy / (27 * 4.18879))), {}};
    mlt::Rng rng(5);
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            for (int c = 0; c < 3; ++c) {
                // Corners touch the box's sides so the bounds are the whole cube.
                auto place = [&](int q) {
                    const float lo = f.r, hi = n - f.r, mid = 0.5f * n;
                    const float x = q == 0 ? lo : (q == 2 ? hi : mid);
                    return q == 1 ? x + (rng.Uniform() - 0.5f) * 0.3f * n : x;
                };
                const float x = place(a), y = place(b), z = place(c);
                f.centres.emplace_back(x, y, z);
            }
    return f;
}

void EmptySpaceSection(const TempDir& tmp) {
    std::printf(
        "\n== 2. Empty space: sparse grid vs the same grid marched densely"
        " (random_offset, 0.5 voxel,\n   1 thread, thread CPU time, fastest of 3 "
        "interleaved runs)\n");
    const int n = 192;
    const BlobField blobs = MakeBlobs(n, 0.05);
    const std::string file = (tmp.path / "blobs.vdb").string();
    uint64_t nonZero = 0;
    mlt::WriteVdbFromFunction(file, "density", {n, n, n},
                              mlt::Transform::Scale(mlt::Vec3(1.0f / n)),
                              [&](int i, int j, int k) {
                                  float v = blobs(i, j, k);
                                  nonZero += v > 0;
                                  return v > 0 ? v : 0.0f;
                              });
    // sigma_t = 12 * value: about optical depth 1.7 through a blob's centre.
    auto sparse = LoadVdb(file, 12);
    auto dense = std::make_shared<DenseMedium>(sparse, 12 * 1.0001f);
    std::printf(
        "  grid %d^3, 27 blobs of radius %.1f voxels: %.1f%% of the voxels non-zero;"
        " %zu macro cells of %d^3\n",
        n, blobs.r, 100.0 * nonZero / (double(n) * n * n), sparse->MacroCellCount(),
        sparse->MacroCellVoxels());

    const std::vector<mlt::Ray> rays = RaysThroughBox(sparse->Bounds(), 1.5f, 100000, 3);
    // Lookups per ray and the length inside spans, from an instrumented pass.
    auto count = [&](mlt::MediumPtr m, double* inSpans) {
        auto c = std::make_shared<CountingMedium>(m);
        mlt::MediaSet set = MakeSet(c, mlt::MarchMethod::RandomOffset, 0.5f);
        std::vector<mlt::MediaSet::Span> spans;
        double len = 0;
        for (const mlt::Ray& r : rays) {
            set.CollectSpans(r, mlt::kInfinity, &spans);
            for (const auto& s : spans) len += s.t1 - s.t0;
        }
        *inSpans = len;
        TimeTransmittance(set, rays);
        return double(c->calls) / rays.size();
    };
    double lenSparse, lenDense;
    const double lookSparse = count(sparse, &lenSparse),
                 lookDense = count(dense, &lenDense);
    const mlt::MediaSet sparseSet = MakeSet(sparse, mlt::MarchMethod::RandomOffset, 0.5f);
    const mlt::MediaSet denseSet = MakeSet(dense, mlt::MarchMethod::RandomOffset, 0.5f);
    TrRun a{0, 0}, b{0, 0}, dda{0, 0};
    for (int i = 0; i < kRepeats; ++i) {
        KeepFaster(&a, TimeTransmittance(sparseSet, rays));
        KeepFaster(&b, TimeTransmittance(denseSet, rays));
        KeepFaster(&dda, TimeSpans(sparseSet, rays));
    }
    std::printf(
        "  %zu rays through the box; the spans cover %.1f%% of the dense path length\n",
        rays.size(), 100 * lenSparse / lenDense);
    std::printf("  %-34s %9.3f M rays/s  %7.1f lookups/ray  mean T %.4f\n",
                "VdbMedium (macro-cell DDA)", rays.size() / a.seconds * 1e-6, lookSparse,
                a.meanT);
    std::printf("  %-34s %9.3f M rays/s  %7.1f lookups/ray  mean T %.4f\n",
                "dense (one span, global majorant)", rays.size() / b.seconds * 1e-6,
                lookDense, b.meanT);
    std::printf(
        "  sparse: %.2f us/ray, of which %.2f us collecting the spans (CollectSpans, the"
        " DDA); dense: %.2f us/ray\n",
        1e6 * a.seconds / rays.size(), 1e6 * dda.seconds / rays.size(),
        1e6 * b.seconds / rays.size());
    std::printf(
        "  speed-up sparse / dense: %.2fx  (target >= 5x); look-ups dense / sparse: "
        "%.1fx\n",
        b.seconds / a.seconds, lookDense / lookSparse);
}

//////////////////////////////////////// 3. Marcher rate vs a bare OpenVDB march

/// The bare march: for each ray, `count[i]` points equally spaced (random offset) over
/// the same interval [t0, t1], world -> index by a 3x4 affine map, BoxSampler through
/// one ValueAccessor, tau accumulated and exp'd. Returns seconds and the mean T.
TrRun BareMarch(const openvdb::FloatGrid& grid, float sigmaScale,
                const std::vector<mlt::Ray>& rays, const std::vector<int>& count,
                const std::vector<float>& t0, const std::vector<float>& t1) {
    const openvdb::Mat4d m =
        grid.transform().baseMap()->getAffineMap()->getMat4().inverse();  // row vectors
    openvdb::FloatGrid::ConstAccessor acc = grid.getConstAccessor();
    mlt::Rng rng(42);
    double sum = 0;
    const double start = ThreadCpuSeconds();
    for (size_t i = 0; i < rays.size(); ++i) {
        const mlt::Ray& r = rays[i];
        const int n = count[i];
        if (n == 0) {
            sum += 1;
            continue;
        }
        const float dt = (t1[i] - t0[i]) / n, u = rng.Uniform();
        double tau = 0;
        for (int k = 0; k < n; ++k) {
            const mlt::Vec3 p = r(t0[i] + (k + u) * dt);
            const openvdb::Vec3d x(
                p.x * m(0, 0) + p.y * m(1, 0) + p.z * m(2, 0) + m(3, 0),
                p.x * m(0, 1) + p.y * m(1, 1) + p.z * m(2, 1) + m(3, 1),
                p.x * m(0, 2) + p.y * m(1, 2) + p.z * m(2, 2) + m(3, 2));
            tau += openvdb::tools::BoxSampler::sample(acc, x) * sigmaScale * dt;
        }
        sum += std::exp(-tau);
    }
    return {ThreadCpuSeconds() - start, sum / rays.size()};
}

/// The same points as BareMarch, through VdbMedium::At (the library's own trilinear
/// look-up, without MediaSet): separates the marcher's overhead from the sampler's.
TrRun AtMarch(const mlt::Medium& medium, const std::vector<mlt::Ray>& rays,
              const std::vector<int>& count, const std::vector<float>& t0,
              const std::vector<float>& t1) {
    mlt::Rng rng(42);
    double sum = 0;
    const double start = ThreadCpuSeconds();
    for (size_t i = 0; i < rays.size(); ++i) {
        const int n = count[i];
        if (n == 0) {
            sum += 1;
            continue;
        }
        const float dt = (t1[i] - t0[i]) / n, u = rng.Uniform();
        double tau = 0;
        for (int k = 0; k < n; ++k)
            tau += medium.At(rays[i](t0[i] + (k + u) * dt)).sigma_s.r * dt;
        sum += std::exp(-tau);
    }
    return {ThreadCpuSeconds() - start, sum / rays.size()};
}

void MarcherRateSection(const TempDir& tmp) {
    std::printf(
        "\n== 3. Marcher steps per second vs a bare OpenVDB trilinear march"
        " (dense grid, 1 thread,\n   thread CPU time, fastest of 3 interleaved runs)\n");
    const int n = 128;
    const std::string file = (tmp.path / "dense.vdb").string();
    mlt::WriteVdbFromFunction(file, "density", {n, n, n},
                              mlt::Transform::Translate(mlt::Vec3(-1)) *
                                  mlt::Transform::Scale(mlt::Vec3(2.0f / n)),
                              [&](int i, int j, int k) {
                                  const float x = i * 0.11f, y = j * 0.07f, z = k * 0.13f;
                                  return 0.55f + 0.45f * std::sin(x) * std::cos(y + z);
                              });
    const float sigmaScale = 1.5f;
    auto vdb = LoadVdb(file, sigmaScale);
    const float step = 0.5f;
    const std::vector<mlt::Ray> rays = RaysThroughBox(vdb->Bounds(), 3, 40000, 9);

    // Instrumented pass: lookups per ray and the spans' hull [t0, t1].
    auto counter = std::make_shared<CountingMedium>(vdb);
    mlt::MediaSet counted = MakeSet(counter, mlt::MarchMethod::RandomOffset, step);
    std::vector<int> count(rays.size());
    std::vector<float> t0(rays.size(), 0), t1(rays.size(), 0);
    std::vector<mlt::MediaSet::Span> spans;
    mlt::Rng rng(42);
    double length = 0, spanCount = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        counted.CollectSpans(rays[i], mlt::kInfinity, &spans);
        if (!spans.empty()) {
            t0[i] = spans.front().t0;
            t1[i] = spans.back().t1;
            length += t1[i] - t0[i];
            spanCount += spans.size();
        }
        const uint64_t before = counter->calls;
        counted.Transmittance(rays[i], mlt::kInfinity, rng);
        count[i] = int(counter->calls - before);
    }
    double lookups = 0;
    for (int c : count) lookups += c;
    const double voxel = vdb->VoxelSize(), nominal = length / (step * voxel);

    const mlt::MediaSet set = MakeSet(vdb, mlt::MarchMethod::RandomOffset, step);
    openvdb::initialize();
    openvdb::io::File f(file);
    f.open();
    openvdb::FloatGrid::Ptr grid =
        openvdb::gridPtrCast<openvdb::FloatGrid>(f.readGrid("density"));
    f.close();
    TrRun marcher{0, 0}, bare{0, 0}, at{0, 0};
    for (int i = 0; i < kRepeats; ++i) {
        KeepFaster(&marcher, TimeTransmittance(set, rays));
        KeepFaster(&bare, BareMarch(*grid, sigmaScale, rays, count, t0, t1));
        KeepFaster(&at, AtMarch(*vdb, rays, count, t0, t1));
    }
    const double marcherRate = lookups / marcher.seconds,
                 bareRate = lookups / bare.seconds;
    std::printf(
        "  grid %d^3 fully dense, %zu rays, step %.1f voxel: %.1f lookups/ray, %.1f"
        " nominal steps/ray (length/step),\n  %.1f spans/ray (load %s)\n",
        n, rays.size(), step, lookups / rays.size(), nominal / rays.size(),
        spanCount / rays.size(), LoadAverage().c_str());
    std::printf("  %-42s %7.2f M lookups/s  mean T %.4f\n",
                "MediaSet::Transmittance, random_offset", marcherRate * 1e-6,
                marcher.meanT);
    std::printf("  %-42s %7.2f M lookups/s  mean T %.4f\n",
                "bare BoxSampler march, same points/ray", bareRate * 1e-6, bare.meanT);
    std::printf("  %-42s %7.2f M lookups/s  mean T %.4f\n",
                "bare loop over VdbMedium::At, same points", lookups / at.seconds * 1e-6,
                at.meanT);
    std::printf(
        "  marcher / bare BoxSampler: %.0f%%  (target >= 50%%); marcher / bare At loop:"
        " %.0f%%;\n  in nominal steps (length/step) the marcher does %.2f M steps/s\n",
        100 * marcherRate / bareRate, 100 * at.seconds / marcher.seconds,
        nominal / marcher.seconds * 1e-6);
    std::printf(
        "  note: VdbMedium::At reads a leaf's eight voxels directly when they share"
        " one leaf (BoxSampler's\n  arithmetic), so the library's look-up can be"
        " faster than the BoxSampler baseline.\n");
}

}  // namespace

int main(int argc, char** argv) {
    const double refBudget = argc > 1 ? std::atof(argv[1]) : 45;
    const std::string sections = argc > 2 ? argv[2] : "123";
    mlt::EnableFlushToZero();
    std::printf("media_bench: %d hardware threads, load average %s at start\n",
                mlt::HardwareThreads(), LoadAverage().c_str());
    TempDir tmp;
    auto start = Clock::now();
    if (sections.find('1') != std::string::npos) StrategiesSection(tmp, refBudget);
    if (sections.find('2') != std::string::npos) EmptySpaceSection(tmp);
    if (sections.find('3') != std::string::npos) MarcherRateSection(tmp);
    std::printf("\ntotal %.0f s, load average %s at the end\n", Seconds(start),
                LoadAverage().c_str());
    return 0;
}
