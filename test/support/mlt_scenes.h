#pragma once
/// Small scenes with participating media for the Metropolis tests, and helpers that
/// build the MLT context of a scene and sample start paths from its bootstrap.

#include <memory>
#include <string>
#include <vector>

#include "mlt/integrators/mlt/path_state.h"
#include "support/render.h"

namespace mlt::test {

/// Replaces every "{KEY}" in `text` by `value`.
std::string Fill(std::string text, const std::string& key, const std::string& value);

/// A 2 x 2 x 2 box (open front) of Lambert walls, a Ward floor, a glass sphere and a
/// mirror panel (Lambert instead when `specular` is false), lit by a ceiling area light
/// and a point light (outside the fog, so that estimators have finite variance), full of
/// a chromatic homogeneous fog. Placeholders: {W} {H} (film), {RENDER} (extra render
/// keys, a fragment starting with a comma).
std::string FogBoxScene(bool specular = true);
/// The same box with a procedural VDB blob instead of the fog (written to `dir`).
std::string VdbBoxScene(const std::string& dir, bool specular = true);
/// A scene description with its placeholders filled: `width` x `height` pixels and
/// the render keys `render` (a JSON fragment starting with a comma, or empty).
std::string Sized(const std::string& scene, int width, int height,
                  const std::string& render);

/// A scene, its cell media and the MLT context, built from JSON.
struct MltFixture {
    std::unique_ptr<const Scene> scene;
    std::unique_ptr<CellMedia> media;
    std::unique_ptr<MltContext> ctx;
};
MltFixture MakeMltFixture(const std::string& json, const std::string& directory = ".");
/// The same for a scene file of the source tree (e.g. "scenes/glass-in-fog.json") at
/// width x height pixels and max_depth `maxDepth`.
MltFixture MakeMltFixtureFromFile(const std::string& file, int width, int height,
                                  int maxDepth);

/// Up to `count` start paths: the strategies of the first bootstrap samples (seed),
/// each replayed into a full path with f > 0.
std::vector<MltPath> BootstrapPaths(const MltContext& ctx, int count, uint64_t seed);

/// `x` with vertex i replaced by `v`, the transmittances of its two edges recomputed
/// (visibility is not checked).
MltPath WithVertex(const MltContext& ctx, const MltPath& x, int i, const Vertex& v);
/// The surface vertex hit by the ray from `origin` along `d`; empty when none.
std::optional<Vertex> SurfaceHit(const MltContext& ctx, const Vec3& origin,
                                 const Vec3& d);

/// Builds and renders a parsed scene with the integrator its render block names.
RenderResult RenderDescription(const SceneDesc& desc, int threads = 0);

/// Mean and standard error of independent estimates (e.g. image means of runs with
/// different seeds).
PixelMean MeanOfRuns(const std::vector<double>& values);

}  // namespace mlt::test
