#pragma once
/// The file a shard of a render writes (`mlt-render --shard I/N`, docs/farm.md) and
/// `mlt-merge` reads: a text header of key=value lines (what render it is a part of,
/// the shard's statistics, the image metadata under "meta/") and the shard's sample
/// groups (sample_groups.h) with a checksum. Written atomically.
///
/// Layout: "MLTSHARD 1\n", header lines, "end\n", the groups' byte count (8 bytes,
/// little-endian), the bytes, their FNV-1a 64 hash (8 bytes).

#include <map>
#include <string>

namespace mlt {

struct ShardFile {
    std::map<std::string, std::string> header;
    std::string groups;  ///< SampleGroups::Save()

    /// header[key], or InputError(`file`, key, "missing") when absent.
    const std::string& Get(const std::string& key, const std::string& file) const;
};

/// Writes `shard` to `path` atomically; header keys and values may not hold newlines
/// ('\n' in a value is written as a space).
void WriteShardFile(const std::string& path, const ShardFile& shard);

/// Reads a shard file; InputError naming `path` on anything malformed, truncated or
/// with a bad checksum.
ShardFile ReadShardFile(const std::string& path);

}  // namespace mlt
