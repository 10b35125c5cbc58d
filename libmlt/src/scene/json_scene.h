#pragma once
/// Internal to the scene parser: one function per section of a scene file, each in its
/// own scene_parser_*.cpp. A new section (e.g. `media`) adds one declaration here, one
/// file, and one line in ParseSceneString (scene_parser.cpp).

#include <string>

#include "json_reader.h"
#include "mlt/core/transform.h"
#include "mlt/scene/scene_desc.h"

namespace mlt::json {

/// `camera`, `film`, `render` (scene_parser_settings.cpp).
CameraDesc ParseCamera(const Value& value);
FilmDesc ParseFilm(const Value& value);
RenderDesc ParseRender(const Value& value);
/// The render block's bounds that depend on the film (perturbation sizes, mutation
/// count).
void CheckRenderAgainstFilm(const RenderDesc& render, const FilmDesc& film,
                            Object& block);
/// Emitted radiance, intensity and irradiance: at most 1e30, so that an estimator's
/// weights (1 / pdf, up to ~1e8) times an emitter stay inside the float range (1e38 made
/// infinite samples).
inline Range EmissionRange() { return Range::Closed(0, 1e30); }
/// Largest worker thread count and perturbation size in pixels accepted.
constexpr int kMaxThreads = 4096;
constexpr double kMaxPerturbation = 65536;

/// `materials`: an object from name to material (scene_parser_materials.cpp).
std::map<std::string, MaterialDesc> ParseMaterials(const Value& value);

/// `shapes`: an array; every `material` must name one of `materials`
/// (scene_parser_shapes.cpp). Relative `file` paths are resolved against `directory`.
std::vector<ShapeDesc> ParseShapes(const Value& value,
                                   const std::map<std::string, MaterialDesc>& materials,
                                   const std::string& directory);

/// `lights`: an array (scene_parser_lights.cpp).
std::vector<LightDesc> ParseLights(const Value& value);

/// `media`: an array of homogeneous and vdb media (scene_parser_media.cpp). Relative
/// `file` paths are resolved against `directory`.
std::vector<MediumDesc> ParseMedia(const Value& value, const std::string& directory);
/// render.frames: "A-B[:STEP]" or "A".
FrameRange ParseFrames(const Value& value);
/// Frame placeholders of every string under `node` (frames.cpp).
void SubstituteFrames(Json& node, const std::string& at, std::optional<int> frame,
                      const std::string& file, std::string* firstPlaceholder);

/// A `transform` object: scale, rotate, translate, or a 4x4 row-major `matrix`
/// (scene_parser_transform.cpp).
Transform ParseTransform(const Value& value);

/// A non-zero direction, normalised; fails at `value` if its length is zero.
Vec3 UnitVector(const Value& value);

}  // namespace mlt::json
