#include "mlt/integrators/shard_file.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "mlt/core/bytes.h"
#include "mlt/core/error.h"
#include "mlt/io/atomic_file.h"

namespace mlt {
namespace {

constexpr char kFirstLine[] = "MLTSHARD 2";

uint64_t Fnv1a(const std::string& bytes) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
    return h;
}

std::string OneLine(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

/// The lines and parts of a shard file's bytes.
struct Parser {
    const std::string& bytes;
    const std::string& path;
    size_t at = 0;

    bool Line(std::string* out) {
        const size_t end = bytes.find('\n', at);
        if (end == std::string::npos) return false;
        *out = bytes.substr(at, end - at);
        at = end + 1;
        return true;
    }
    /// The part whose "part NAME SIZE" line is `line`.
    void Part(const std::string& line, ShardFile* shard) {
        char name[64];
        unsigned long long size = 0;
        int used = 0;
        if (std::sscanf(line.c_str(), "part %63s %llu%n", name, &size, &used) != 2 ||
            used != int(line.size()))
            throw InputError(path, "", "bad shard part line '" + line + "'");
        uint64_t h = 0;
        if (size > bytes.size() - at || bytes.size() - at - size < sizeof h)
            throw InputError(path, "", "truncated shard file");
        std::string data = bytes.substr(at, size_t(size));
        std::memcpy(&h, bytes.data() + at + size, sizeof h);
        at += size_t(size) + sizeof h;
        if (h != Fnv1a(data))
            throw InputError(
                path, "",
                "bad checksum of part " + std::string(name) + " (a damaged shard file)");
        shard->parts[name] = std::move(data);
    }
};

}  // namespace

const std::string& ShardFile::Get(const std::string& key, const std::string& file) const {
    auto it = header.find(key);
    if (it == header.end()) throw InputError(file, key, "missing in the shard header");
    return it->second;
}

const std::string& ShardFile::Part(const std::string& name,
                                   const std::string& file) const {
    auto it = parts.find(name);
    if (it == parts.end()) throw InputError(file, name, "missing part of the shard file");
    return it->second;
}

void WriteShardFile(const std::string& path, const ShardFile& shard) {
    std::string out = std::string(kFirstLine) + "\n";
    for (const auto& [key, value] : shard.header) {
        MLT_CHECK(key.find_first_of("=\n") == std::string::npos);
        out += key + "=" + OneLine(value) + "\n";
    }
    out += "end\n";
    for (const auto& [name, data] : shard.parts) {
        MLT_CHECK(!name.empty() && name.find_first_of(" \n") == std::string::npos);
        out += "part " + name + " " + std::to_string(data.size()) + "\n";
        out += data;
        const uint64_t h = Fnv1a(data);
        out.append(reinterpret_cast<const char*>(&h), sizeof h);
    }
    WriteFileAtomically(path, [&](const std::string& tmp) {
        std::ofstream f(tmp, std::ios::binary);
        f.write(out.data(), std::streamsize(out.size()));
        if (!f.flush()) throw InputError(path, "", "cannot write the shard file");
    });
}

ShardFile ReadShardFile(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path, "", "cannot open the shard file");
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string bytes = ss.str();
    Parser p{bytes, path};
    std::string l;
    if (!p.Line(&l) || l != kFirstLine)
        throw InputError(
            path, "", "not a shard file of this renderer's version (mlt-render --shard)");
    ShardFile shard;
    for (;;) {
        if (!p.Line(&l)) throw InputError(path, "", "truncated shard header");
        if (l == "end") break;
        const size_t eq = l.find('=');
        if (eq == std::string::npos) throw InputError(path, "", "bad shard header line");
        shard.header[l.substr(0, eq)] = l.substr(eq + 1);
    }
    while (p.at < bytes.size()) {
        if (!p.Line(&l)) throw InputError(path, "", "truncated shard file");
        p.Part(l, &shard);
    }
    return shard;
}

std::string PackImage(const Image& img) {
    ByteWriter w("MLTIMG1\n");
    w.Put(int32_t(img.width));
    w.Put(int32_t(img.height));
    w.PutArray(img.pixels);
    w.PutArray(img.variance);
    return w.Take();
}

Image UnpackImage(const std::string& bytes, const std::string& file) {
    ByteReader r(bytes, file, "MLTIMG1\n", "image");
    Image img;
    img.width = r.Get<int32_t>();
    img.height = r.Get<int32_t>();
    if (img.width < 0 || img.height < 0 || double(img.width) * img.height > 1e9)
        throw InputError(file, "", "image with a bad size");
    const size_t n = size_t(img.width) * size_t(img.height);
    img.pixels = r.GetArray<RGB>(n, true);
    img.variance = r.GetArray<RGB>(n, true);
    r.End();
    return img;
}

}  // namespace mlt
