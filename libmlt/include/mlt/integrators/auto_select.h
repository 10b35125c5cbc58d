#pragma once
/// `auto` (docs/speed-accuracy.md): picks the integrator for the scene by measurement.
/// A pilot renders the scene with pt, bdpt and mlt for an equal share of a small budget
/// each (7.5% of the time limit in all; without one, 0.5 s each), uncapped, and reads
/// each pilot's own error figure (error_figure.h). The figure of merit is the inverse
/// efficiency relRmse^2 x seconds, which a Monte Carlo estimator keeps about constant
/// as it runs, from which each pilot predicts its error after the budget (the time
/// limit; else the time the best pilot predicts for the target error; else 20 times
/// the pilot); mlt's start-up (direct image, bootstrap) is counted apart, once. The
/// lowest prediction wins among the pilots whose figure is reliable and whose image is
/// not darker than another's beyond the noise (a tail it never sampled: pt on a
/// caustic); among all when none is. The winner then renders the scene with the time
/// left and the scene's own caps and target; the pilots' images are not kept.
///
/// Metadata: "auto/choice" and, per integrator, "auto/pilot/<name>": its estimated
/// relative RMSE, seconds, relMSE x seconds and whether the figure was reliable.

#include "mlt/integrators/integrator.h"

namespace mlt {

class AutoIntegrator : public Integrator {
public:
    RenderResult Render(const Scene& scene, ThreadPool& pool,
                        const RenderControl& control) override;
};

}  // namespace mlt
