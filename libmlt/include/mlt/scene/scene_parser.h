#pragma once
/// Stage 1 of 3 (parse -> build -> render): reads a scene file (JSON; every key is
/// documented in docs/scene-format.md) into a plain SceneDesc, checking every key, type
/// and range on the way. Assets such as .obj meshes are not opened here; their paths are
/// resolved and the mesh loader reports their errors. No third-party types; thread-safe
/// (no shared state).

#include <optional>
#include <string>
#include <vector>

#include "mlt/core/error.h"
#include "mlt/scene/scene_desc.h"

namespace mlt {

/// A command-line edit of the scene document before it is parsed (`--set`): the value
/// at JSON pointer `pointer` (e.g. "/media/0/file") is replaced by `value`, read as JSON
/// when it is valid JSON and as a string otherwise. Parents must exist.
/// A value replaced before parsing: `value` is JSON (or else a plain string) put at the
/// JSON pointer `pointer`, and then checked as if the file held it.
struct SceneOverride {
    std::string pointer, value;
    /// The command-line flag it came from ("" for --set): errors at or under `pointer`
    /// then name the flag instead of the file, and missing parent objects are created
    /// (--set requires the parent to exist, so that a misspelt pointer is an error).
    std::string flag = {};
};

/// The last override with a flag that set `field` (a JSON pointer) or a parent of it;
/// null when none did, or when a --set (no flag) did last.
const SceneOverride* FlagBehind(const std::vector<SceneOverride>& overrides,
                                const std::string& field);
/// `e` renamed to the flag behind its field when it is about the scene `fileLabel` and
/// a flag set that field (for checks made after parsing); `e` itself otherwise.
InputError NamingFlag(const InputError& e, const std::string& fileLabel,
                      const std::vector<SceneOverride>& overrides);

/// Reads and parses the scene file at `path`; relative asset paths are resolved against
/// the file's folder. Throws InputError(path, jsonPointer, message) when the file cannot
/// be read (empty pointer), on a JSON syntax error (empty pointer; the message gives line
/// and column), and for an unknown key (suggesting the closest known one), a wrong type,
/// a value out of range, an unknown `type` or material name, a missing required key or a
/// degenerate camera (pointer of the offending value, e.g. "/shapes/2/material").
/// `overrides` are applied in order first; a bad pointer is InputError("", "--set", ...).
/// With `frame`, every string's frame placeholders are replaced first
/// (SubstituteFrame; a malformed one is an error at its pointer); without, they stay
/// and SceneDesc::framePlaceholder says where the first is.
SceneDesc ParseSceneFile(const std::string& path,
                         const std::vector<SceneOverride>& overrides = {},
                         std::optional<int> frame = std::nullopt);

/// As ParseSceneFile, for JSON text in memory: `fileLabel` names it in errors and in
/// SceneDesc::file; relative asset paths are resolved against `directory` (left relative
/// to the working folder when `directory` is empty).
SceneDesc ParseSceneString(const std::string& json, const std::string& fileLabel,
                           const std::string& directory,
                           const std::vector<SceneOverride>& overrides = {},
                           std::optional<int> frame = std::nullopt);

/// The scene text `json` with `overrides` applied as ParseSceneString applies them,
/// pretty-printed: the document a render of `json` with those overrides reads (for
/// writing out a generated scene). Throws InputError as ParseSceneString does for bad
/// JSON or a bad override; the values themselves are not checked.
std::string ApplySceneOverrides(const std::string& json, const std::string& fileLabel,
                                const std::vector<SceneOverride>& overrides);

/// `text` with "{frame}" replaced by the frame number and "{frame:0N}" (N from 1 to
/// 9) by the number zero-padded to N digits; empty when a placeholder is malformed.
std::optional<std::string> SubstituteFrame(const std::string& text, int frame);
bool HasFramePlaceholder(const std::string& text);
/// The frames of a range, in order.
std::vector<int> FrameNumbers(const FrameRange& range);

}  // namespace mlt
