// The layout of a .vdb file (OpenVDB's io::Archive, file versions 222 and later):
//   header: int64 magic, uint32 file version, uint32 library major and minor, char
//     "has grid offsets", 36 characters of UUID;
//   metadata: int32 count, then per entry string name, string type, uint32 size and
//     size bytes (a string is a uint32 length and its bytes);
//   int32 grid count, then per grid a descriptor (string name, string type, string
//     instance parent, int64 grid, block and end positions) followed by the grid
//     (uint32 compression, its metadata, transform, topology, buffers) up to its end
//     position, where the next descriptor starts.
// The grid's data (transform, topology, buffers) is checked in vdb_grid_check.cpp.

#include "vdb_check.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>
#include <new>
#include <utility>
#include <vector>

#if MLT_HAVE_BLOSC
#include <blosc.h>
#endif
#if MLT_HAVE_ZLIB
#include <zlib.h>
#endif

#include "mlt/io/input_file.h"
#include "vdb_reader.h"

namespace mlt::vdb {
namespace {

constexpr int64_t kMagic = 0x56444220;
constexpr uint32_t kFirstVersion = 222;  // OpenVDB 3.0 and later (node mask compression)

/// Reads of the whole file, failures in the words of a damaged file.
class Reader : public ByteReader {
public:
    Reader(const std::string& path, uint64_t size) : ByteReader(path, 0, size) {}
    void Fail(const std::string& problem) { Keep(problem); }

protected:
    std::string PastLimit(uint64_t n, const char* what) const override {
        return "damaged: " + std::string(what) + " at byte " + std::to_string(Pos()) +
               " needs " + std::to_string(n) + " bytes, but the file ends at byte " +
               std::to_string(Limit());
    }
    std::string Unreadable() const override { return "cannot read the file"; }
};

void CheckHeader(Reader& r) {
    if (r.Read<int64_t>("the header") != kMagic) {
        r.Fail("not a VDB file");
        return;
    }
    const uint32_t version = r.Read<uint32_t>("the header");
    if (r.Ok() && version < kFirstVersion)
        r.Fail("file format version " + std::to_string(version) +
               " is older than OpenVDB 3 (" + std::to_string(kFirstVersion) + ")");
    r.Skip(2 * sizeof(uint32_t), "the header");
    if (r.Ok() && r.Read<char>("the header") != 1)
        r.Fail("not a seekable VDB file (no grid offsets), which is not supported");
    r.Skip(36, "the header");
}

/// The size OpenVDB reads for a value of the metadata types it registers, or 0 for
/// types read by the size the file gives (strings, "__delayedload", unknown types).
/// TypedMetadata reads sizeof(T) whatever size the file says: another size would leave
/// OpenVDB reading the next entry from the wrong place.
uint32_t FixedMetadataSize(const std::string& type) {
    static const std::pair<const char*, uint32_t> kSizes[] = {
        {"bool", 1},   {"int32", 4},  {"int64", 8},  {"float", 4},
        {"double", 8}, {"vec2i", 8},  {"vec2s", 8},  {"vec2d", 16},
        {"vec3i", 12}, {"vec3s", 12}, {"vec3d", 24}, {"vec4i", 16},
        {"vec4s", 16}, {"vec4d", 32}, {"mat4s", 64}, {"mat4d", 128}};
    for (const auto& [name, size] : kSizes)
        if (type == name) return size;
    return 0;
}

/// One table of io::DelayedLoadMetadata: `bytes` > 0 is a blosc block of that size,
/// 0 the raw table of `count` entries of `entryBytes`. OpenVDB's writer pads a table
/// of under 128 bytes to 128 (compression::bloscCompress), and its reader sizes the
/// table by what the block says it holds: that must be the table, or 128 bytes.
void CheckDelayedLoadTable(Reader& r, uint32_t bytes, uint64_t count,
                           uint64_t entryBytes) {
    const char* what = "grid metadata '__delayedload'";
    const uint64_t tableBytes = count * entryBytes;
    if (bytes == 0) {
        r.Skip(tableBytes, what);
        return;
    }
    const uint64_t at = r.Pos();
    const std::optional<uint64_t> held = BloscBlockBytes(r.Bytes(bytes, what));
    if (r.Ok() && !(held && (*held == tableBytes || (*held == 128 && tableBytes <= 128))))
        r.Fail("damaged: grid metadata '__delayedload' has a compressed table at byte " +
               std::to_string(at) + " that does not hold its " + std::to_string(count) +
               " entries");
}

/// The per-leaf tables of a "__delayedload" value of `size` bytes, as OpenVDB's
/// DelayedLoadMetadata::readValue reads them: uint32 count, then a mask table (uint32
/// size, 0 for raw, and 1 byte per leaf) and a table of compressed sizes (uint32 size,
/// 0xffffffff for none, 0 for raw, and 8 bytes per leaf). OpenVDB sizes its tables by
/// the count, so the count is bounded by the leaves the file can hold (64 bytes of
/// value mask each).
void CheckDelayedLoad(Reader& r, uint32_t size, uint64_t fileSize) {
    if (size == 0) return;
    const char* what = "grid metadata '__delayedload'";
    const uint64_t end = r.Pos() + size;
    const uint32_t count = r.Read<uint32_t>(what);
    if (r.Ok() && count > fileSize / 64)
        r.Fail("damaged: grid metadata '__delayedload' counts " + std::to_string(count) +
               " leaves, more than the file can hold");
    CheckDelayedLoadTable(r, r.Read<uint32_t>(what), count, 1);
    const uint32_t sizes = r.Read<uint32_t>(what);
    if (sizes != 0xffffffffu) CheckDelayedLoadTable(r, sizes, count, 8);
    if (r.Ok() && r.Pos() > end)
        r.Fail("damaged: grid metadata '__delayedload' runs past its " +
               std::to_string(size) + " bytes");
    r.Skip(end - std::min(end, r.Pos()), what);
}

void CheckMetadata(Reader& r, const char* what, uint64_t fileSize) {
    const int32_t count = r.Read<int32_t>(what);
    if (r.Ok() && count < 0) r.Fail("damaged: a negative count of " + std::string(what));
    for (int32_t i = 0; i < count && r.Ok(); ++i) {
        const std::string name = r.String(what);
        const std::string type = r.String(what);
        const uint32_t size = r.Read<uint32_t>(what);
        const uint32_t fixed = FixedMetadataSize(type);
        if (r.Ok() && fixed != 0 && size != fixed)
            r.Fail("damaged: " + std::string(what) + " '" + name + "' of type " + type +
                   " says " + std::to_string(size) + " bytes, not " +
                   std::to_string(fixed));
        if (type == "__delayedload")
            CheckDelayedLoad(r, size, fileSize);
        else
            r.Skip(size, what);
    }
}

/// One descriptor and its grid's metadata; leaves the reader at the grid's end.
void CheckGrid(Reader& r, uint64_t fileSize, std::vector<GridRecord>* grids) {
    GridRecord g;
    const std::string name = r.String("a grid descriptor");
    g.uniqueName = name;
    g.type = r.String("a grid descriptor");
    const std::string halfSuffix = "_HalfFloat";
    if (g.type.size() > halfSuffix.size() &&
        g.type.compare(g.type.size() - halfSuffix.size(), halfSuffix.size(),
                       halfSuffix) == 0) {
        g.type.resize(g.type.size() - halfSuffix.size());
        g.half = true;
    }
    // An instance shares its parent's tree: it has no block of its own.
    g.instanceParent = r.String("a grid descriptor");
    const bool instance = !g.instanceParent.empty();
    const int64_t gridPos = r.Read<int64_t>("a grid descriptor");
    const int64_t blockPos = r.Read<int64_t>("a grid descriptor");
    const int64_t endPos = r.Read<int64_t>("a grid descriptor");
    if (!r.Ok()) return;
    const int64_t dataPos = instance ? endPos : blockPos;
    const bool inOrder = int64_t(r.Pos()) <= gridPos && gridPos <= dataPos &&
                         dataPos <= endPos && uint64_t(endPos) <= fileSize;
    if (!inOrder) {
        r.Fail("damaged: grid '" + name + "' is said to span bytes " +
               std::to_string(gridPos) + " to " + std::to_string(endPos) +
               (uint64_t(endPos) > fileSize && gridPos <= endPos
                    ? ", past the end of the file at byte " + std::to_string(fileSize)
                    : ", which is not a valid range"));
        return;
    }
    r.Seek(uint64_t(gridPos));
    g.compression = r.Read<uint32_t>("a grid's compression flags");
    CheckMetadata(r, "grid metadata", fileSize);
    if (r.Ok() && int64_t(r.Pos()) > dataPos)
        r.Fail("damaged: the metadata of grid '" + name + "' runs past its data");
    g.transformPos = r.Pos();
    g.blockPos = uint64_t(dataPos);
    g.endPos = uint64_t(endPos);
    if (r.Ok() && grids) grids->push_back(g);
    r.Seek(uint64_t(endPos));
}

}  // namespace

std::string LayoutProblem(const std::string& path, bool needGrids,
                          std::vector<GridRecord>* records) {
    uint64_t size = 0;
    std::string problem = InputFileProblem(path, kMaxVdbFileBytes, &size);
    if (!problem.empty()) return problem;
    Reader r(path, size);
    CheckHeader(r);
    CheckMetadata(r, "file metadata", size);
    const int32_t grids = r.Read<int32_t>("the grid count");
    if (r.Ok() && grids < 0) r.Fail("damaged: a negative grid count");
    for (int32_t i = 0; i < grids && r.Ok(); ++i) CheckGrid(r, size, records);
    if (r.Ok() && needGrids && grids == 0) return "the file has no grids";
    return r.Problem();
}

std::optional<uint64_t> BloscBlockBytes(const std::string& block) {
#if MLT_HAVE_BLOSC
    size_t nbytes = 0;
    if (blosc_cbuffer_validate(block.data(), block.size(), &nbytes) == 0) return nbytes;
#else
    (void)block;
#endif
    return std::nullopt;
}

bool BlockDecompresses(const std::string& block, uint64_t bytes, bool blosc) {
    std::vector<char> scratch(std::max<uint64_t>(bytes, 1));
    if (blosc) {
#if MLT_HAVE_BLOSC
        return bytes <= uint64_t(std::numeric_limits<int>::max()) &&
               blosc_decompress_ctx(block.data(), scratch.data(), bytes, 1) == int(bytes);
#else
        return false;
#endif
    }
#if MLT_HAVE_ZLIB
    // OpenVDB looks at the size uncompress() leaves, not at its status.
    uLongf size = uLongf(bytes);
    uncompress(reinterpret_cast<Bytef*>(scratch.data()), &size,
               reinterpret_cast<const Bytef*>(block.data()), uLong(block.size()));
    return size == bytes;
#else
    return false;
#endif
}

std::string ConsistencyProblem(const openvdb::GridBase& grid) {
    const std::string what = "damaged: grid '" + grid.getName() + "' has ";
    const auto count = grid.getMetadata<openvdb::Int64Metadata>("file_voxel_count");
    if (count && uint64_t(count->value()) != grid.activeVoxelCount())
        return what + std::to_string(grid.activeVoxelCount()) +
               " active voxels where the file says " + std::to_string(count->value());
    const auto lo = grid.getMetadata<openvdb::Vec3IMetadata>("file_bbox_min");
    const auto hi = grid.getMetadata<openvdb::Vec3IMetadata>("file_bbox_max");
    if (lo && hi && grid.activeVoxelCount() > 0) {
        const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
        if (box.min().asVec3i() != lo->value() || box.max().asVec3i() != hi->value())
            return what + "another bounding box than the file says";
    }
    return "";
}

std::string ReadFailure(const std::exception& e) {
    if (dynamic_cast<const std::bad_alloc*>(&e))
        return "damaged: a size read from it is too large to allocate";
    return e.what();
}

}  // namespace mlt::vdb
