// JSON text to document: nlohmann's SAX parser feeding its DOM builder, plus a stack
// of JSON pointer positions so that errors found while parsing (a number that
// overflows, a duplicate key) name their field, and syntax errors their line and column.
// Also the small string helpers behind "did you mean" suggestions.

#include <algorithm>
#include <set>

#include "json_reader.h"
#include "mlt/core/error.h"

namespace mlt::json {
namespace {

/// A DOM-building SAX handler that tracks where in the document it is. It builds the
/// DOM itself: nlohmann's builder inserts each key with ordered_map's linear search,
/// quadratic in the size of an object; keys here are known to be new (a key given twice
/// is an error), so a member is appended in constant time.
class TrackingBuilder {
public:
    TrackingBuilder(Json* result, const std::string& text, const std::string& file)
        : result_(result), text_(text), file_(file) {}

    bool null() { return Scalar(nullptr); }
    bool boolean(bool v) { return Scalar(v); }
    bool number_integer(Json::number_integer_t v) { return Scalar(v); }
    bool number_unsigned(Json::number_unsigned_t v) { return Scalar(v); }
    bool number_float(Json::number_float_t v, const Json::string_t&) { return Scalar(v); }
    bool string(Json::string_t& v) { return Scalar(std::move(v)); }
    bool binary(Json::binary_t& v) { return Scalar(Json::binary(std::move(v))); }

    bool start_object(std::size_t) { return StartContainer(Json::object(), false); }
    bool key(Json::string_t& k) {
        Frame& top = frames_.back();
        if (!top.keys.insert(k).second) {
            throw InputError(file_,
                             CurrentPath(frames_.size() - 1) + "/" + PointerToken(k),
                             "key '" + k + "' is given twice in the same object");
        }
        top.key = k;
        auto& members = static_cast<Json::object_t::Container&>(
            *top.node->get_ptr<Json::object_t*>());
        members.emplace_back(k, nullptr);
        top.member = &members.back().second;
        return true;
    }
    bool end_object() { return EndContainer(); }
    bool start_array(std::size_t) { return StartContainer(Json::array(), true); }
    bool end_array() { return EndContainer(); }

    bool parse_error(std::size_t position, const std::string& lastToken,
                     const nlohmann::detail::exception& ex) {
        TextPos at = LineColumn(text_, ErrorOffset(position, lastToken));
        if (ex.id == 406) {  // out_of_range: a number too large for a double
            throw InputError(file_, CurrentPath(),
                             "number " + lastToken + " is out of range (line " +
                                 std::to_string(at.line) + ", column " +
                                 std::to_string(at.column) + "); numbers must be finite");
        }
        throw InputError(file_, "",
                         "JSON syntax error at line " + std::to_string(at.line) +
                             ", column " + std::to_string(at.column) + ": " +
                             StripPrefix(ex.what()));
    }

private:
    struct Frame {
        Json* node = nullptr;    // the array or object being filled
        Json* member = nullptr;  // object: the value of the member being read
        bool isArray = false;
        size_t index = 0;  // array: the element being read
        std::string key;   // object: the member being read
        std::set<std::string> keys;
    };

    /// The JSON pointer of the value being read in the first `depth` containers
    /// (all of them by default).
    std::string CurrentPath(size_t depth = SIZE_MAX) const {
        std::string path;
        for (size_t i = 0; i < std::min(depth, frames_.size()); ++i) {
            const Frame& f = frames_[i];
            path += "/" + (f.isArray ? std::to_string(f.index) : PointerToken(f.key));
        }
        return path;
    }
    /// Where the next value goes: the root, a new array element or the member whose
    /// key was just read. (Pointers stay valid: a container only grows while it is the
    /// innermost one, when no pointer into its elements is held.)
    Json* Slot() {
        if (frames_.empty()) return result_;
        Frame& top = frames_.back();
        if (!top.isArray) return top.member;
        top.node->emplace_back();
        return &top.node->back();
    }
    bool Scalar(Json&& v) {
        *Slot() = std::move(v);
        Advance();
        return true;
    }
    bool StartContainer(Json&& empty, bool isArray) {
        Json* node = Slot();
        *node = std::move(empty);
        frames_.emplace_back();
        frames_.back().node = node;
        frames_.back().isArray = isArray;
        return true;
    }
    bool EndContainer() {
        frames_.pop_back();
        Advance();
        return true;
    }
    void Advance() {
        if (!frames_.empty() && frames_.back().isArray) ++frames_.back().index;
    }
    /// Where to point at: the start of the offending token when nlohmann's last token
    /// is a whole literal, string or number ending at `position` (the characters read);
    /// otherwise the last character read. (After a one-character token or at the end of
    /// the input, nlohmann's token text also holds what came before, so it is no guide.)
    size_t ErrorOffset(size_t position, const std::string& token) const {
        size_t last = position > 0 ? position - 1 : 0;
        size_t n = token.size();
        if (n == 0 || n > position || text_.compare(position - n, n, token) != 0)
            return last;
        bool number = token.find_first_not_of("0123456789+-.eE") == std::string::npos;
        bool word =
            token.find_first_not_of("abcdefghijklmnopqrstuvwxyz") == std::string::npos;
        bool string = n >= 2 && token.front() == '"' && token.back() == '"' &&
                      token.find('\n') == std::string::npos;
        return number || word || string ? position - n : last;
    }
    /// nlohmann's message without "[json.exception...] parse error at line L, column C:
    /// ".
    static std::string StripPrefix(const std::string& what) {
        size_t column = what.find("column ");
        size_t colon = what.find(": ", column == std::string::npos ? 0 : column);
        if (colon != std::string::npos) return what.substr(colon + 2);
        size_t bracket = what.find("] ");
        return bracket == std::string::npos ? what : what.substr(bracket + 2);
    }

    Json* result_;
    std::vector<Frame> frames_;
    const std::string& text_;
    const std::string& file_;
};

/// The deepest nesting of arrays and objects a document may have. Scenes use fewer than
/// ten levels; the limit keeps whatever recurses over a document (nlohmann's DOM, our
/// error paths) far from the end of the stack on any input.
constexpr size_t kMaxDepth = 256;

[[noreturn]] void FailAt(const std::string& text, size_t offset, const std::string& file,
                         const std::string& message) {
    TextPos at = LineColumn(text, offset);
    throw InputError(file, "",
                     message + " at line " + std::to_string(at.line) + ", column " +
                         std::to_string(at.column));
}

/// One pass before parsing: refuses NUL bytes (nlohmann stops at the first one, so
/// whatever follows it would be ignored) and nesting deeper than kMaxDepth.
void CheckStructure(const std::string& text, const std::string& file) {
    size_t depth = 0;
    bool inString = false, escaped = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\0') FailAt(text, i, file, "NUL byte (the file is not JSON text)");
        if (inString) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxDepth)
                FailAt(text, i, file,
                       "arrays and objects nested deeper than " +
                           std::to_string(kMaxDepth) + " levels");
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
}

}  // namespace

Json ParseText(const std::string& text, const std::string& file) {
    CheckStructure(text, file);
    Json result;
    TrackingBuilder builder(&result, text, file);
    bool ok = Json::sax_parse(text, &builder);
    // parse_error always throws, so a failure without an exception is a broken invariant.
    MLT_CHECK(ok);
    return result;
}

TextPos LineColumn(const std::string& text, size_t offset) {
    TextPos pos;
    size_t end = std::min(offset, text.size());
    for (size_t i = 0; i < end; ++i) {
        unsigned char c = static_cast<unsigned char>(text[i]);
        if (c == '\n') {
            ++pos.line;
            pos.column = 1;
        } else if ((c & 0xC0) != 0x80) {  // not a UTF-8 continuation byte
            ++pos.column;
        }
    }
    return pos;
}

size_t EditDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t above = row[j];
            size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
            row[j] = std::min({above + 1, row[j - 1] + 1, substitute});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::string ClosestMatch(const std::string& word,
                         const std::vector<std::string>& candidates) {
    std::string best;
    size_t bestDistance = SIZE_MAX;
    for (const std::string& c : candidates) {
        size_t d = EditDistance(word, c);
        if (d < bestDistance) {
            best = c;
            bestDistance = d;
        }
    }
    // Plausible typos and variants ("rotation" for "rotate") change at most half of the
    // longer word, or 2 characters of a short one; never all of it.
    size_t longer = std::max(word.size(), best.size());
    return bestDistance <= std::max<size_t>(2, longer / 2) && bestDistance < longer
               ? best
               : std::string();
}

std::string JoinList(const std::vector<std::string>& items) {
    std::string s;
    for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
    return s;
}

std::string PointerToken(const std::string& key) {
    std::string s;
    for (char c : key) {
        if (c == '~')
            s += "~0";
        else if (c == '/')
            s += "~1";
        else
            s += c;
    }
    return s;
}

}  // namespace mlt::json
