#pragma once
/// `auto` (docs/speed-accuracy.md): picks the integrator for the scene by measurement.
/// A pilot renders the scene with pt, bdpt and mlt for an equal share of a small budget
/// each (7.5% of the time limit in all; without one, 0.5 s each), uncapped, and reads
/// each pilot's own error figure (error_figure.h). The figure of merit is the inverse
/// efficiency relMSE x seconds, which a Monte Carlo estimator keeps about constant
/// as it runs; the lowest among the reliable figures wins (among all, when none is
/// reliable). The winner then renders the scene with the budget left and the scene's
/// own caps and target; the pilots' images are not kept.
///
/// Known bias of the choice: mlt's pilot pays its start-up (direct image, bootstrap),
/// which a long render spreads over more time, so a short pilot understates mlt.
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
