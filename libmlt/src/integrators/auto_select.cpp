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

namespace mlt {
namespace {

using Clock = std::chrono::steady_clock;

/// The pilot's share of a time limit, and its length without one (per integrator).
constexpr double kPilotShare = 0.1;
constexpr double kPilotSecondsEach = 0.5;
constexpr const char* kCandidates[] = {"pt", "bdpt", "mlt"};
constexpr int kCandidateCount = 3;
/// pt's and bdpt's pilots take at least this many samples a pixel, whatever the time,
/// so that their figures have halves to test (error_figure.h).
constexpr int kPilotMinSpp = 8;
/// ... unless that takes more than this many times the pilot's share.
constexpr double kPilotMaxStretch = 3;

/// A pilot's figure and how its time split: `startup` before the error starts to fall
/// as 1/time (mlt's direct image and bootstrap; 0 for pt and bdpt), `work` after.
struct Pilot {
    const char* name = "";
    ErrorFigure figure;
    double seconds = 0, startup = 0, work = 0;
    /// The image's mean over pixels and channels, and the variance of that mean.
    double mean = 0, meanVariance = 0;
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
};

std::string Describe(const Pilot& p, double budget) {
    char buf[300];
    const int n = std::snprintf(
        buf, sizeof buf,
        "rel_rmse %.4g in %.3f s (start-up %.3f s), reliable %s; predicted rel_rmse "
        "%.4g at %.3g s",
        p.figure.relRmse, p.seconds, p.startup, p.figure.reliable ? "yes" : "no",
        std::sqrt(p.Predicted(budget)), budget);
    if (p.missesLightOf && n > 0 && size_t(n) < sizeof buf)
        std::snprintf(buf + n, sizeof buf - size_t(n),
                      "; misses light: its mean is below %s's by %.1f standard errors",
                      p.missesLightOf, p.missZ);
    return buf;
}

/// The mean of `img` over pixels and channels and the variance of that mean: the
/// pixels' variances summed as if independent, and for mlt no less than b's share
/// (common to every pixel).
void MeasureMean(const Image& img, double bRelStdErr, Pilot* p) {
    double sum = 0, var = 0;
    for (size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            sum += img.pixels[i][c];
            if (img.HasVariance()) var += img.variance[i][c];
        }
    const double n = 3.0 * double(img.pixels.size());
    p->mean = n > 0 ? sum / n : 0;
    p->meanVariance = n > 0 ? var / (n * n) : 0;
    p->meanVariance = std::max(p->meanVariance, Sqr(bRelStdErr * p->mean));
}

/// Tails a pilot never sampled (a caustic pt cannot find) leave its image too dark
/// while its own figure looks fine; every integrator is unbiased, so a pilot whose
/// image mean lies below another's by more than the two-sided critical value (Sidak
/// over the pairs, alpha 1e-3) misses light and is not chosen.
void MarkMissingLight(Pilot (&pilots)[kCandidateCount]) {
    const double z = NormalTwoSidedCritical(
        SidakLevel(1e-3, kCandidateCount * (kCandidateCount - 1) / 2));
    for (Pilot& low : pilots)
        for (const Pilot& high : pilots) {
            if (&low == &high || !low.figure.valid || !high.figure.valid) continue;
            const double se = std::sqrt(low.meanVariance + high.meanVariance);
            const double d = se > 0 ? (high.mean - low.mean) / se : 0;
            if (d > z && d > low.missZ) {
                low.missesLightOf = high.name;
                low.missZ = d;
            }
        }
}

double MetaNumber(const Image& img, const char* key) {
    auto it = img.metadata.find(key);
    return it == img.metadata.end() ? 0 : std::atof(it->second.c_str());
}

Pilot RunPilot(const char* name, const Scene& scene, ThreadPool& pool,
               const RenderControl& control, double seconds) {
    RenderControl pilot;
    pilot.cancel = control.cancel;
    pilot.timeLimit = seconds;
    pilot.uncapped = true;
    pilot.minSpp = kPilotMinSpp;
    pilot.minSppTimeLimit = kPilotMaxStretch * seconds;
    const RenderResult r = MakeIntegrator(name, "", "")->Render(scene, pool, pilot);
    Pilot p;
    p.name = name;
    p.figure = r.stats.error;
    p.seconds = r.stats.seconds;
    p.work = p.seconds;
    MeasureMean(r.image, MetaNumber(r.image, "mlt/b_rel_stderr"), &p);
    if (std::string(name) == "mlt") {
        const double rate = MetaNumber(r.image, "mlt/mutations_per_second");
        p.work = rate > 0 ? double(r.stats.samples) / rate : 0;
        p.startup = std::max(0.0, p.seconds - p.work);
        const Camera& c = scene.GetCamera();
        const double asked = double(MltBootstrapSamples(
            scene.Render(), uint64_t(c.Width()) * uint64_t(c.Height())));
        const double taken = MetaNumber(r.image, "mlt/bootstrap_samples");
        p.startupFull =
            taken > 0 && taken < asked ? p.startup * asked / taken : p.startup;
    }
    return p;
}

/// The pilot with the lowest predicted error at `budget` among those with a figure
/// that do not miss light, else among all with a figure; bdpt when none has one.
const Pilot& Winner(const Pilot (&pilots)[kCandidateCount], double budget) {
    const Pilot* best = nullptr;
    for (bool strict : {true, false}) {
        for (const Pilot& p : pilots) {
            if (!p.figure.valid || !(p.figure.relRmse > 0) ||
                !std::isfinite(p.Predicted(budget)))
                continue;
            if (strict && p.missesLightOf) continue;
            if (!best || p.Predicted(budget) < best->Predicted(budget)) best = &p;
        }
        if (best) return *best;
    }
    return pilots[1];  // bdpt: every strategy, no start-up
}

}  // namespace

RenderResult AutoIntegrator::Render(const Scene& scene, ThreadPool& pool,
                                    const RenderControl& control) {
    const auto start = Clock::now();
    const double each = control.timeLimit > 0
                            ? kPilotShare * control.timeLimit / kCandidateCount
                            : kPilotSecondsEach;
    Pilot pilots[kCandidateCount];
    for (int i = 0; i < kCandidateCount; ++i)
        pilots[i] = RunPilot(kCandidates[i], scene, pool, control, each);
    // The budget the choice is for: the time limit, else the time the best pilot
    // predicts for the target error, else (a sample cap only) 20 times the pilot.
    double budget = control.timeLimit;
    if (!(budget > 0)) {
        budget = kCandidateCount * each * 20;
        const double target = scene.Render().targetError;
        if (target > 0)
            for (const Pilot& p : pilots)
                if (p.figure.reliable)
                    budget = std::min(budget, p.startupFull + p.Cost() / Sqr(target));
    }
    MarkMissingLight(pilots);
    const Pilot& winner = Winner(pilots, budget);

    RenderControl rest = control;
    const double spent = std::chrono::duration<double>(Clock::now() - start).count();
    if (control.timeLimit > 0) rest.timeLimit = std::max(1e-3, control.timeLimit - spent);
    RenderResult result = MakeIntegrator(winner.name, "", "")->Render(scene, pool, rest);
    result.image.metadata["auto/choice"] = winner.name;
    for (const Pilot& p : pilots)
        result.image.metadata[std::string("auto/pilot/") + p.name] = Describe(p, budget);
    result.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
}

}  // namespace mlt
