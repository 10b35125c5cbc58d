// Entry points of the scene parser: read the file, parse the JSON, check the top-level
// keys, and hand each section to its own parser (json_scene.h).

#include "mlt/scene/scene_parser.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "json_scene.h"
#include "mlt/core/error.h"
#include "mlt/io/input_file.h"

namespace mlt {
namespace {

/// The whole file, or InputError(path, "", "cannot open scene file: <reason>").
std::string ReadFile(const std::string& path) {
    auto fail = [&](const std::string& reason) {
        throw InputError(path, "", "cannot open scene file: " + reason);
    };
    uint64_t bytes = 0;
    std::string problem = InputFileProblem(path, kMaxSceneFileBytes, &bytes);
    // A missing file keeps the system's wording ("No such file or directory").
    if (!problem.empty() && problem != "no such file") fail(problem);
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail(std::strerror(errno));
    std::string text;
    text.reserve(bytes);
    char buffer[65536];
    size_t n;
    // Never much past the limit, should the file grow while it is read.
    while (text.size() <= kMaxSceneFileBytes && (n = std::fread(buffer, 1, sizeof buffer, f)) > 0)
        text.append(buffer, n);
    bool failed = std::ferror(f) != 0;
    int error = errno;
    std::fclose(f);
    if (failed) fail(std::strerror(error));
    if (text.size() > kMaxSceneFileBytes)
        fail("it grew past the limit of " + FormatBytes(kMaxSceneFileBytes) + " while read");
    return text;
}

}  // namespace

SceneDesc ParseSceneFile(const std::string& path, const std::vector<SceneOverride>& overrides) {
    std::string text = ReadFile(path);
    return ParseSceneString(text, path, std::filesystem::path(path).parent_path().string(),
                            overrides);
}

namespace {

void ApplyOverride(json::Json& document, const SceneOverride& o) {
    json::Json value;
    try {
        value = json::Json::parse(o.value);
    } catch (const json::Json::parse_error&) {
        value = o.value;  // not JSON: a plain string, such as a file path
    }
    try {
        json::Json::json_pointer pointer(o.pointer);
        if (!pointer.empty() && !document.contains(pointer.parent_pointer()))
            throw InputError("", "--set", "'" + o.pointer + "' has no parent in the scene");
        document[pointer] = value;
    } catch (const json::Json::exception& e) {
        throw InputError("", "--set", "bad JSON pointer '" + o.pointer + "': " + e.what());
    }
}

}  // namespace

SceneDesc ParseSceneString(const std::string& text, const std::string& fileLabel,
                           const std::string& directory,
                           const std::vector<SceneOverride>& overrides) {
    json::Json document = json::ParseText(text, fileLabel);
    for (const SceneOverride& o : overrides) ApplyOverride(document, o);
    json::Object root(json::Value(document, "", fileLabel));

    // Look every section up first, so that a misspelt section name is reported before
    // the errors it causes elsewhere (shapes naming materials that seem not to exist).
    std::optional<json::Value> camera = root.Find("camera"), film = root.Find("film"),
                               render = root.Find("render"),
                               materials = root.Find("materials"),
                               shapes = root.Find("shapes"), lights = root.Find("lights"),
                               media = root.Find("media");
    root.RejectUnknownKeys();

    SceneDesc scene;
    scene.file = fileLabel;
    scene.directory = directory;
    // Absent sections keep their defaults and the pointer they would have had.
    scene.camera.loc = {fileLabel, "/camera"};
    scene.film.loc = {fileLabel, "/film"};
    scene.render.loc = {fileLabel, "/render"};
    scene.render.marcher.loc = {fileLabel, "/render/marcher"};
    if (camera) scene.camera = json::ParseCamera(*camera);
    if (film) scene.film = json::ParseFilm(*film);
    if (render) scene.render = json::ParseRender(*render);
    if (materials) scene.materials = json::ParseMaterials(*materials);
    if (shapes) scene.shapes = json::ParseShapes(*shapes, scene.materials, directory);
    if (lights) scene.lights = json::ParseLights(*lights);
    if (media) scene.media = json::ParseMedia(*media, directory);
    return scene;
}

namespace json {

Vec3 UnitVector(const Value& value) {
    Vec3 v = value.Vector3();
    double lengthSquared = double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z;
    if (!(lengthSquared > 1e-20) || !std::isfinite(lengthSquared))
        value.Fail("must be a non-zero direction");
    return v / float(std::sqrt(lengthSquared));
}

}  // namespace json
}  // namespace mlt
