// The checked reader over a parsed document: typed access with range checks (Value) and
// objects that reject keys nobody asked for (Object).

#include "json_reader.h"

#include <algorithm>
#include <climits>
#include <sstream>

#include "mlt/core/error.h"

namespace mlt::json {
namespace {

std::string Quoted(const std::vector<std::string>& items) {
    std::vector<std::string> q;
    for (const std::string& s : items) q.push_back("'" + s + "'");
    return JoinList(q);
}

}  // namespace

std::string FormatNumber(double x) {
    std::ostringstream os;
    os << x;
    return os.str();
}

// ---------------------------------------------------------------------------- Range

bool Range::Contains(double x) const {
    bool aboveLo = loOpen ? x > lo : x >= lo;
    bool belowHi = hiOpen ? x < hi : x <= hi;
    return aboveLo && belowHi;
}

std::string Range::Describe() const {
    bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
    if (hasLo && hasHi) {
        return "must be in " + std::string(loOpen ? "(" : "[") + FormatNumber(lo) + ", " +
               FormatNumber(hi) + (hiOpen ? ")" : "]");
    }
    if (hasLo)
        return std::string("must be ") + (loOpen ? "> " : ">= ") + FormatNumber(lo);
    if (hasHi)
        return std::string("must be ") + (hiOpen ? "< " : "<= ") + FormatNumber(hi);
    return "must be finite";
}

// ---------------------------------------------------------------------------- Value

Value::Value(const Json& json, std::string path, std::string file)
    : json_(&json), path_(std::move(path)), file_(std::move(file)) {}

std::string Value::ChildPath(const std::string& key) const {
    return path_ + "/" + PointerToken(key);
}

std::string Value::ChildPath(size_t index) const {
    return path_ + "/" + std::to_string(index);
}

void Value::Fail(const std::string& message) const {
    throw InputError(file_, path_, message);
}

void Value::FailExpected(const std::string& expected) const {
    Fail("expected " + expected + ", got " + Describe());
}

std::string Value::Describe() const {
    switch (json_->type()) {
        case Json::value_t::null:
            return "null";
        case Json::value_t::boolean:
            return std::string("a boolean (") + json_->dump() + ")";
        case Json::value_t::string: {
            std::string s = json_->dump();
            return "a string (" + (s.size() > 40 ? s.substr(0, 37) + "...\"" : s) + ")";
        }
        case Json::value_t::array:
            return "an array of " + std::to_string(json_->size()) + " values";
        case Json::value_t::object:
            return "an object";
        default:
            return "the number " + json_->dump();
    }
}

double Value::Number(const Range& range) const {
    if (!json_->is_number()) FailExpected("a number");
    double x = json_->get<double>();
    if (!std::isfinite(x)) Fail("must be finite");
    if (!range.Contains(x)) Fail(range.Describe() + ", got " + FormatNumber(x));
    return x;
}

int Value::Int(const Range& range) const {
    if (!json_->is_number()) FailExpected("an integer");
    double x = json_->get<double>();
    if (!std::isfinite(x) || std::floor(x) != x) FailExpected("an integer");
    if (!range.Contains(x)) Fail(range.Describe() + ", got " + FormatNumber(x));
    if (x > double(INT_MAX))
        Fail("must be at most " + std::to_string(INT_MAX) + ", got " + FormatNumber(x));
    if (x < double(INT_MIN))
        Fail("must be at least " + std::to_string(INT_MIN) + ", got " + FormatNumber(x));
    return static_cast<int>(x);
}

uint64_t Value::UInt64() const {
    if (json_->is_number_unsigned()) return json_->get<uint64_t>();
    if (json_->is_number_integer()) Fail("must be >= 0, got " + json_->dump());
    if (json_->is_number_float()) {
        double x = json_->get<double>();
        if (std::floor(x) == x && x >= 0 && x < 18446744073709551616.0)
            return uint64_t(x);
    }
    FailExpected("a non-negative integer");
}

bool Value::Bool() const {
    if (!json_->is_boolean()) FailExpected("true or false");
    return json_->get<bool>();
}

std::string Value::String() const {
    if (!json_->is_string()) FailExpected("a string");
    return json_->get<std::string>();
}

std::string Value::Choice(const std::vector<std::string>& options,
                          const std::string& what) const {
    std::string s = String();
    if (std::find(options.begin(), options.end(), s) != options.end()) return s;
    std::string closest = ClosestMatch(s, options);
    std::string hint = closest.empty() ? "" : "; did you mean '" + closest + "'?";
    Fail("unknown " + what + " '" + s + "'" + hint + " (known: " + JoinList(options) +
         ")");
}

Value Value::Element(size_t index) const {
    return Value((*json_)[index], ChildPath(index), file_);
}

Vec3 Value::Vector3(bool allowScalar, const Range& range) const {
    if (allowScalar && json_->is_number()) return Vec3(float(Number(range)));
    if (!json_->is_array() || json_->size() != 3) {
        FailExpected(allowScalar ? "an array of 3 numbers or a single number"
                                 : "an array of 3 numbers");
    }
    return Vec3(float(Element(0).Number(range)), float(Element(1).Number(range)),
                float(Element(2).Number(range)));
}

Vec2 Value::Vector2(const Range& range) const {
    if (json_->is_number()) {
        float s = float(Number(range));
        return Vec2(s, s);
    }
    if (!json_->is_array() || json_->size() != 2)
        FailExpected("an array of 2 numbers or a single number");
    return Vec2(float(Element(0).Number(range)), float(Element(1).Number(range)));
}

RGB Value::Colour(const Range& range) const {
    if (json_->is_number()) return RGB(float(Number(range)));
    if (!json_->is_array() || json_->size() != 3)
        FailExpected("an array of 3 numbers or a single number");
    return RGB(float(Element(0).Number(range)), float(Element(1).Number(range)),
               float(Element(2).Number(range)));
}

std::vector<double> Value::Numbers(size_t count) const {
    if (!json_->is_array() || json_->size() != count)
        FailExpected("an array of " + std::to_string(count) + " numbers");
    std::vector<double> v;
    for (size_t i = 0; i < count; ++i) v.push_back(Element(i).Number());
    return v;
}

std::vector<Value> Value::Elements() const {
    if (!json_->is_array()) FailExpected("an array");
    std::vector<Value> v;
    for (size_t i = 0; i < json_->size(); ++i) v.push_back(Element(i));
    return v;
}

// ---------------------------------------------------------------------------- Object

Object::Object(const Value& value) : value_(value) {
    if (!value.IsObject()) value.FailExpected("an object");
}

const Json* Object::Member(const std::string& key) {
    if (!indexed_) {
        const Json& raw = value_.Raw();
        index_.reserve(raw.size());
        for (auto it = raw.begin(); it != raw.end(); ++it) index_.emplace(it.key(), &*it);
        indexed_ = true;
    }
    auto it = index_.find(key);
    return it == index_.end() ? nullptr : it->second;
}

std::optional<Value> Object::Find(const std::string& key) {
    if (knownSet_.insert(key).second) known_.push_back(key);
    const Json* member = Member(key);
    if (!member) return std::nullopt;
    return Value(*member, value_.ChildPath(key), value_.File());
}

Value Object::Require(const std::string& key) {
    if (std::optional<Value> v = Find(key)) return *v;
    // A present key that nobody asked for and that looks like this one is a typo.
    for (const std::string& present : Keys()) {
        if (knownSet_.count(present) == 0 && ClosestMatch(present, {key}) == key)
            FailUnknownKey(present, {key});
    }
    throw InputError(value_.File(), value_.ChildPath(key),
                     "missing required key '" + key + "'");
}

std::vector<std::string> Object::Keys() const {
    std::vector<std::string> keys;
    for (auto it = value_.Raw().begin(); it != value_.Raw().end(); ++it)
        keys.push_back(it.key());
    return keys;
}

void Object::RejectUnknownKeys() const {
    for (const std::string& key : Keys()) {
        if (knownSet_.count(key) == 0) FailUnknownKey(key, known_);
    }
}

void Object::FailUnknownKey(const std::string& key,
                            const std::vector<std::string>& candidates) const {
    std::string closest = ClosestMatch(key, candidates);
    std::string message = "unknown key '" + key + "'";
    if (!closest.empty())
        message += "; did you mean '" + closest + "'?";
    else if (!candidates.empty())
        message += "; known keys here: " + Quoted(candidates);
    throw InputError(value_.File(), value_.ChildPath(key), message);
}

double Object::Number(const std::string& key, double fallback, const Range& range) {
    std::optional<Value> v = Find(key);
    return v ? v->Number(range) : fallback;
}

int Object::Int(const std::string& key, int fallback, const Range& range) {
    std::optional<Value> v = Find(key);
    return v ? v->Int(range) : fallback;
}

bool Object::Bool(const std::string& key, bool fallback) {
    std::optional<Value> v = Find(key);
    return v ? v->Bool() : fallback;
}

std::string Object::Choice(const std::string& key, const std::string& fallback,
                           const std::vector<std::string>& options,
                           const std::string& what) {
    std::optional<Value> v = Find(key);
    return v ? v->Choice(options, what) : fallback;
}

Vec3 Object::Vector3(const std::string& key, const Vec3& fallback) {
    std::optional<Value> v = Find(key);
    return v ? v->Vector3() : fallback;
}

RGB Object::Colour(const std::string& key, const RGB& fallback, const Range& range) {
    std::optional<Value> v = Find(key);
    return v ? v->Colour(range) : fallback;
}

}  // namespace mlt::json
