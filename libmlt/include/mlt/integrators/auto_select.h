#pragma once
/// `auto` (docs/accuracy.md, docs/speed-accuracy.md): picks the integrator for the
/// scene by measurement. Pilots render the scene with mlt, pt and bdpt (in that order:
/// mlt's start-up, counted apart, absorbs the slow first milliseconds of fresh threads)
/// for 7.5% of the time limit in all (1.5 s without one), half of it mlt's (its start-up
/// comes before its first mutation), a quarter each pt's and bdpt's. pt and bdpt render
/// a subset of the pixels (integrator.h PixelSubset) sized by a probe so that 8 samples
/// a pixel, whose figure has halves to test, take half their share; their figure is that
/// of a whole render at those samples, its time their time scaled by pixels / subset.
/// Each pilot reads its own figure (error_figure.h). relRmse^2 x seconds is about
/// constant as a Monte Carlo render runs: from it each pilot predicts its error after
/// the budget (the time limit; else the time the best pilot predicts for the target
/// error; else 20 times the pilots), mlt's start-up (direct image, bootstrap) counted
/// apart, once. A figure whose halves disagree is taken to understate its MSE by its
/// larger half's share (1 to 2). A pilot whose image is darker than another's beyond
/// the noise on the pixels both rendered has missed a tail it never sampled (pt on a
/// caustic) and is not chosen. The lowest prediction wins; the winner renders the scene
/// with the time left and the scene's own caps and target. The pilots' images are not
/// kept.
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
