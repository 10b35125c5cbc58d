#pragma once
/// The file a shard of a render writes (`mlt-render --shard I/N`, docs/farm.md) and
/// `mlt-merge` reads: a text header of key=value lines (what render it is a part of,
/// the shard's statistics, the image metadata under "meta/") and named binary parts
/// (pt, bdpt: "groups", the sample groups; mlt: "chain_groups", "direct", "emission"),
/// each with a checksum. Written atomically.
///
/// Layout: "MLTSHARD 2\n", header lines, "end\n", then per part "part NAME SIZE\n", the
/// SIZE bytes and their FNV-1a 64 hash (8 bytes, little-endian).

#include <map>
#include <string>

#include "mlt/core/image.h"

namespace mlt {

struct ShardFile {
    std::map<std::string, std::string> header;
    std::map<std::string, std::string> parts;

    /// header[key] or parts[name], or InputError(`file`, key, "missing ...").
    const std::string& Get(const std::string& key, const std::string& file) const;
    const std::string& Part(const std::string& name, const std::string& file) const;
};

/// Writes `shard` to `path` atomically; header keys may not hold '=' or newlines, and
/// a newline in a value is written as a space.
void WriteShardFile(const std::string& path, const ShardFile& shard);

/// Reads a shard file; InputError naming `path` on anything malformed, truncated or
/// with a bad checksum.
ShardFile ReadShardFile(const std::string& path);

/// An image's pixels and variance layer as bytes (exact floats; no metadata), and back.
std::string PackImage(const Image& img);
Image UnpackImage(const std::string& bytes, const std::string& file);

}  // namespace mlt
