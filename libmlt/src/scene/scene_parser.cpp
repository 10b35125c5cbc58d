// Entry points of the scene parser: read the file, parse the JSON, check the top-level
// keys, and hand each section to its own parser (json_scene.h).

#include "mlt/scene/scene_parser.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "json_scene.h"
#include "mlt/core/error.h"
#include "mlt/core/version.h"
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
    while (text.size() <= kMaxSceneFileBytes &&
           (n = std::fread(buffer, 1, sizeof buffer, f)) > 0)
        text.append(buffer, n);
    bool failed = std::ferror(f) != 0;
    int error = errno;
    std::fclose(f);
    if (failed) fail(std::strerror(error));
    if (text.size() > kMaxSceneFileBytes)
        fail("it grew past the limit of " + FormatBytes(kMaxSceneFileBytes) +
             " while read");
    return text;
}

}  // namespace

const SceneOverride* FlagBehind(const std::vector<SceneOverride>& overrides,
                                const std::string& field) {
    for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
        const std::string& p = it->pointer;
        bool under = field.compare(0, p.size(), p) == 0 &&
                     (field.size() == p.size() || field[p.size()] == '/');
        if (under) return it->flag.empty() ? nullptr : &*it;
    }
    return nullptr;
}

InputError NamingFlag(const InputError& e, const std::string& fileLabel,
                      const std::vector<SceneOverride>& overrides) {
    const SceneOverride* flag =
        e.file() == fileLabel ? FlagBehind(overrides, e.field()) : nullptr;
    return flag ? InputError("", flag->flag, e.message()) : e;
}

SceneDesc ParseSceneFile(const std::string& path,
                         const std::vector<SceneOverride>& overrides,
                         std::optional<int> frame) {
    std::string text = ReadFile(path);
    return ParseSceneString(
        text, path, std::filesystem::path(path).parent_path().string(), overrides, frame);
}

namespace {

[[noreturn]] void FailOverride(const SceneOverride& o, const std::string& why) {
    throw InputError("", o.flag.empty() ? "--set" : o.flag,
                     "'" + o.pointer + "': " + why);
}

/// The JSON pointer's reference tokens, unescaped (RFC 6901).
std::vector<std::string> PointerTokens(const SceneOverride& o) {
    if (!o.pointer.empty() && o.pointer[0] != '/')
        FailOverride(o, "a JSON pointer starts with '/'");
    std::vector<std::string> tokens;
    for (size_t at = 0; at < o.pointer.size();) {
        const size_t end = std::min(o.pointer.find('/', at + 1), o.pointer.size());
        std::string t;
        for (size_t i = at + 1; i < end; ++i) {
            const char c = o.pointer[i];
            if (c != '~') {
                t += c;
            } else if (i + 1 < end &&
                       (o.pointer[i + 1] == '0' || o.pointer[i + 1] == '1')) {
                t += o.pointer[++i] == '0' ? '~' : '/';
            } else {
                FailOverride(o, "'~' must be followed by 0 or 1");
            }
        }
        tokens.push_back(t);
        at = end;
    }
    return tokens;
}

/// The array index `token` names, checked against `size` (`size` itself, or "-",
/// appends when `last`).
size_t ArrayIndex(const SceneOverride& o, const std::string& token, size_t size,
                  const std::string& at, bool last) {
    if (last && token == "-") return size;
    const bool digits = !token.empty() && token.size() <= 9 &&
                        token.find_first_not_of("0123456789") == std::string::npos &&
                        (token == "0" || token[0] != '0');
    if (!digits) FailOverride(o, "'" + token + "' is not an index of the array " + at);
    const size_t i = std::stoul(token);
    if (i < size || (last && i == size)) return i;
    FailOverride(o, "index " + token + " is past the end of " + at + ", which has " +
                        std::to_string(size) + " elements" +
                        (last ? " (" + at + "/" + std::to_string(size) + " or " + at +
                                    "/- appends one)"
                              : ""));
}

/// Sets the value at the override's pointer. Every token but the last must exist; the
/// last may add an object member or append to an array, never skip elements (which
/// would fill them with nulls, reported at the wrong index).
void ApplyOverride(json::Json& document, const SceneOverride& o) {
    json::Json value;
    try {
        value = json::ParseText(o.value, "");  // with its limits on depth and numbers
    } catch (const InputError& e) {
        // Not JSON: a plain string, such as a file path. JSON that breaks a limit
        // (nesting, a number past a double's range, a key twice) is an error.
        if (e.message().rfind("JSON syntax error", 0) != 0)
            FailOverride(o, "the value " + std::string(e.field().empty() ? "" : "at ") +
                                e.field() + (e.field().empty() ? "" : " ") +
                                "is refused: " + e.message());
        value = o.value;
    }
    json::Json* node = &document;
    std::string at;  // the pointer of *node, for messages
    const std::vector<std::string> tokens = PointerTokens(o);
    for (size_t k = 0; k < tokens.size(); ++k) {
        const std::string& t = tokens[k];
        const bool last = k + 1 == tokens.size();
        const std::string where = at.empty() ? "the scene" : at;
        if (node->is_array()) {
            const size_t i = ArrayIndex(o, t, node->size(), where, last);
            if (i == node->size()) node->push_back(nullptr);
            node = &(*node)[i];
        } else if (node->is_object()) {
            if (!last && !node->contains(t)) {
                // A flag creates the blocks it needs; --set must name existing ones,
                // so that a misspelt pointer is an error.
                if (o.flag.empty()) FailOverride(o, where + " has no '" + t + "'");
                (*node)[t] = json::Json::object();
            }
            node = &(*node)[t];
        } else {
            FailOverride(o, where + " is not an object or an array");
        }
        at += "/" + json::PointerToken(t);
    }
    *node = std::move(value);
}

}  // namespace

namespace {
SceneDesc ParseDocument(json::Json& document, const std::string& fileLabel,
                        const std::string& directory) {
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
    if (render) {
        scene.render = json::ParseRender(*render);
        json::Object block(*render);
        json::CheckRenderAgainstFilm(scene.render, scene.film, block);
    }
    if (materials) scene.materials = json::ParseMaterials(*materials);
    if (shapes) scene.shapes = json::ParseShapes(*shapes, scene.materials, directory);
    if (lights) scene.lights = json::ParseLights(*lights);
    if (media) scene.media = json::ParseMedia(*media, directory);
    return scene;
}

}  // namespace

namespace {

/// FNV-1a over `parts`, as 16 hex digits.
std::string HashOf(const std::vector<std::string>& parts) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (const std::string& part : parts)
        for (unsigned char c : part) h = (h ^ c) * 0x100000001b3ULL;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)h);
    return buf;
}

/// The hash of the document and the renderer's version.
std::string DocumentHash(const json::Json& document) {
    return HashOf({document.dump(), Version()});
}

/// The hash of the shapes, with each OBJ file's identity: a mesh rewritten between
/// two frames of a sequence is loaded again.
std::string SurfaceHash(const json::Json& document, const SceneDesc& scene) {
    std::vector<std::string> parts = {Version()};
    if (document.contains("shapes")) parts.push_back(document["shapes"].dump());
    for (const ShapeDesc& s : scene.shapes) {
        if (s.type != "obj") continue;
        std::error_code ec;
        const auto size = std::filesystem::file_size(s.file, ec);
        const auto time = std::filesystem::last_write_time(s.file, ec);
        parts.push_back(s.file + "\n" + std::to_string(size) + "\n" +
                        std::to_string(time.time_since_epoch().count()));
    }
    return HashOf(parts);
}

}  // namespace

SceneDesc ParseSceneString(const std::string& text, const std::string& fileLabel,
                           const std::string& directory,
                           const std::vector<SceneOverride>& overrides,
                           std::optional<int> frame) {
    json::Json document = json::ParseText(text, fileLabel);
    for (const SceneOverride& o : overrides) ApplyOverride(document, o);
    try {
        std::string placeholder;
        json::SubstituteFrames(document, "", frame, fileLabel, &placeholder);
        SceneDesc scene = ParseDocument(document, fileLabel, directory);
        scene.frame = frame;
        scene.framePlaceholder = placeholder;
        scene.hash = DocumentHash(document);
        scene.surfaceHash = SurfaceHash(document, scene);
        if (document.contains("render") && document["render"].is_object()) {
            document["render"].erase("threads");
            document["render"].erase("time_limit");
        }
        scene.renderHash = DocumentHash(document);
        return scene;
    } catch (const InputError& e) {
        throw NamingFlag(e, fileLabel, overrides);
    }
}

std::string ApplySceneOverrides(const std::string& text, const std::string& fileLabel,
                                const std::vector<SceneOverride>& overrides) {
    json::Json document = json::ParseText(text, fileLabel);
    for (const SceneOverride& o : overrides) ApplyOverride(document, o);
    return document.dump(2) + "\n";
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
