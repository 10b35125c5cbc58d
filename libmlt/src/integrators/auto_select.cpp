#include "mlt/integrators/auto_select.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "mlt/core/math.h"
#include "mlt/core/statistics.h"
#include "mlt/integrators/integrators.h"
#include "mlt/integrators/mlt.h"
#include "mlt/integrators/mlt/chain_groups.h"

namespace mlt {
namespace {

using Clock = std::chrono::steady_clock;

/// The pilots' share of a time limit, and their length without one, split between the
/// candidates by weight: mlt's pilot pays a start-up (direct image, bootstrap, chains'
/// set-up) before its first mutation, and pt's and bdpt's fit any scene by rendering a
/// subset of the pixels.
constexpr double kPilotShare = 0.075;
constexpr double kPilotSeconds = 1.5;
constexpr const char* kCandidates[] = {"mlt", "pt", "bdpt"};
constexpr double kCandidateWeights[] = {0.5, 0.25, 0.25};
constexpr int kCandidateCount = 3;
/// pt's and bdpt's pilots take at least this many samples a pixel, whatever the time,
/// so that their figures have halves to test (error_figure.h).
constexpr int kPilotMinSpp = 8;
/// ... unless that takes more than this many times the pilot's share.
constexpr double kPilotMaxStretch = 3;
/// pt's and bdpt's pilots render a subset of the pixels (PilotSubset): its 8 samples a
/// pixel take this share of the time left after the probes, the second probe this share
/// of the pilot's time.
constexpr double kPilotFit = 0.5;
constexpr double kProbeShare = 0.1;
constexpr double kMinProbePixels = 256;
/// At least this many pixels: with 256, bdpt's figure on cloud-box (a few of the lamp's
/// edge pixels carry the error) came out about 1.4 x below its whole image's.
constexpr uint64_t kMinPilotPixels = 1024;

/// A pilot's figure and how its time split: `startup` before the error starts to fall
/// as 1/time (mlt's direct image and bootstrap; 0 for pt and bdpt), `work` after.
struct Pilot {
    const char* name = "";
    ErrorFigure figure;
    /// `work`: the seconds the pilot's figure stands for, as if of the whole image.
    double seconds = 0, startup = 0, work = 0;
    /// The pixels it rendered (pt, bdpt), its image, and (mlt) b's relative standard
    /// error.
    PixelSubset subset;
    Image image;
    double bRelStdErr = 0;
    /// Another pilot's image is brighter beyond the noise: this one misses light.
    const char* missesLightOf = nullptr;
    double missZ = 0;

    /// The start-up a render of `budget` seconds would pay (mlt: its bootstrap, cut at
    /// MltStartup::kBootstrap of the budget, grown to the samples asked for when the
    /// pilot cut it).
    double startupFull = 0;

    /// relRmse^2 x work: about constant as the render runs; infinite without a finite
    /// figure. A figure whose halves disagree counts as understating its MSE by the
    /// larger half's share (error_figure.h: 1 to 2).
    double Cost() const {
        // No work after the start-up (mlt: no chain ran) predicts nothing.
        if (!(work > 0)) return std::numeric_limits<double>::infinity();
        const double spread = figure.reliable ? 1 : figure.halvesSpread;
        const double c = Sqr(figure.relRmse) * spread * work;
        return figure.valid && std::isfinite(c) ? c
                                                : std::numeric_limits<double>::infinity();
    }
    /// The predicted relRmse^2 after `budget` seconds.
    double Predicted(double budget) const {
        const double left =
            budget - std::min(startupFull, budget * MltStartup::kBootstrap);
        return Cost() / std::max(left, 1e-9);
    }
    bool IsMlt() const { return std::string(name) == "mlt"; }
    /// The predicted relRmse after `budget` seconds as the race between the pilots
    /// compares it: pt's and bdpt's as predicted (their figures come from thousands of
    /// independent samples), mlt's at its upper bound (kBoundConfidence) with the 7
    /// degrees of freedom of its 8 groups. A time-limited mlt pilot runs its chains'
    /// first rounds in order, 8 per thread at a time: on 2 threads about 16 chains (2 a
    /// group) make its image; their spread from chain to chain is heavy tailed (a chain
    /// that finds the caustic), and 8 groups' sample variance of it is low more often
    /// than not: on volume-caustic mlt's pilot predicted 0.14 where its render ended at
    /// 0.26, bdpt's 0.14 to 0.17 where it ended at 0.17, and `auto` chose mlt.
    double Raced(double budget) const {
        const double e = std::sqrt(Predicted(budget));
        return IsMlt() ? RelRmseUpperBound(e, ChainGroups::kMaxGroups - 1) : e;
    }
};

/// ", one pixel in k" for a subset, else "".
std::string Pixels(const PixelSubset& s) {
    return s.Active() ? ", one pixel in " + std::to_string(s.stride) : "";
}

std::string Describe(const Pilot& p, double budget) {
    char buf[360];
    const int n = std::snprintf(
        buf, sizeof buf,
        "rel_rmse %.4g in %.3f s (start-up %.3f s%s), reliable %s; predicted rel_rmse "
        "%.4g at %.3g s, raced at %.4g",
        p.figure.relRmse, p.seconds, p.startup, Pixels(p.subset).c_str(),
        p.figure.reliable ? "yes" : "no", std::sqrt(p.Predicted(budget)), budget,
        p.Raced(budget));
    if (p.missesLightOf && n > 0 && size_t(n) < sizeof buf)
        std::snprintf(buf + n, sizeof buf - size_t(n),
                      "; misses light: its mean is below %s's by %.1f standard errors",
                      p.missesLightOf, p.missZ);
    return buf;
}

/// The mean of p's image over the pixels of `over` and channels, and the variance of
/// that mean: the pixels' variances summed as if independent, and for mlt no less than
/// b's share (common to every pixel).
struct Mean {
    double mean = 0, variance = 0;
};
Mean MeanOver(const Pilot& p, const PixelSubset& over) {
    const Image& img = p.image;
    double sum = 0, var = 0, n = 0;
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        if (!over.Contains(i)) continue;
        n += 3;
        for (int c = 0; c < 3; ++c) {
            sum += img.pixels[i][c];
            if (img.HasVariance()) var += img.variance[i][c];
        }
    }
    Mean m;
    m.mean = n > 0 ? sum / n : 0;
    m.variance = std::max(n > 0 ? var / (n * n) : 0, Sqr(p.bRelStdErr * m.mean));
    return m;
}

/// Tails a pilot never sampled (a caustic pt cannot find) leave its image too dark
/// while its own figure looks fine; every integrator is unbiased, so a pilot whose
/// image mean lies below another's by more than the two-sided critical value (Sidak
/// over the pairs, alpha 1e-3) misses light and is not chosen. Two pilots are compared
/// on the pixels both rendered (the smaller subset: subsets nest).
/// By how many standard errors the image mean of `low` lies below that of `high`, on
/// the pixels both rendered (0 unless both have a figure).
double DarkerBy(const Pilot& low, const Pilot& high) {
    if (&low == &high || !low.figure.valid || !high.figure.valid) return 0;
    const PixelSubset& both =
        low.subset.stride > high.subset.stride ? low.subset : high.subset;
    const Mean a = MeanOver(low, both), b = MeanOver(high, both);
    const double se = std::sqrt(a.variance + b.variance);
    return se > 0 ? (b.mean - a.mean) / se : 0;
}

double MissingLightCritical() {
    return NormalTwoSidedCritical(
        SidakLevel(1e-3, kCandidateCount * (kCandidateCount - 1) / 2));
}

void MarkMissingLight(Pilot (&pilots)[kCandidateCount]) {
    const double z = MissingLightCritical();
    for (Pilot& low : pilots) {
        low.missesLightOf = nullptr;
        low.missZ = 0;
        for (const Pilot& high : pilots) {
            const double d = DarkerBy(low, high);
            if (d > z && d > low.missZ) {
                low.missesLightOf = high.name;
                low.missZ = d;
            }
        }
    }
}

double MetaNumber(const Image& img, const char* key) {
    auto it = img.metadata.find(key);
    return it == img.metadata.end() ? 0 : std::atof(it->second.c_str());
}

uint64_t PixelCount(const Scene& scene) {
    const Camera& c = scene.GetCamera();
    return uint64_t(c.Width()) * uint64_t(c.Height());
}

/// A probe's or pilot's control: the user's cancel flag, no sample cap, at least
/// `minSpp` samples a pixel of `subset` unless that takes `minSppTimeLimit`.
RenderControl PilotControl(const RenderControl& control, PixelSubset subset,
                           double timeLimit, int minSpp, double minSppTimeLimit) {
    RenderControl c;
    c.cancel = control.cancel;
    c.timeLimit = timeLimit;
    c.uncapped = true;
    c.minSpp = minSpp;
    c.minSppTimeLimit = minSppTimeLimit;
    c.subset = subset;
    return c;
}

/// One sample in each pixel of `subset`: its time (the pixel loop's) and samples.
struct Probe {
    double seconds = 0;
    uint64_t samples = 0;
};
Probe RunProbe(const char* name, const Scene& scene, ThreadPool& pool,
               const RenderControl& control, PixelSubset subset, double seconds) {
    // A time limit of 1e-9 stops after the first pass, which runs whole.
    const RenderResult r =
        MakeIntegrator(name, "", "")
            ->Render(scene, pool, PilotControl(control, subset, 1e-9, 1, seconds));
    return {r.stats.seconds, r.stats.samples};
}

/// The pixels a pt or bdpt pilot of `seconds` renders: the subset whose kPilotMinSpp
/// samples take kPilotFit of the time left after the probes (the whole image when it
/// fits, at least kMinPilotPixels pixels). The time of a sample comes from two probes of
/// one sample a pixel: the first, on kMinProbePixels pixels, pays the set-up of the
/// first renders on fresh threads (measured: about 15 ms, several times its samples'
/// time on cloud-box) and sizes the second to kProbeShare of `seconds`, which gives the
/// time. Their time goes to `spent`.
PixelSubset PilotSubset(const char* name, const Scene& scene, ThreadPool& pool,
                        const RenderControl& control, double seconds, double* spent) {
    const uint64_t pixels = PixelCount(scene);
    auto stride = [&](double n) {
        return PixelSubset{int(std::clamp(double(pixels) / n, 1.0, double(pixels))),
                           scene.Render().seed};
    };
    const Probe first =
        RunProbe(name, scene, pool, control, stride(kMinProbePixels), seconds);
    *spent += first.seconds;
    if (first.samples == 0) return {};
    Probe last = first;
    const PixelSubset second =
        stride(kProbeShare * seconds * double(first.samples) / first.seconds);
    if (second.stride < stride(double(first.samples)).stride) {
        last = RunProbe(name, scene, pool, control, second, seconds);
        *spent += last.seconds;
    }
    if (last.samples == 0) return {};
    const double perSample = last.seconds / double(last.samples);
    const double left = std::max(seconds - *spent, 1e-3);
    const double k =
        std::ceil(kPilotMinSpp * perSample * double(pixels) / (kPilotFit * left));
    const double maxStride = std::max(1.0, double(pixels / kMinPilotPixels));
    return PixelSubset{int(std::clamp(k, 1.0, maxStride)), scene.Render().seed};
}

Pilot RunPilot(const char* name, const Scene& scene, ThreadPool& pool,
               const RenderControl& control, double seconds) {
    const bool isMlt = std::string(name) == "mlt";
    double probeSeconds = 0;
    const PixelSubset subset =
        isMlt ? PixelSubset{}
              : PilotSubset(name, scene, pool, control, seconds, &probeSeconds);
    const double timeLimit = std::max(seconds - probeSeconds, 1e-3);
    RenderResult r = MakeIntegrator(name, "", "")
                         ->Render(scene, pool,
                                  PilotControl(control, subset, timeLimit, kPilotMinSpp,
                                               kPilotMaxStretch * timeLimit));
    Pilot p;
    p.name = name;
    p.subset = subset;
    p.figure = r.stats.error;
    p.seconds = probeSeconds + r.stats.seconds;
    const uint64_t pixels = PixelCount(scene);
    p.work = r.stats.seconds * double(pixels) /
             double(std::max<uint64_t>(1, p.subset.Count(pixels)));
    p.bRelStdErr = MetaNumber(r.image, "mlt/b_rel_stderr");
    if (isMlt) {
        const double rate = MetaNumber(r.image, "mlt/mutations_per_second");
        p.work = rate > 0 ? double(r.stats.samples) / rate : 0;
        p.startup = std::max(0.0, p.seconds - p.work);
        const double asked = double(MltBootstrapSamples(scene.Render(), pixels));
        const double taken = MetaNumber(r.image, "mlt/bootstrap_samples");
        p.startupFull =
            taken > 0 && taken < asked ? p.startup * asked / taken : p.startup;
    }
    p.image = std::move(r.image);
    return p;
}

/// A chosen pilot whose image mean lies below another's by more than this many
/// standard errors, but not beyond the missing-light test's critical value, is looked
/// at again (SecondLook). Two unbiased pilots differ so much with probability 0.046.
constexpr double kSuspectZ = 2;

/// The index of the pilot whose image is brighter than the winner's by kSuspectZ to
/// the critical value, the largest such difference; -1 when there is none.
int Suspect(const Pilot (&pilots)[kCandidateCount], const Pilot& winner) {
    const double z = MissingLightCritical();
    int found = -1;
    double worst = kSuspectZ;
    for (int i = 0; i < kCandidateCount; ++i) {
        const double d = DarkerBy(winner, pilots[i]);
        if (d > worst && d <= z) {
            found = i;
            worst = d;
        }
    }
    return found;
}

/// The pilot with the lowest predicted error at `budget` as raced (Pilot::Raced)
/// among those with a figure that do not miss light, else among all with a figure;
/// bdpt when none has one.
const Pilot& Winner(const Pilot (&pilots)[kCandidateCount], double budget) {
    const Pilot* best = nullptr;
    for (bool strict : {true, false}) {
        for (const Pilot& p : pilots) {
            if (!p.figure.valid || !(p.figure.relRmse > 0) ||
                !std::isfinite(p.Predicted(budget)))
                continue;
            if (strict && p.missesLightOf) continue;
            if (!best || p.Raced(budget) < best->Raced(budget)) best = &p;
        }
        if (best) return *best;
    }
    return pilots[2];  // bdpt: every strategy, no start-up
}

}  // namespace

RenderResult AutoIntegrator::Render(const Scene& scene, ThreadPool& pool,
                                    const RenderControl& control) {
    const auto start = Clock::now();
    const double total =
        control.timeLimit > 0 ? kPilotShare * control.timeLimit : kPilotSeconds;
    Pilot pilots[kCandidateCount];
    for (int i = 0; i < kCandidateCount; ++i)
        pilots[i] =
            RunPilot(kCandidates[i], scene, pool, control, total * kCandidateWeights[i]);
    // The budget the choice is for: the time limit, else the time the best pilot
    // predicts for the target error, else (a sample cap only) 20 times the pilots.
    double budget = control.timeLimit;
    if (!(budget > 0)) {
        budget = total * 20;
        const double target = scene.Render().targetError;
        if (target > 0)
            for (const Pilot& p : pilots)
                if (p.figure.reliable)
                    budget = std::min(budget, p.startupFull + p.Cost() / Sqr(target));
    }
    MarkMissingLight(pilots);
    const Pilot* winner = &Winner(pilots, budget);
    // A second look where the test could not decide (a caustic that a short pilot
    // seldom samples: glass-in-fog's sun through the glass, seen by pt only when a
    // BSDF sample hits the sun's disk): the winner's and the brighter pilot's again, at
    // twice their time, and the choice made on those alone. Their first samples repeat
    // the first pilots'; the false-alarm rate of the two tests together is at most
    // twice the test's.
    std::string secondLook;
    if (const int i = Suspect(pilots, *winner); i >= 0) {
        const int w = int(winner - pilots);
        secondLook = std::string(kCandidates[w]) + "," + kCandidates[i];
        for (int k : {w, i})
            pilots[k] = RunPilot(kCandidates[k], scene, pool, control,
                                 2 * total * kCandidateWeights[k]);
        MarkMissingLight(pilots);
        winner = &Winner(pilots, budget);
    }

    RenderControl rest = control;
    const double spent = std::chrono::duration<double>(Clock::now() - start).count();
    if (control.timeLimit > 0) rest.timeLimit = std::max(1e-3, control.timeLimit - spent);
    RenderResult result = MakeIntegrator(winner->name, "", "")->Render(scene, pool, rest);
    result.image.metadata["auto/choice"] = winner->name;
    if (!secondLook.empty()) result.image.metadata["auto/second_look"] = secondLook;
    for (const Pilot& p : pilots)
        result.image.metadata[std::string("auto/pilot/") + p.name] = Describe(p, budget);
    result.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
}

}  // namespace mlt
