// GridDataProblem: a grid's transform, tree topology and tree buffers, parsed as
// OpenVDB 10 reads them, before it does. OpenVDB's reader trusts the file: a block of
// leaf values whose stored length is damaged is read into the leaf's buffer whatever
// its length (io::bloscFromStream and unzipFromStream check the length only after
// reading), and a damaged blosc block is decompressed without a look at its header.
//
// The layout after a grid's metadata (math/Maps.h, tree/RootNode.h, InternalNode.h,
// LeafNode.h, LeafNodeBool.h, LeafNodeMask.h, io/Compression.h; file version >= 222):
//   transform: string map type, the map's fields (a frustum: its box, taper, depth, then
//     a second map with its own type string);
//   topology: int32 buffer count (1); root: background value, uint32 tile and child
//     counts, tiles (int32 x 3 origin, value, bool active), children (origin, then the
//     node); an internal node: child mask, value mask, its values (below), then its
//     children in child-mask order; a leaf: its value mask (a mask leaf: its bits);
//   buffers, up to the grid's end: every leaf in the order of the topology: value mask
//     again, then its values (a bool leaf: value mask, origin and value bits; a mask
//     leaf: bits and origin).
// Node values (io::readCompressedValues): int8 tag (0-6), one or two inactive values
// (tags 2, 4, 5), a selection mask (tags 3, 4, 5), then the active values only (with
// the grid's COMPRESS_ACTIVE_MASK flag and tag < 6) or all of them, as half floats when
// the grid is saved so; blosc or zip blocks are an int64 length (negative: raw bytes)
// and the bytes.

#include <openvdb/io/GridDescriptor.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <optional>
#include <vector>

#include "vdb_check.h"
#include "vdb_reader.h"

namespace mlt::vdb {
namespace {

using Coord = std::array<int32_t, 3>;

/// How a tree type's values are laid out: Tree_<value>_5_4_3.
struct TreeLayout {
    uint32_t valueBytes;  ///< sizeof(ValueType): background, tiles, inactive values
    uint32_t savedBytes;  ///< per value in node arrays (2 or 6 for half floats)
    bool halfReal;        ///< read as half floats (an empty array is then not read)
    enum class Leaf { Values, Bool, Mask } leaf;
};

std::optional<TreeLayout> LayoutOf(const GridRecord& g) {
    using Leaf = TreeLayout::Leaf;
    struct Row {
        const char* value;
        uint32_t bytes, halfBytes;
        Leaf leaf;
    };
    static const Row kRows[] = {
        {"float", 4, 2, Leaf::Values},   {"double", 8, 2, Leaf::Values},
        {"int32", 4, 4, Leaf::Values},   {"int64", 8, 8, Leaf::Values},
        {"vec3i", 12, 12, Leaf::Values}, {"vec3s", 12, 6, Leaf::Values},
        {"vec3d", 24, 6, Leaf::Values},  {"bool", 1, 1, Leaf::Bool},
        {"mask", 1, 1, Leaf::Mask}};
    for (const Row& row : kRows) {
        if (g.type != std::string("Tree_") + row.value + "_5_4_3") continue;
        const bool half = g.half && row.halfBytes != row.bytes;
        return TreeLayout{row.bytes, half ? row.halfBytes : row.bytes, half, row.leaf};
    }
    return std::nullopt;
}

/// Bytes of a transform's map of type `type` after its type string, or 0 when OpenVDB
/// does not know the type. A frustum's second map follows it (its size not counted).
uint64_t MapBytes(const std::string& type) {
    if (type == "AffineMap" || type == "UnitaryMap") return 128;  // Mat4d
    if (type == "ScaleMap" || type == "UniformScaleMap") return 5 * 24;
    if (type == "TranslationMap") return 24;
    if (type == "ScaleTranslateMap" || type == "UniformScaleTranslateMap") return 6 * 24;
    if (type == "NonlinearFrustumMap") return 48 + 16;  // BBoxd, taper, depth
    return 0;
}

std::string Str(const Coord& c) {
    return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " +
           std::to_string(c[2]) + ")";
}

int Popcount(const std::string& mask) {
    int n = 0;
    for (size_t i = 0; i + 8 <= mask.size(); i += 8) {
        uint64_t w;
        std::memcpy(&w, mask.data() + i, 8);
        n += __builtin_popcountll(w);
    }
    return n;
}

bool BitOn(const std::string& mask, uint32_t i) {
    return (uint8_t(mask[i >> 3]) >> (i & 7)) & 1;  // NodeMask: little-endian words
}

/// The parse of one grid's data: bounded reads from its part of the file, the first
/// problem kept.
class GridParse : public ByteReader {
public:
    GridParse(const std::string& path, const GridRecord& g, const TreeLayout* layout)
        : ByteReader(path, g.transformPos, g.endPos), g_(g), layout_(layout) {}

    /// The transform: up to the grid's end for an instance, else the topology follows.
    void Transform(bool instance) {
        if (instance)
            SetLimit(g_.endPos, "the grid ends");
        else
            SetLimit(g_.blockPos, "its buffers start");
        const std::string type = String("a transform");
        Map(type, /*second=*/false);
        if (type == "NonlinearFrustumMap") Map(String("a transform"), true);
        if (instance) ExpectAt(g_.endPos, "its transform", "the grid ends");
    }

    /// The topology, up to the buffers, then the buffers, up to the grid's end.
    void Tree() {
        const int32_t buffers = Read<int32_t>("a tree");
        if (Ok() && buffers != 1)
            Fail("has a tree of " + std::to_string(buffers) + " buffers, not 1");
        Root();
        ExpectAt(g_.blockPos, "its topology", "its buffers start");
        SetLimit(g_.endPos, "the grid ends");
        for (const Leaf& leaf : leaves_) {
            if (!Ok()) break;
            LeafBuffers(leaf);
        }
        ExpectAt(g_.endPos, "its buffers", "the grid ends");
    }

private:
    struct Leaf {
        Coord origin;
        int active;  ///< value mask bits on (Values and Bool leaves)
    };

    void Fail(const std::string& what) {
        Keep("damaged: grid '" +
             openvdb::io::GridDescriptor::nameAsString(g_.uniqueName) + "' " + what);
    }
    void SetLimit(uint64_t limit, const char* name) {
        ByteReader::SetLimit(limit);
        limitName_ = name;
    }
    std::string PastLimit(uint64_t n, const char* what) const override {
        return "damaged: grid '" +
               openvdb::io::GridDescriptor::nameAsString(g_.uniqueName) + "' has " +
               std::string(what) + " at byte " + std::to_string(Pos()) + " needing " +
               std::to_string(n) + " bytes, past byte " + std::to_string(Limit()) +
               " where " + limitName_;
    }
    std::string Unreadable() const override {
        return "damaged: grid '" +
               openvdb::io::GridDescriptor::nameAsString(g_.uniqueName) +
               "' cannot be read from the file";
    }
    void ExpectAt(uint64_t at, const char* part, const char* where) {
        if (Ok() && Pos() != at)
            Fail("has " + std::string(part) + " ending at byte " + std::to_string(Pos()) +
                 ", not at byte " + std::to_string(at) + " where " + where);
    }
    Coord ReadCoord(const char* what) {
        Coord c;
        for (int32_t& x : c) x = Read<int32_t>(what);
        return c;
    }
    /// A bool (a tile's active flag, a bool tree's value) must be 0 or 1.
    void Bool(const char* what) {
        const uint64_t at = Pos();
        const uint8_t b = Read<uint8_t>(what);
        if (Ok() && b > 1)
            Fail("has " + std::string(what) + " of " + std::to_string(b) + " at byte " +
                 std::to_string(at) + ", not a bool");
    }
    void Value(const char* what) {
        if (layout_->leaf == TreeLayout::Leaf::Values)
            Skip(layout_->valueBytes, what);
        else
            Bool(what);
    }

    void Map(const std::string& type, bool second) {
        if (!Ok()) return;
        const uint64_t bytes = MapBytes(type);
        if (bytes == 0 || (second && type == "NonlinearFrustumMap")) {
            Fail("has a transform of unknown type '" + type.substr(0, 64) + "'");
            return;
        }
        Skip(bytes, "its transform");
    }

    void Root() {
        Value("the background value");
        const uint32_t tiles = Read<uint32_t>("the root node");
        const uint32_t children = Read<uint32_t>("the root node");
        // The root's table is a std::map by origin, read back in its order: origins
        // must be distinct, ascending as written, and aligned to the child nodes.
        std::vector<Coord> tileOrigins;
        for (uint32_t n = 0; n < tiles && Ok(); ++n) {
            const Coord c =
                RootOrigin(tileOrigins.empty() ? nullptr : &tileOrigins.back());
            Value("a root tile's value");
            Bool("a root tile's active flag");
            tileOrigins.push_back(c);
        }
        Coord previous{};
        for (uint32_t n = 0; n < children && Ok(); ++n) {
            const Coord c = RootOrigin(n == 0 ? nullptr : &previous);
            if (Ok() && std::binary_search(tileOrigins.begin(), tileOrigins.end(), c))
                Fail("has a root child and a root tile at " + Str(c));
            previous = c;
            Internal(5, c);
        }
    }
    Coord RootOrigin(const Coord* previous) {
        const uint64_t at = Pos();
        const Coord c = ReadCoord("the root node");
        if (!Ok()) return c;
        const int32_t align = (1 << (5 + 4 + 3)) - 1;
        if ((c[0] & align) || (c[1] & align) || (c[2] & align))
            Fail("has a root entry at byte " + std::to_string(at) + " whose origin " +
                 Str(c) + " is not a multiple of 4096");
        else if (previous && !(*previous < c))
            Fail("has root entries out of order at byte " + std::to_string(at) + ": " +
                 Str(*previous) + " then " + Str(c));
        return c;
    }

    /// An internal node of 2^(3 log2) values at `origin` and its subtree's topology.
    void Internal(int log2, const Coord& origin) {
        const uint32_t size = 1u << (3 * log2);
        const std::string children = Bytes(size / 8, "an internal node's child mask");
        const std::string values = Bytes(size / 8, "an internal node's value mask");
        if (!Ok()) return;
        NodeValues(size, Popcount(values), "an internal node's values",
                   /*mustDecompress=*/true);
        const int childTotal = log2 == 5 ? 4 + 3 : 3;
        const uint32_t dim = 1u << log2;
        for (uint32_t i = 0; i < size && Ok(); ++i) {
            if (!BitOn(children, i)) continue;
            const uint32_t local[3] = {i >> (2 * log2), (i >> log2) & (dim - 1),
                                       i & (dim - 1)};
            Coord c;
            for (int a = 0; a < 3; ++a)
                c[a] = origin[a] + int32_t(local[a] << childTotal);
            if (log2 == 5)
                Internal(4, c);
            else
                leaves_.push_back({c, Popcount(Bytes(64, "a leaf's value mask"))});
        }
    }

    void LeafBuffers(const Leaf& leaf) {
        const uint64_t at = Pos();
        const std::string mask = Bytes(64, "a leaf's buffers");
        if (!Ok()) return;
        if (layout_->leaf != TreeLayout::Leaf::Mask && Popcount(mask) != leaf.active) {
            Fail("has a leaf at " + Str(leaf.origin) + " whose value mask at byte " +
                 std::to_string(at) + " differs from its topology's");
            return;
        }
        if (layout_->leaf == TreeLayout::Leaf::Values) {
            NodeValues(512, leaf.active, "a leaf's values");
            return;
        }
        const uint64_t originAt = Pos();
        if (ReadCoord("a leaf's origin") != leaf.origin && Ok())
            Fail("has a leaf at " + Str(leaf.origin) + " whose buffers at byte " +
                 std::to_string(originAt) + " give another origin");
        if (layout_->leaf == TreeLayout::Leaf::Bool) Skip(64, "a leaf's value bits");
    }

    /// io::readCompressedValues of a node of `size` values, `active` of them active.
    /// `mustDecompress`: a compressed block is also decompressed, for OpenVDB must not
    /// throw there (an internal node's values, read with the topology: a throw leaks
    /// the root's child being read, which RootNode::readTopology adds to its table only
    /// once read; a leaf's values are read into a whole tree).
    void NodeValues(uint32_t size, int active, const char* what,
                    bool mustDecompress = false) {
        const uint64_t at = Pos();
        const int8_t tag = Read<int8_t>(what);
        if (!Ok()) return;
        if (tag < 0 || tag > 6) {
            Fail("has " + std::string(what) + " at byte " + std::to_string(at) +
                 " with an unknown compression tag " + std::to_string(tag));
            return;
        }
        if (tag == 2 || tag == 4 || tag == 5) Value("an inactive value");
        if (tag == 5) Value("an inactive value");
        if (tag == 3 || tag == 4 || tag == 5) Skip(size / 8, "a selection mask");
        const bool maskCompressed = g_.compression & 0x2;  // io::COMPRESS_ACTIVE_MASK
        const uint64_t count = maskCompressed && tag != 6 ? uint64_t(active) : size;
        if (layout_->halfReal && count == 0) return;  // HalfReader reads nothing
        const uint64_t bytes = count * layout_->savedBytes;
        if (g_.compression & 0x4)  // io::COMPRESS_BLOSC
            Block(bytes, /*blosc=*/true, mustDecompress, what);
        else if (g_.compression & 0x1)  // io::COMPRESS_ZIP
            Block(bytes, /*blosc=*/false, mustDecompress, what);
        else
            Skip(bytes, what);
    }

    /// A blosc or zip block of a node's `bytes` bytes of values.
    void Block(uint64_t bytes, bool blosc, bool mustDecompress, const char* what) {
        const uint64_t at = Pos();
        const int64_t n = Read<int64_t>(what);
        if (!Ok()) return;
        if (n <= 0) {  // stored raw
            const uint64_t raw = uint64_t(0) - uint64_t(n);
            if (raw != bytes) {
                Fail("has " + std::string(what) + " at byte " + std::to_string(at) +
                     " said to be " + std::to_string(raw) +
                     " bytes, where the node holds " + std::to_string(bytes));
                return;
            }
            Skip(raw, what);
            return;
        }
        const std::string block = Bytes(uint64_t(n), what);
        if (!Ok()) return;
        if (blosc && BloscBlockBytes(block) != std::optional<uint64_t>(bytes))
            Fail("has " + std::string(what) + " at byte " + std::to_string(at) +
                 " in a blosc block that does not hold the " + std::to_string(bytes) +
                 " bytes of its node");
        else if (mustDecompress && !BlockDecompresses(block, bytes, blosc))
            Fail("has " + std::string(what) + " at byte " + std::to_string(at) +
                 " in a " + (blosc ? "blosc" : "zip") +
                 " block that does not decompress to the " + std::to_string(bytes) +
                 " bytes of its node");
    }

    const GridRecord& g_;
    const TreeLayout* layout_;
    const char* limitName_ = "the grid ends";
    std::vector<Leaf> leaves_;
};

}  // namespace

std::string GridDataProblem(const std::string& path, const GridRecord& grid) {
    const bool instance = !grid.instanceParent.empty();
    const std::optional<TreeLayout> layout = LayoutOf(grid);
    if (!layout && !instance)
        return "grid '" + openvdb::io::GridDescriptor::nameAsString(grid.uniqueName) +
               "' has type " + grid.type + (grid.half ? " (half float)" : "") +
               ", whose data mlt cannot check before reading it";
    GridParse parse(path, grid, layout ? &*layout : nullptr);
    parse.Transform(instance);
    if (!instance) parse.Tree();
    return parse.Problem();
}

}  // namespace mlt::vdb
