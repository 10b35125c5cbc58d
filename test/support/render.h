#pragma once
/// In-process rendering for tests: parse a scene from a JSON string, build, render.

#include <string>

#include "mlt/integrators/integrator.h"
#include "mlt/scene/scene_parser.h"

namespace mlt::test {

/// The marcher of the statistical tests on scenes/cloud-box.json: their sample counts
/// and the spreads they state were measured with it (the scene's own until 2026-12-22;
/// the scene now ships with delta tracking, docs/speed-accuracy.md).
inline const SceneOverride kCloudBoxTestMarcher{"/render/marcher/method",
                                                "\"random_offset\""};

/// Renders the scene in `json` (relative paths resolve against `directory`) with the
/// integrator its render block names, on `threads` threads.
RenderResult RenderSceneJson(const std::string& json, int threads = 0,
                             const std::string& directory = ".");

/// The same with `control` (a time limit, a pixel subset...).
RenderResult RenderSceneJsonWith(const std::string& json, const RenderControl& control,
                                 int threads = 0, const std::string& directory = ".");

/// Mean and standard error of one channel (-1 = luminance) over the pixels of `img`,
/// treating pixels as independent samples (true for pt: each has its own random stream).
struct PixelMean {
    double mean = 0, stdErr = 0;
};
PixelMean MeanOverPixels(const Image& img, int channel = -1);

/// Runs a command through the shell; returns its exit status and captures stderr.
struct CommandResult {
    int exitCode = -1;
    std::string output;  ///< stdout and stderr together
};
CommandResult RunCommand(const std::string& command);

}  // namespace mlt::test
