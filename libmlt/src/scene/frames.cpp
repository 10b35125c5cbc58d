// Frame placeholders in scene strings and output names, and render.frames.
#include <cstdio>

#include "json_scene.h"
#include "mlt/scene/scene_parser.h"

namespace mlt {

std::optional<std::string> SubstituteFrame(const std::string& text, int frame) {
    static const std::string kOpen = "{frame";
    std::string out;
    for (size_t at = 0;;) {
        const size_t p = text.find(kOpen, at);
        if (p == std::string::npos) return out + text.substr(at);
        out += text.substr(at, p - at);
        size_t q = p + kOpen.size();
        int width = 0;
        if (q < text.size() && text[q] == ':') {
            // "{frame:0N}", N one digit: zero-padded to N digits.
            if (q + 3 >= text.size() || text[q + 1] != '0' || text[q + 2] < '1' ||
                text[q + 2] > '9')
                return std::nullopt;
            width = text[q + 2] - '0';
            q += 3;
        }
        if (q >= text.size() || text[q] != '}') return std::nullopt;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%0*d", width, frame);
        out += buf;
        at = q + 1;
    }
}

bool HasFramePlaceholder(const std::string& text) {
    return text.find("{frame") != std::string::npos;
}

std::vector<int> FrameNumbers(const FrameRange& r) {
    std::vector<int> frames;
    for (long long f = r.first; f <= r.last; f += r.step) frames.push_back(int(f));
    return frames;
}

namespace json {

/// Replaces the placeholders of every string in `node` (pointer `at`), or, without a
/// frame, records the first string that holds one.
void SubstituteFrames(Json& node, const std::string& at, std::optional<int> frame,
                      const std::string& file, std::string* firstPlaceholder) {
    if (node.is_string()) {
        const std::string& s = node.get_ref<const std::string&>();
        if (!HasFramePlaceholder(s)) return;
        if (!frame) {
            if (firstPlaceholder->empty()) *firstPlaceholder = at.empty() ? "/" : at;
            return;
        }
        std::optional<std::string> r = SubstituteFrame(s, *frame);
        if (!r)
            throw InputError(file, at,
                             "bad frame placeholder in '" + s +
                                 "': write {frame} or {frame:0N}, N from 1 to 9");
        node = *r;
        return;
    }
    if (node.is_object())
        for (auto it = node.begin(); it != node.end(); ++it)
            SubstituteFrames(it.value(), at + "/" + PointerToken(it.key()), frame, file,
                             firstPlaceholder);
    if (node.is_array())
        for (size_t i = 0; i < node.size(); ++i)
            SubstituteFrames(node[i], at + "/" + std::to_string(i), frame, file,
                             firstPlaceholder);
}

FrameRange ParseFrames(const Value& value) {
    const std::string s = value.String();
    int first = 0, last = 0, step = 1, used = 0;
    const bool ok =
        (std::sscanf(s.c_str(), "%d-%d:%d%n", &first, &last, &step, &used) == 3 ||
         std::sscanf(s.c_str(), "%d-%d%n", &first, &last, &used) == 2 ||
         (std::sscanf(s.c_str(), "%d%n", &first, &used) == 1 && (last = first, true))) &&
        size_t(used) == s.size();
    if (!ok || first < 0)
        value.Fail("expected frames as A-B[:STEP] or A (non-negative), got '" + s + "'");
    if (last < first) value.Fail("the last frame comes before the first in '" + s + "'");
    if (step < 1) value.Fail("the step must be at least 1 in '" + s + "'");
    if ((long long)(last - first) / step >= 1000000)
        value.Fail("more than a million frames in '" + s + "'");
    return {first, last, step};
}

}  // namespace json
}  // namespace mlt
