// mlt-fuzz-inputs: a deterministic fuzzer of mlt-render's inputs. It mutates the
// shipped scenes and the bad-scene corpus as text (numbers made huge, negative, NaN or
// not numbers at all, strings made long or turned into special paths, keys deleted,
// values nested deeply, truncation, bit flips, NUL bytes), and the .vdb and OBJ files a
// scene reads (truncation, bit flips, lengths overwritten), then runs mlt-render on
// each case and classifies it: exit 0 with a finite image, or exit 1 with one line
// "mlt-render: ..." and no output. Anything else (a signal, a sanitizer report, a hang,
// a second line) is a finding: the case is saved under --corpus and the run fails.
//
//   mlt-fuzz-inputs --render PATH [--cases N] [--seed S] [--timeout SECONDS]
//                   [--corpus DIR] [--vdb M]
//
// The N cases damage a .vdb file now and then (one in eight); --vdb M (default 50)
// adds M cases that each damage one of the shipped .vdb files (box.vdb, whose leaves
// are all alike, or cloud.vdb, sparse, with tiles and partly active leaves) read by
// cloud-box.json. --vdb 0 leaves damaged .vdb files out entirely.
//
// Same seed, same cases (PCG32 from core/rng.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/io/exr.h"
#include "support/paths.h"
#include "support/run_tool.h"

namespace fs = std::filesystem;
using mlt::Rng;

namespace {

std::string ReadAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteAll(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

size_t Pick(Rng& rng, size_t n) { return n == 0 ? 0 : size_t(rng.Uniform() * n) % n; }

/// Positions of the tokens of one kind in JSON text: numbers, strings, or object keys
/// with their values up to the next comma or closing bracket (for deletion).
std::vector<std::pair<size_t, size_t>> Numbers(const std::string& t) {
    std::vector<std::pair<size_t, size_t>> out;
    bool inString = false;
    for (size_t i = 0; i < t.size(); ++i) {
        if (t[i] == '"' && (i == 0 || t[i - 1] != '\\')) inString = !inString;
        if (inString) continue;
        if (std::isdigit(static_cast<unsigned char>(t[i])) || t[i] == '-') {
            size_t j = i;
            while (j < t.size() && std::strchr("0123456789+-.eE", t[j])) ++j;
            out.push_back({i, j - i});
            i = j;
        }
    }
    return out;
}

std::vector<std::pair<size_t, size_t>> Strings(const std::string& t) {
    std::vector<std::pair<size_t, size_t>> out;
    for (size_t i = 0; i < t.size(); ++i) {
        if (t[i] != '"') continue;
        size_t j = i + 1;
        while (j < t.size() && !(t[j] == '"' && t[j - 1] != '\\')) ++j;
        if (j >= t.size()) break;
        out.push_back({i, j + 1 - i});
        i = j;
    }
    return out;
}

const char* kNumbers[] = {"1e308",
                          "-1e308",
                          "1e999",
                          "-0",
                          "0",
                          "-1",
                          "1e-320",
                          "NaN",
                          "Infinity",
                          "18446744073709551616",
                          "99999999999999999999",
                          "2147483648",
                          "-2147483649",
                          "0.99999999",
                          "1e30",
                          "3.4e38",
                          "\"12\"",
                          "true",
                          "null",
                          "[]",
                          "{}",
                          "[1, 2]"};
const char* kStrings[] = {"\"\"",
                          "\"/dev/zero\"",
                          "\"/dev/null\"",
                          "\"/\"",
                          "\".\"",
                          "\"/proc/self/mem\"",
                          "\"../../../../etc/passwd\"",
                          "\"no_such_file.vdb\"",
                          "\"pt\"",
                          "\"mlt\"",
                          "\"lambert\"",
                          "\"\\u0000\"",
                          "123",
                          "null",
                          "{}",
                          "[]"};

/// One text mutation of a JSON scene.
std::string MutateScene(std::string t, Rng& rng, std::string* what) {
    switch (Pick(rng, 8)) {
        case 0: {  // a number replaced
            auto n = Numbers(t);
            if (n.empty()) break;
            auto [at, len] = n[Pick(rng, n.size())];
            std::string by = kNumbers[Pick(rng, std::size(kNumbers))];
            *what = "number -> " + by;
            return t.replace(at, len, by);
        }
        case 1: {  // a string replaced (a path, a type name, a key)
            auto s = Strings(t);
            if (s.empty()) break;
            auto [at, len] = s[Pick(rng, s.size())];
            std::string by = Pick(rng, 4) == 0 ? "\"" + std::string(100000, 'x') + "\""
                                               : kStrings[Pick(rng, std::size(kStrings))];
            *what = "string -> " + by.substr(0, 40);
            return t.replace(at, len, by);
        }
        case 2: {  // a value nested deeply
            auto n = Numbers(t);
            if (n.empty()) break;
            auto [at, len] = n[Pick(rng, n.size())];
            const size_t depth = size_t(1) << (4 + Pick(rng, 14));
            *what = "nesting " + std::to_string(depth);
            return t.replace(at, len,
                             std::string(depth, '[') + "1" + std::string(depth, ']'));
        }
        case 3: {  // a key and its value deleted (up to the next comma)
            auto s = Strings(t);
            if (s.empty()) break;
            auto [at, len] = s[Pick(rng, s.size())];
            size_t end = t.find_first_of(",}]", at + len);
            if (end == std::string::npos) break;
            *what = "deleted " + t.substr(at, std::min<size_t>(len, 30));
            return t.erase(at, end - at + (t[end] == ',' ? 1 : 0));
        }
        case 4:  // truncated
            *what = "truncated";
            return t.substr(0, Pick(rng, t.size()));
        case 5: {  // bit flips
            int flips = 1 + int(Pick(rng, 8));
            for (int i = 0; i < flips && !t.empty(); ++i)
                t[Pick(rng, t.size())] ^= char(1 << Pick(rng, 8));
            *what = "bit flips " + std::to_string(flips);
            return t;
        }
        case 6:  // NUL bytes appended or inserted
            *what = "NUL bytes";
            return t.insert(Pick(rng, t.size() + 1), std::string(1 + Pick(rng, 4), '\0'));
        default: {  // a sign flipped: negative sizes, radii, coefficients
            auto n = Numbers(t);
            if (n.empty()) break;
            auto [at, len] = n[Pick(rng, n.size())];
            *what = "negated";
            return t.insert(at, "-");
        }
    }
    *what = "unchanged";
    return t;
}

/// One binary mutation of a .vdb or OBJ file.
std::string MutateFile(std::string b, Rng& rng, std::string* what) {
    switch (Pick(rng, 3)) {
        case 0:
            *what = "file truncated";
            return b.substr(0, Pick(rng, b.size()));
        case 1: {
            int flips = 1 + int(Pick(rng, 16));
            for (int i = 0; i < flips && !b.empty(); ++i)
                b[Pick(rng, b.size())] ^= char(1 << Pick(rng, 8));
            *what = "file bit flips " + std::to_string(flips);
            return b;
        }
        default: {  // a length overwritten: 4 or 8 bytes of 0xff or 0x7f...
            if (b.size() < 8) return b;
            size_t at = Pick(rng, b.size() - 8);
            const char fill = Pick(rng, 2) ? '\xff' : '\x7f';
            for (size_t i = 0; i < (Pick(rng, 2) ? 4u : 8u); ++i) b[at + i] = fill;
            *what = "file length overwritten at " + std::to_string(at);
            return b;
        }
    }
}

struct Options {
    std::string render, corpus = "fuzz-findings";
    int cases = 200;
    uint64_t seed = 1;
    int timeout = 60;
    int vdbCases = 50;
};

/// Runs one case; returns an empty string when it is classified as fine.
std::string RunCase(const Options& o, const std::string& dir, const std::string& scene,
                    const std::string& extra) {
    const std::string out = dir + "/out.exr";
    fs::remove(out);
    const std::string args = mlt::test::Quote(scene) +
                             " -q --width 8 --height 8 --spp 1 " + "--time-limit 2 -o " +
                             mlt::test::Quote(out) + extra;
    mlt::test::ToolResult r =
        mlt::test::RunTool("timeout", dir,
                           "-s KILL " + std::to_string(o.timeout) + " " +
                               mlt::test::Quote(o.render) + " " + args);
    std::string err = r.err;
    while (!err.empty() && err.back() == '\n') err.pop_back();
    if (r.exitCode == 0) {
        if (!fs::exists(out)) return "exit 0 without an image";
        mlt::Image img = mlt::ReadExr(out);
        for (const mlt::RGB& p : img.pixels)
            if (!p.IsFinite()) return "exit 0 with a non-finite pixel";
        return "";
    }
    if (r.exitCode == 1) {
        if (fs::exists(out)) return "exit 1 but an image was written";
        if (err.find('\n') != std::string::npos) return "exit 1 with more than one line";
        if (err.rfind("mlt-render: ", 0) != 0) return "exit 1 without the one-line form";
        if (err.find("internal error") != std::string::npos)
            return "internal error: " + err;
        return "";
    }
    return "exit " + std::to_string(r.exitCode) + ": " + err.substr(0, 400);
}

/// `dir` with scenes/ and test/data/bad/ made, and links to vdb_assets/ and to every
/// asset of the bad-scene corpus, so that relative paths resolve as in the tree.
std::string MirrorTree(const std::string& dir) {
    fs::create_directories(dir + "/scenes");
    fs::create_directories(dir + "/test/data/bad");
    fs::create_directory_symlink(mlt::test::SourcePath("vdb_assets"),
                                 dir + "/vdb_assets");
    for (const auto& e : fs::directory_iterator(mlt::test::SourcePath("test/data/bad")))
        if (e.path().extension() != ".json")
            fs::create_symlink(e.path(),
                               dir + "/test/data/bad/" + e.path().filename().string());
    return dir;
}

std::vector<std::string> Seeds() {
    std::vector<std::string> files;
    for (const char* dir : {"scenes", "test/data/bad"})
        for (const auto& e : fs::directory_iterator(mlt::test::SourcePath(dir)))
            if (e.path().extension() == ".json") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    for (int i = 1; i + 1 < argc; i += 2) {
        std::string k = argv[i], v = argv[i + 1];
        if (k == "--render")
            o.render = v;
        else if (k == "--cases")
            o.cases = std::atoi(v.c_str());
        else if (k == "--seed")
            o.seed = std::strtoull(v.c_str(), nullptr, 10);
        else if (k == "--timeout")
            o.timeout = std::atoi(v.c_str());
        else if (k == "--corpus")
            o.corpus = v;
        else if (k == "--vdb")
            o.vdbCases = std::atoi(v.c_str());
    }
    if (o.render.empty()) {
        std::fprintf(stderr,
                     "usage: mlt-fuzz-inputs --render PATH [--cases N] [--seed S]\n");
        return 2;
    }
    const std::vector<std::string> seeds = Seeds();
    const std::string dir = MirrorTree(mlt::test::TempDir("fuzz"));
    const std::string vdbBytes = ReadAll(mlt::test::SourcePath("vdb_assets/box.vdb"));
    const std::string cloudBytes = ReadAll(mlt::test::SourcePath("vdb_assets/cloud.vdb"));
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
    const std::string vdbScene = mlt::test::SourcePath("scenes/cloud-box.json");
    int findings = 0, ok = 0;
    // Cases 0..N-1 mutate anything; N..N+M-1 damage a .vdb file (their own streams).
    for (int c = 0; c < o.cases + o.vdbCases; ++c) {
        const bool vdbCase = c >= o.cases;
        Rng rng(vdbCase ? mlt::HashSeed(o.seed ^ 0x7664620000000000ull, uint64_t(c))
                        : mlt::HashSeed(o.seed, uint64_t(c)));
        const std::string source = vdbCase ? vdbScene : seeds[Pick(rng, seeds.size())];
        std::string scene = ReadAll(source), what, extra;
        // The mutated scene lives at the same relative place in a mirror of the tree,
        // whose assets are links to the real ones (nothing is written into the tree).
        const std::string scenePath =
            dir + "/" + fs::relative(source, mlt::test::SourcePath("")).string();
        if (vdbCase) {
            const bool cloud = Pick(rng, 2) == 0;
            const std::string damaged = dir + "/damaged.vdb";
            WriteAll(damaged, MutateFile(cloud ? cloudBytes : vdbBytes, rng, &what));
            what = std::string(cloud ? "cloud.vdb: " : "box.vdb: ") + what;
            extra = " --set /media/0/file=" + mlt::test::Quote(damaged);
        } else if (Pick(rng, 4) == 0) {
            // A damaged .vdb or OBJ read by a fog or mesh scene.
            const bool asVdb = Pick(rng, 2) == 0 && o.vdbCases > 0;
            const std::string damaged = dir + (asVdb ? "/damaged.vdb" : "/damaged.obj");
            WriteAll(damaged, MutateFile(asVdb ? vdbBytes : obj, rng, &what));
            scene = ReadAll(mlt::test::SourcePath(asVdb ? "scenes/cloud-box.json"
                                                        : "scenes/cornell.json"));
            extra = asVdb ? " --set /media/0/file=" + mlt::test::Quote(damaged)
                          : " --set '/shapes/0={\"type\": \"obj\", \"file\": \"" +
                                damaged + "\", \"material\": \"white\"}'";
        } else {
            scene = MutateScene(scene, rng, &what);
        }
        WriteAll(scenePath, scene);
        std::string finding = RunCase(o, dir, scenePath, extra);
        if (finding.empty()) {
            ++ok;
            continue;
        }
        ++findings;
        fs::create_directories(o.corpus);
        const std::string keep = o.corpus + "/case-" + std::to_string(c) + ".json";
        fs::copy_file(scenePath, keep, fs::copy_options::overwrite_existing);
        for (const char* damaged : {"/damaged.vdb", "/damaged.obj"})
            if (!extra.empty() && fs::exists(dir + damaged))
                fs::copy_file(
                    dir + damaged,
                    o.corpus + "/case-" + std::to_string(c) + "-" + (damaged + 1),
                    fs::copy_options::overwrite_existing);
        std::printf("FINDING case %d (%s, %s%s): %s -> %s\n", c, source.c_str(),
                    what.c_str(), extra.c_str(), finding.c_str(), keep.c_str());
    }
    std::printf(
        "%d cases, %d of them damaged .vdb files (seed %llu): %d classified clean, "
        "%d findings\n",
        o.cases + o.vdbCases, o.vdbCases, (unsigned long long)o.seed, ok, findings);
    return findings == 0 ? 0 : 1;
}
