#include "mlt/integrators/auto_select.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "mlt/integrators/integrators.h"

namespace mlt {
namespace {

using Clock = std::chrono::steady_clock;

/// The pilot's share of a time limit, and its length without one (per integrator).
constexpr double kPilotShare = 0.075;
constexpr double kPilotSecondsEach = 0.5;
constexpr const char* kCandidates[] = {"pt", "bdpt", "mlt"};
constexpr int kCandidateCount = 3;

struct Pilot {
    const char* name;
    ErrorFigure figure;
    double seconds = 0;
    /// relMSE x seconds: lower is better; infinite without a finite figure.
    double Cost() const {
        const double c = figure.relMse * seconds;
        return figure.valid && std::isfinite(c) ? c
                                                : std::numeric_limits<double>::infinity();
    }
};

std::string Describe(const Pilot& p) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "rel_rmse %.4g rel_mse %.4g in %.3f s, cost %.4g, reliable %s",
                  p.figure.relRmse, p.figure.relMse, p.seconds, p.Cost(),
                  p.figure.reliable ? "yes" : "no");
    return buf;
}

Pilot RunPilot(const char* name, const Scene& scene, ThreadPool& pool,
               const RenderControl& control, double seconds) {
    RenderControl pilot;
    pilot.cancel = control.cancel;
    pilot.timeLimit = seconds;
    pilot.uncapped = true;
    RenderResult r = MakeIntegrator(name, "", "")->Render(scene, pool, pilot);
    return Pilot{name, r.stats.error, r.stats.seconds};
}

/// The pilot with the lowest cost among the reliable ones, else among all.
const Pilot& Winner(const Pilot (&pilots)[kCandidateCount]) {
    const Pilot* best = nullptr;
    for (bool needReliable : {true, false}) {
        for (const Pilot& p : pilots) {
            if (needReliable && !p.figure.reliable) continue;
            if (!best || p.Cost() < best->Cost()) best = &p;
        }
        if (best) break;
    }
    return *best;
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
    const Pilot& winner = Winner(pilots);

    RenderControl rest = control;
    const double spent = std::chrono::duration<double>(Clock::now() - start).count();
    if (control.timeLimit > 0) rest.timeLimit = std::max(1e-3, control.timeLimit - spent);
    RenderResult result = MakeIntegrator(winner.name, "", "")->Render(scene, pool, rest);
    result.image.metadata["auto/choice"] = winner.name;
    for (const Pilot& p : pilots)
        result.image.metadata[std::string("auto/pilot/") + p.name] = Describe(p);
    result.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
}

}  // namespace mlt
