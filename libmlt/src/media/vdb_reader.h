#pragma once
// Internal to libmlt/src/media (vdb_check.cpp, vdb_grid_check.cpp): bounds-checked
// little-endian reads of a file up to a limit, as the .vdb checks parse what OpenVDB
// will read. The first failure is kept as the problem; every later read is a no-op.
#include <cstdint>
#include <fstream>
#include <string>

namespace mlt::vdb {

class ByteReader {
public:
    /// Reads `path` from byte `start`, up to `limit`.
    ByteReader(const std::string& path, uint64_t start, uint64_t limit)
        : in_(path, std::ios::binary), pos_(start), limit_(limit) {
        in_.seekg(std::streamoff(start));
    }
    virtual ~ByteReader() = default;

    bool Ok() const { return problem_.empty(); }
    const std::string& Problem() const { return problem_; }
    uint64_t Pos() const { return pos_; }
    uint64_t Limit() const { return limit_; }
    void SetLimit(uint64_t limit) { limit_ = limit; }
    /// Keeps `problem` as the problem unless there is one already.
    void Keep(const std::string& problem) {
        if (problem_.empty()) problem_ = problem;
    }

    template <typename T>
    T Read(const char* what) {
        T v{};
        if (Need(sizeof(T), what)) in_.read(reinterpret_cast<char*>(&v), sizeof(T));
        Advance(sizeof(T));
        return v;
    }
    std::string Bytes(uint64_t n, const char* what) {
        std::string s;
        if (!Need(n, what)) return s;
        s.resize(n);
        in_.read(&s[0], std::streamsize(n));
        Advance(n);
        return s;
    }
    /// A uint32 length, then that many bytes.
    std::string String(const char* what) { return Bytes(Read<uint32_t>(what), what); }
    void Skip(uint64_t n, const char* what) {
        if (!Need(n, what)) return;
        in_.seekg(std::streamoff(n), std::ios::cur);
        Advance(n);
    }
    void Seek(uint64_t pos) {
        if (!Ok()) return;
        in_.seekg(std::streamoff(pos));
        pos_ = pos;
    }

protected:
    /// The problem of reading n bytes for `what` at Pos(), past the limit.
    virtual std::string PastLimit(uint64_t n, const char* what) const = 0;
    /// The problem of a read the stream could not do.
    virtual std::string Unreadable() const = 0;

private:
    bool Need(uint64_t n, const char* what) {
        if (!Ok()) return false;
        if (pos_ <= limit_ && n <= limit_ - pos_) return true;
        Keep(PastLimit(n, what));
        return false;
    }
    void Advance(uint64_t n) {
        if (!Ok()) return;
        pos_ += n;
        if (!in_) Keep(Unreadable());
    }

    std::ifstream in_;
    uint64_t pos_, limit_;
    std::string problem_;
};

}  // namespace mlt::vdb
