#pragma once
/// Internal to libmlt/src/media (the vdb_*.cpp files): the checks made on a .vdb file
/// before and after OpenVDB reads it. OpenVDB trusts every length and offset in the
/// file: a truncated or damaged one makes it allocate whatever a garbage length says
/// (gigabytes, then std::bad_alloc), or read nothing and report no grids.

#include <openvdb/openvdb.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mlt::vdb {

/// One grid of a file as its descriptor and header say, with byte positions in the file.
struct GridRecord {
    std::string uniqueName;  ///< the descriptor's name (a suffix tells duplicates apart)
    std::string type;        ///< "Tree_float_5_4_3", without "_HalfFloat"
    bool half = false;       ///< saved as half floats ("_HalfFloat")
    std::string instanceParent;  ///< unique name of the grid whose tree it shares, or ""
    uint32_t compression = 0;    ///< the grid's io::COMPRESS_* flags
    /// Where its transform starts (after the compression flags and the metadata), its
    /// tree's buffers start (the topology is in between) and the grid ends.
    uint64_t transformPos = 0, blockPos = 0, endPos = 0;
};

/// Why the file at `path` cannot be a readable .vdb, or "" when its layout holds:
/// a regular file of at most kMaxVdbFileBytes whose header, file metadata, grid
/// descriptors and grid metadata each fit in the file, with every grid's declared
/// byte range inside the file and in order, and every metadata value of a known type
/// of the size OpenVDB reads (a string any size; the per-leaf tables of
/// "__delayedload" parsed as OpenVDB parses them). Problems read "not a regular file",
/// "not a VDB file", "damaged: ..." or "the file has no grids" (when `needGrids`).
/// `grids`, when given, receives the file's grids in file order.
std::string LayoutProblem(const std::string& path, bool needGrids,
                          std::vector<GridRecord>* grids = nullptr);

/// Why OpenVDB must not read the data of `grid` (of the file at `path`, whose layout
/// holds), or "": its transform, tree topology and buffers parsed as OpenVDB reads them,
/// every count and length against the bytes there are, the topology ending where the
/// buffers start and the buffers where the grid ends, every compressed block's size
/// against the values its node holds (a blosc block also by blosc's own check, and an
/// internal node's block decompressed: OpenVDB leaks a node when it throws there).
/// OpenVDB trusts those sizes: a damaged one makes it write past a leaf's buffer. An
/// instance shares its parent's tree: only its transform is its own. Problems read
/// "damaged: grid '<name>' ...", or "grid '<name>' has type <type>, ..." for a tree
/// type the check does not know (points, strings, other node sizes than 5-4-3).
std::string GridDataProblem(const std::string& path, const GridRecord& grid);

/// The size `block` decompresses to when it is one blosc-compressed block of exactly its
/// own size that blosc's check (blosc_cbuffer_validate) finds safe to decompress, else
/// (and always in a build without blosc) nullopt. OpenVDB hands such blocks to blosc
/// with no other check.
std::optional<uint64_t> BloscBlockBytes(const std::string& block);

/// Whether OpenVDB's io::bloscFromStream (`blosc`) or unzipFromStream would decompress
/// `block` (a blosc block that BloscBlockBytes passed, or any zip block) to exactly
/// `bytes` bytes: the same decompression, into a scratch buffer. False means OpenVDB
/// would throw; false for a codec this build lacks.
bool BlockDecompresses(const std::string& block, uint64_t bytes, bool blosc);

/// Why a grid that OpenVDB read does not match the statistics its file wrote with it
/// (file_voxel_count, file_bbox_min/max: a damaged value mask or node), or "".
std::string ConsistencyProblem(const openvdb::GridBase& grid);

/// The message for an exception thrown by OpenVDB while reading: std::bad_alloc
/// (a damaged length) becomes "damaged: ...", others keep OpenVDB's text.
std::string ReadFailure(const std::exception& e);

}  // namespace mlt::vdb
