#pragma once
/// `auto` (docs/accuracy.md, docs/speed-accuracy.md): picks the integrator for the
/// scene by measurement. A pilot renders the scene with pt, bdpt and mlt for an equal
/// share of a small budget each (10% of the time limit in all; 0.5 s each without
/// one), uncapped (pt and bdpt at least 8 samples a pixel, so that their figures have
/// halves, unless that takes more than 3 times their share), and reads each pilot's own
/// figure (error_figure.h). relRmse^2 x seconds is about constant as a Monte Carlo render
/// runs: from it each pilot predicts its error after the budget (the time limit; else the
/// time the best pilot predicts for the target error; else 20 times the pilot), mlt's
/// start-up (direct image, bootstrap) counted apart, once. A figure whose halves disagree
/// is taken to understate its MSE by its larger half's share (1 to 2). A pilot whose
/// image is darker than another's beyond the noise has missed a tail it never sampled
/// (pt on a caustic) and is not chosen. The lowest prediction wins; the winner renders
/// the scene with the time left and the scene's own caps and target. The pilots'
/// images are not kept.
///
/// Metadata: "auto/choice" and, per integrator, "auto/pilot/<name>": its estimated
/// relative RMSE, seconds, start-up, reliability, prediction, and whether it misses
/// light.

#include "mlt/integrators/integrator.h"

namespace mlt {

class AutoIntegrator : public Integrator {
public:
    RenderResult Render(const Scene& scene, ThreadPool& pool,
                        const RenderControl& control) override;
};

}  // namespace mlt
