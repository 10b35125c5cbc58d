#pragma once
/// Internal to the scene parser (included only by libmlt/src/scene/*.cpp): a reader over
/// nlohmann::json that knows the JSON pointer of every value and which keys of each
/// object were asked for, so that every error names the exact field and an unknown key
/// comes with the closest known one.
///
/// Usage: wrap a value in `Object`, ask for each key the parser understands (`Find`,
/// `Require` or a typed getter with a default; asking records the key as known, present
/// or not), then call `RejectUnknownKeys`. All failures throw InputError(file, path,
/// ...).

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "mlt/core/math.h"
#include "mlt/core/spectrum.h"
#include "mlt/core/vec.h"
#include "mlt/scene/scene_desc.h"

namespace mlt::json {

using Json = nlohmann::ordered_json;  // keeps the file's key order for error reports

/// Parses JSON text. Throws InputError(file, "", "JSON syntax error at line L, column C:
/// ...") on a syntax error; InputError(file, path, ...) for a number that overflows a
/// double or a key given twice in one object.
Json ParseText(const std::string& text, const std::string& file);

/// 1-based line and column (counted in UTF-8 characters) of byte `offset` of `text`;
/// an offset at or past the end names the position just after the last character.
struct TextPos {
    int line = 1, column = 1;
};
TextPos LineColumn(const std::string& text, size_t offset);

/// Levenshtein distance (insertions, deletions, substitutions; bytes).
size_t EditDistance(const std::string& a, const std::string& b);
/// The candidate closest to `word` by edit distance, or "" when even the closest one
/// differs too much to be a plausible typo.
std::string ClosestMatch(const std::string& word,
                         const std::vector<std::string>& candidates);
/// A number as a user would write it: 0.5, 1e+20, -3.
std::string FormatNumber(double x);
/// "a, b, c".
std::string JoinList(const std::vector<std::string>& items);
/// One RFC 6901 reference token: '~' becomes "~0" and '/' becomes "~1".
std::string PointerToken(const std::string& key);

/// An interval of valid values; each end open or closed, infinite by default.
struct Range {
    double lo = -HUGE_VAL, hi = HUGE_VAL;
    bool loOpen = false, hiOpen = false;

    static Range Any() { return {}; }
    static Range Coordinate() {
        return Closed(-kMaxWorldCoordinate, kMaxWorldCoordinate);
    }
    static Range AtLeast(double lo) { return {lo, HUGE_VAL, false, false}; }
    static Range Above(double lo) { return {lo, HUGE_VAL, true, false}; }
    static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
    static Range Open(double lo, double hi) { return {lo, hi, true, true}; }
    static Range OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }
    bool Contains(double x) const;
    /// "must be >= 0", "must be > 0", "must be in (0, 180)", ...
    std::string Describe() const;
};

/// One value of the document with its JSON pointer. Cheap to copy; refers to the
/// document, which must outlive it.
class Value {
public:
    Value(const Json& json, std::string path, std::string file);

    const std::string& Path() const { return path_; }
    const std::string& File() const { return file_; }
    SourceLoc Loc() const { return {file_, path_}; }
    /// The JSON pointer of a member or an element of this value.
    std::string ChildPath(const std::string& key) const;
    std::string ChildPath(size_t index) const;
    /// Throws InputError(file, path, message).
    [[noreturn]] void Fail(const std::string& message) const;
    /// Fails with "expected <expected>, got <what this value is>".
    [[noreturn]] void FailExpected(const std::string& expected) const;

    bool IsObject() const { return json_->is_object(); }
    bool IsArray() const { return json_->is_array(); }
    bool IsNumber() const { return json_->is_number(); }
    const Json& Raw() const { return *json_; }

    /// A finite number inside `range`.
    double Number(const Range& range = Range::Any()) const;
    /// An integral number inside `range` and inside int's range.
    int Int(const Range& range = Range::Any()) const;
    /// A non-negative integer up to 2^64 - 1.
    uint64_t UInt64() const;
    bool Bool() const;
    std::string String() const;
    /// A string from `options`; otherwise fails with "unknown <what> '<v>'" plus the
    /// closest option and the list of options.
    std::string Choice(const std::vector<std::string>& options,
                       const std::string& what) const;
    /// An array of 3 finite numbers, or (with `allowScalar`) one number for all three;
    /// by default each within +-kMaxWorldCoordinate (positions, directions, scales).
    Vec3 Vector3(bool allowScalar = false,
                 const Range& range = Range::Coordinate()) const;
    /// An array of 2 numbers or one number for both, each inside `range`.
    Vec2 Vector2(const Range& range) const;
    /// A colour: an array of 3 numbers or one number (grey), each inside `range`.
    RGB Colour(const Range& range) const;
    /// Exactly `count` finite numbers.
    std::vector<double> Numbers(size_t count) const;
    /// The elements of an array.
    std::vector<Value> Elements() const;

private:
    /// "a string (\"abc\")", "an array of 2 values", ... for "got ..." messages.
    std::string Describe() const;
    Value Element(size_t index) const;

    const Json* json_;
    std::string path_, file_;
};

/// An object whose keys are checked: every key present must have been asked for.
class Object {
public:
    /// Fails unless `value` is an object.
    explicit Object(const Value& value);

    const Value& Self() const { return value_; }
    /// Records `key` as known; the member if present (a JSON null counts as present).
    std::optional<Value> Find(const std::string& key);
    /// Records `key` as known; fails with "missing required key" if absent (or, if a
    /// present unknown key looks like a typo of it, with the unknown-key error instead).
    Value Require(const std::string& key);
    /// The keys present, in file order (e.g. the names in `materials`).
    std::vector<std::string> Keys() const;
    /// Fails on the first present key never asked for, suggesting the closest known key.
    void RejectUnknownKeys() const;

    /// Typed getters: the member checked, or `fallback` when absent.
    double Number(const std::string& key, double fallback,
                  const Range& range = Range::Any());
    int Int(const std::string& key, int fallback, const Range& range = Range::Any());
    bool Bool(const std::string& key, bool fallback);
    std::string Choice(const std::string& key, const std::string& fallback,
                       const std::vector<std::string>& options, const std::string& what);
    Vec3 Vector3(const std::string& key, const Vec3& fallback);
    RGB Colour(const std::string& key, const RGB& fallback, const Range& range);

private:
    [[noreturn]] void FailUnknownKey(const std::string& key,
                                     const std::vector<std::string>& candidates) const;

    /// The members by key, built on the first look-up: ordered_json's own find is a
    /// linear search, which made objects of n keys (20,000 materials) cost n^2.
    const Json* Member(const std::string& key);

    Value value_;
    std::vector<std::string> known_;  ///< in the order asked, for suggestions
    std::unordered_set<std::string> knownSet_;
    std::unordered_map<std::string, const Json*> index_;
    bool indexed_ = false;
};

}  // namespace mlt::json
