// The layout of a .vdb file (OpenVDB's io::Archive, file versions 222 and later):
//   header: int64 magic, uint32 file version, uint32 library major and minor, char
//     "has grid offsets", 36 characters of UUID;
//   metadata: int32 count, then per entry string name, string type, uint32 size and
//     size bytes (a string is a uint32 length and its bytes);
//   int32 grid count, then per grid a descriptor (string name, string type, string
//     instance parent, int64 grid, block and end positions) followed by the grid
//     (uint32 compression, its metadata, transform, topology, buffers) up to its end
//     position, where the next descriptor starts.

#include "vdb_check.h"

#include <cstdint>
#include <fstream>
#include <new>

#include "mlt/io/input_file.h"

namespace mlt::vdb {
namespace {

constexpr int64_t kMagic = 0x56444220;
constexpr uint32_t kFirstVersion = 222;  // OpenVDB 3.0 and later (node mask compression)

/// Bounds-checked little reads; the first failure is kept as the problem.
class Reader {
public:
    Reader(const std::string& path, uint64_t size)
        : in_(path, std::ios::binary), size_(size) {}

    bool Ok() const { return problem_.empty(); }
    const std::string& Problem() const { return problem_; }
    uint64_t Pos() const { return pos_; }
    void Fail(const std::string& problem) {
        if (problem_.empty()) problem_ = problem;
    }
    template <typename T>
    T Read(const char* what) {
        T v{};
        if (Need(sizeof(T), what)) in_.read(reinterpret_cast<char*>(&v), sizeof(T));
        Advance(sizeof(T));
        return v;
    }
    std::string String(const char* what) {
        const uint32_t n = Read<uint32_t>(what);
        std::string s;
        if (!Need(n, what)) return s;
        s.resize(n);
        in_.read(&s[0], n);
        Advance(n);
        return s;
    }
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

private:
    bool Need(uint64_t n, const char* what) {
        if (!Ok()) return false;
        if (n <= size_ - pos_) return true;
        Fail("damaged: " + std::string(what) + " at byte " + std::to_string(pos_) +
             " needs " + std::to_string(n) + " bytes, but the file ends at byte " +
             std::to_string(size_));
        return false;
    }
    void Advance(uint64_t n) {
        if (!Ok()) return;
        pos_ += n;
        if (!in_) Fail("cannot read the file");
    }

    std::ifstream in_;
    uint64_t size_, pos_ = 0;
    std::string problem_;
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

void CheckMetadata(Reader& r, const char* what) {
    const int32_t count = r.Read<int32_t>(what);
    if (r.Ok() && count < 0) r.Fail("damaged: a negative count of " + std::string(what));
    for (int32_t i = 0; i < count && r.Ok(); ++i) {
        r.String(what);
        r.String(what);
        r.Skip(r.Read<uint32_t>(what), what);
    }
}

/// One descriptor and its grid's metadata; leaves the reader at the grid's end.
void CheckGrid(Reader& r, uint64_t fileSize) {
    const std::string name = r.String("a grid descriptor");
    r.String("a grid descriptor");
    // An instance shares its parent's tree: it has no block of its own.
    const bool instance = !r.String("a grid descriptor").empty();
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
    r.Skip(sizeof(uint32_t), "a grid's compression flags");
    CheckMetadata(r, "grid metadata");
    if (r.Ok() && int64_t(r.Pos()) > dataPos)
        r.Fail("damaged: the metadata of grid '" + name + "' runs past its data");
    r.Seek(uint64_t(endPos));
}

}  // namespace

std::string LayoutProblem(const std::string& path, bool needGrids) {
    uint64_t size = 0;
    std::string problem = InputFileProblem(path, kMaxVdbFileBytes, &size);
    if (!problem.empty()) return problem;
    Reader r(path, size);
    CheckHeader(r);
    CheckMetadata(r, "file metadata");
    const int32_t grids = r.Read<int32_t>("the grid count");
    if (r.Ok() && grids < 0) r.Fail("damaged: a negative grid count");
    for (int32_t i = 0; i < grids && r.Ok(); ++i) CheckGrid(r, size);
    if (r.Ok() && needGrids && grids == 0) return "the file has no grids";
    return r.Problem();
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
