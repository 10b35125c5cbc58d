#include "mlt/integrators/shard_file.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/io/atomic_file.h"

namespace mlt {
namespace {

constexpr char kFirstLine[] = "MLTSHARD 1";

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

}  // namespace

const std::string& ShardFile::Get(const std::string& key, const std::string& file) const {
    auto it = header.find(key);
    if (it == header.end()) throw InputError(file, key, "missing in the shard header");
    return it->second;
}

void WriteShardFile(const std::string& path, const ShardFile& shard) {
    std::string out = std::string(kFirstLine) + "\n";
    for (const auto& [key, value] : shard.header) {
        MLT_CHECK(key.find('=') == std::string::npos &&
                  key.find('\n') == std::string::npos);
        out += key + "=" + OneLine(value) + "\n";
    }
    out += "end\n";
    const uint64_t n = shard.groups.size(), h = Fnv1a(shard.groups);
    out.append(reinterpret_cast<const char*>(&n), sizeof n);
    out += shard.groups;
    out.append(reinterpret_cast<const char*>(&h), sizeof h);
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
    size_t at = 0;
    auto line = [&](std::string* out) {
        const size_t end = bytes.find('\n', at);
        if (end == std::string::npos) return false;
        *out = bytes.substr(at, end - at);
        at = end + 1;
        return true;
    };
    std::string l;
    if (!line(&l) || l != kFirstLine)
        throw InputError(path, "",
                         "not a shard file of this renderer (mlt-render --shard)");
    ShardFile shard;
    for (;;) {
        if (!line(&l)) throw InputError(path, "", "truncated shard header");
        if (l == "end") break;
        const size_t eq = l.find('=');
        if (eq == std::string::npos) throw InputError(path, "", "bad shard header line");
        shard.header[l.substr(0, eq)] = l.substr(eq + 1);
    }
    uint64_t n = 0, h = 0;
    if (bytes.size() - at < sizeof n) throw InputError(path, "", "truncated shard file");
    std::memcpy(&n, bytes.data() + at, sizeof n);
    at += sizeof n;
    if (n > bytes.size() - at || bytes.size() - at - n != sizeof h)
        throw InputError(path, "", "truncated shard file");
    shard.groups = bytes.substr(at, size_t(n));
    std::memcpy(&h, bytes.data() + at + n, sizeof h);
    if (h != Fnv1a(shard.groups))
        throw InputError(path, "", "bad checksum (a damaged shard file)");
    return shard;
}

}  // namespace mlt
