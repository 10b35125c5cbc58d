#pragma once
/// Plain binary state (shard files, docs/farm.md): values and arrays of trivially
/// copyable types in the machine's byte order (little-endian on the x86-64 and arm64
/// machines the renderer runs on), after a magic string that names the layout and its
/// version.

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "mlt/core/error.h"

namespace mlt {

class ByteWriter {
public:
    explicit ByteWriter(const std::string& magic) : out_(magic) {}
    template <typename T>
    void Put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        out_.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    /// The element count (8 bytes), then the elements.
    template <typename T>
    void PutArray(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        Put(uint64_t(v.size()));
        out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    /// A byte string: its length (8 bytes), then its bytes.
    void PutBytes(const std::string& bytes) {
        Put(uint64_t(bytes.size()));
        out_ += bytes;
    }
    std::string Take() { return std::move(out_); }

private:
    std::string out_;
};

/// Reads what ByteWriter wrote; every error is an InputError naming `file`: "not
/// <what> of this renderer's version" for another magic, "truncated <what>", "<what>
/// of an unexpected size".
class ByteReader {
public:
    ByteReader(const std::string& bytes, std::string file, const std::string& magic,
               std::string what)
        : bytes_(bytes), file_(std::move(file)), what_(std::move(what)) {
        if (bytes.compare(0, magic.size(), magic) != 0)
            throw InputError(file_, "", "not " + what_ + " of this renderer's version");
        at_ = magic.size();
    }
    template <typename T>
    T Get() {
        Need(sizeof(T));
        T v;
        std::memcpy(&v, bytes_.data() + at_, sizeof v);
        at_ += sizeof v;
        return v;
    }
    /// An array of `expected` elements, or (allowEmpty) none.
    template <typename T>
    std::vector<T> GetArray(size_t expected, bool allowEmpty = false) {
        const uint64_t n = Get<uint64_t>();
        if (n != expected && !(allowEmpty && n == 0))
            throw InputError(file_, "", what_ + " of an unexpected size");
        Need(size_t(n) * sizeof(T));
        std::vector<T> v(static_cast<size_t>(n));
        if (n) std::memcpy(v.data(), bytes_.data() + at_, size_t(n) * sizeof(T));
        at_ += size_t(n) * sizeof(T);
        return v;
    }
    /// What PutBytes wrote.
    std::string GetBytes() {
        const uint64_t n = Get<uint64_t>();
        Need(size_t(n));
        std::string s = bytes_.substr(at_, size_t(n));
        at_ += size_t(n);
        return s;
    }
    /// Throws unless everything was read.
    void End() const {
        if (at_ != bytes_.size())
            throw InputError(file_, "", "trailing bytes after " + what_);
    }

private:
    void Need(uint64_t n) const {
        if (n > bytes_.size() - at_) throw InputError(file_, "", "truncated " + what_);
    }
    const std::string& bytes_;
    std::string file_, what_;
    size_t at_ = 0;
};

}  // namespace mlt
