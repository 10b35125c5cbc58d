#pragma once
/// Inputs are regular files of a bounded size: a character device (/dev/zero) would be
/// read until memory runs out, a FIFO would block forever, and a multi-gigabyte "scene"
/// is a mistake. Every loader asks here before it opens a file.

#include <cstdint>
#include <string>

namespace mlt {

/// Size limits, in bytes, of the files the loaders read.
constexpr uint64_t kMaxSceneFileBytes = uint64_t(64) << 20;  ///< JSON: 64 MiB
constexpr uint64_t kMaxObjFileBytes = uint64_t(2) << 30;     ///< OBJ: 2 GiB
constexpr uint64_t kMaxVdbFileBytes = uint64_t(16) << 30;    ///< VDB: 16 GiB

/// Why `path` cannot be read as an input of at most `maxBytes`, or "" when it can:
/// "no such file", "it is a directory", "not a regular file", "<size> is larger than
/// the limit of <limit>" (sizes as "64 MiB"). Sets *bytes to the size when it is given.
std::string InputFileProblem(const std::string& path, uint64_t maxBytes,
                             uint64_t* bytes = nullptr);

/// "64 MiB", "1.5 GiB", "200 bytes".
std::string FormatBytes(uint64_t bytes);

}  // namespace mlt
