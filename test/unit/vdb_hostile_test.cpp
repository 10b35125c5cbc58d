// Damaged, special and extreme .vdb files (issue 11, classes 6, 8 and 10): each is
// refused with one InputError that says what is wrong, or loads within bounded memory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <vector>

#include "mlt/core/error.h"
#include "mlt/media/vdb_file.h"
#include "mlt/media/vdb_generate.h"
#include "mlt/media/vdb_medium.h"
#include "support/input_error.h"
#include "support/media.h"
#include "support/paths.h"

namespace mlt {
namespace {

using test::VdbLoadError;
using test::VdbParams;

InputError DescribeError(const std::string& path) {
    return test::InputErrorOf([&] { DescribeVdbFile(path); });
}

/// A valid 8^3 grid "density" of ones, written to dir/name.
std::string GoodFile(const std::string& dir, const std::string& name) {
    const std::string path = test::TempDir(dir) + "/" + name;
    WriteVdbFromFunction(path, "density", {8, 8, 8}, Transform(),
                         [](int, int, int) { return 1.0f; });
    return path;
}

std::string ReadBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

/// Overwrites the 4 or 8 bytes after the first occurrence of `marker`.
template <typename T>
void Patch(std::string* bytes, const std::string& marker, T value) {
    const size_t at = bytes->find(marker);
    ASSERT_NE(at, std::string::npos) << marker;
    std::memcpy(&(*bytes)[at + marker.size()], &value, sizeof value);
}

// A truncated file made OpenVDB allocate what a garbage length said (gigabytes, then
// std::bad_alloc); a header-only one made mlt-vdbinfo print nothing and succeed.
TEST(VdbHostile, TruncatedFilesAreReportedAsDamaged) {
    const std::string path = GoodFile("vdb_hostile_trunc", "good.vdb");
    const std::string bytes = ReadBytes(path);
    const std::string cut = test::TempDir("vdb_hostile_trunc") + "/cut.vdb";
    WriteBytes(cut, bytes.substr(0, 200));
    const InputError e = VdbLoadError(VdbParams(cut));
    EXPECT_EQ(e.field(), "/media/0/file");
    EXPECT_NE(e.message().find("damaged: grid 'density' is said to span bytes"),
              std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("past the end of the file at byte 200"),
              std::string::npos);
    EXPECT_NE(DescribeError(cut).message().find("past the end of the file at byte 200"),
              std::string::npos);
    WriteBytes(cut, bytes.substr(0, 60));
    EXPECT_EQ(DescribeError(cut).message(),
              "damaged: file metadata at byte 57 needs 4 bytes, but the file ends at "
              "byte 60");
    WriteBytes(cut, bytes.substr(0, 10));
    EXPECT_NE(DescribeError(cut).message().find("damaged: the header"),
              std::string::npos);
}

// Sizes declared in the file are checked against the file before anything is read.
TEST(VdbHostile, DeclaredSizesPastTheEndAreRefused) {
    const std::string path = GoodFile("vdb_hostile_sizes", "good.vdb");
    std::string bytes = ReadBytes(path);
    // The file metadata "creator" (a string of 3 bytes) claims 4 GB.
    Patch(&bytes, std::string("creator\x06\0\0\0string", 17), uint32_t(0xfffffff0));
    WriteBytes(path, bytes);
    const std::string m = DescribeError(path).message();
    EXPECT_NE(m.find("damaged: file metadata at byte"), std::string::npos) << m;
    EXPECT_NE(m.find("needs 4294967280 bytes"), std::string::npos) << m;
    EXPECT_NE(VdbLoadError(VdbParams(path)).message().find("damaged"), std::string::npos);
}

// Damage that OpenVDB reads without complaint, caught by the statistics written with
// the grid (file_voxel_count).
TEST(VdbHostile, GridsThatContradictTheirStatisticsAreDamaged) {
    const std::string path = GoodFile("vdb_hostile_stats", "good.vdb");
    std::string bytes = ReadBytes(path);
    Patch(&bytes, std::string("file_voxel_count\x05\0\0\0int64\x08\0\0\0", 29),
          int64_t(511));
    WriteBytes(path, bytes);
    EXPECT_EQ(DescribeError(path).message(),
              "damaged: grid 'density' has 512 active voxels where the file says 511");
    const InputError e = VdbLoadError(VdbParams(path));
    EXPECT_EQ(e.field(), "/media/0/grid");
    EXPECT_NE(e.message().find("is damaged: grid 'density' has 512"), std::string::npos)
        << e.message();
}

// Only the grids of the roles are read: a damaged grid that no role takes (its
// statistics contradict its voxels) stops mlt-vdbinfo, which reads every grid, but
// not the medium.
TEST(VdbHostile, GridsOfNoRoleAreNotRead) {
    const std::string path = test::TempDir("vdb_hostile_unread") + "/two.vdb";
    WriteVdbFromFunctions(path, {8, 8, 8}, Transform(),
                          {{"junk", [](int, int, int) { return 1.0f; }},
                           {"density", [](int, int, int) { return 1.0f; }}});
    std::string bytes = ReadBytes(path);
    Patch(&bytes, std::string("file_voxel_count\x05\0\0\0int64\x08\0\0\0", 29),
          int64_t(511));  // the first grid's: junk
    WriteBytes(path, bytes);
    EXPECT_EQ(DescribeError(path).message(),
              "damaged: grid 'junk' has 512 active voxels where the file says 511");
    EXPECT_EQ(VdbMedium::Load(VdbParams(path))->DensityGrid(), "density");
    VdbMediumParams p = VdbParams(path);
    p.flame = {"junk", "/grids/flame"};
    EXPECT_EQ(VdbLoadError(p).field(), "/media/0/grids/flame");
}

// Issue 11's fuzz finding: 8 bytes of box.vdb overwritten by 0xff made a leaf's block
// say it held 4294967216 raw bytes; OpenVDB read them into the leaf's 1024-byte buffer
// and crashed. Its grid data is now parsed before OpenVDB reads it.
TEST(VdbHostile, FuzzFindingLeafLengthIsRefusedBeforeOpenVdbReadsIt) {
    const std::string path = test::SourcePath("test/data/bad/leaf_length.vdb");
    const std::string damage =
        "damaged: grid 'density' has a leaf's values at byte 113565 said to be "
        "4294967216 bytes, where the node holds 1024";
    const InputError e = VdbLoadError(VdbParams(path));
    EXPECT_EQ(e.field(), "/media/0/grid");
    EXPECT_EQ(e.message(), "'" + path + "' is " + damage);
    EXPECT_EQ(DescribeError(path).message(), damage);
}

/// GoodFile's one leaf (8^3 voxels of 1, all active, blosc + active mask): where its
/// buffers start (the last 64 bytes of 0xff: its value mask; the topology's copy
/// comes first), then its compression tag, its block length, its blosc header.
size_t LeafBuffers(const std::string& bytes) {
    const size_t at = bytes.rfind(std::string(64, '\xff'));
    EXPECT_NE(at, std::string::npos);
    return at;
}

// Every length and tag of a leaf's values is checked against the leaf before OpenVDB
// sees them.
TEST(VdbHostile, LeafBlocksAreCheckedAgainstTheirLeaf) {
    const std::string dir = test::TempDir("vdb_hostile_leaf");
    const std::string good = ReadBytes(GoodFile(dir, "good.vdb"));
    const size_t mask = LeafBuffers(good), tag = mask + 64, length = tag + 1;
    const size_t blosc = length + 8;
    ASSERT_EQ(good[tag], 0);  // no inactive values
    struct Case {
        std::string name;
        std::function<void(std::string*)> damage;
        std::string message;  ///< what follows "damaged: grid 'density' "
    };
    auto setLength = [length](int64_t n) {
        return [length, n](std::string* b) { std::memcpy(&(*b)[length], &n, 8); };
    };
    const std::string at = std::to_string(length);
    const std::vector<Case> cases = {
        {"raw, 8 bytes too long", setLength(-2056),
         "has a leaf's values at byte " + at +
             " said to be 2056 bytes, where the node "
             "holds 2048"},
        {"raw, the most negative", setLength(std::numeric_limits<int64_t>::min()),
         "has a leaf's values at byte " + at +
             " said to be 9223372036854775808 bytes, where the node holds 2048"},
        {"compressed, past the end", setLength(int64_t(1) << 40),
         "has a leaf's values at byte " + std::to_string(length + 8) +
             " needing 1099511627776 bytes, past byte " + std::to_string(good.size()) +
             " where the grid ends"},
        {"blosc header says 4096 bytes",
         [blosc](std::string* b) {
             const uint32_t n = 4096;
             std::memcpy(&(*b)[blosc + 4], &n, 4);
         },
         "has a leaf's values at byte " + at +
             " in a blosc block that does not hold the 2048 bytes of its node"},
        {"unknown tag", [tag](std::string* b) { (*b)[tag] = 7; },
         "has a leaf's values at byte " + std::to_string(tag) +
             " with an unknown compression tag 7"},
        {"value mask differs", [mask](std::string* b) { (*b)[mask] = '\x7f'; },
         "has a leaf at (0, 0, 0) whose value mask at byte " + std::to_string(mask) +
             " differs from its topology's"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        std::string bytes = good;
        c.damage(&bytes);
        const std::string path = dir + "/damaged.vdb";
        WriteBytes(path, bytes);
        const InputError e = VdbLoadError(VdbParams(path));
        EXPECT_EQ(e.field(), "/media/0/grid");
        EXPECT_EQ(e.message(), "'" + path + "' is damaged: grid 'density' " + c.message);
        EXPECT_EQ(DescribeError(path).message(), "damaged: grid 'density' " + c.message);
    }
}

// OpenVDB reads a metadata value of a known type by the type's size, whatever size the
// file gives, and sizes the tables of "__delayedload" by the counts in them.
TEST(VdbHostile, MetadataValuesAreCheckedAgainstTheirType) {
    const std::string path = GoodFile("vdb_hostile_meta", "good.vdb");
    const std::string good = ReadBytes(path);
    std::string bytes = good;
    Patch(&bytes, std::string("file_voxel_count\x05\0\0\0int64", 25), uint32_t(9));
    WriteBytes(path, bytes);
    EXPECT_NE(VdbLoadError(VdbParams(path))
                  .message()
                  .find("damaged: grid metadata 'file_voxel_count' of type int64 says 9 "
                        "bytes, not 8"),
              std::string::npos);
    bytes = good;
    Patch(&bytes, std::string("__delayedload\x15\0\0\0", 17), uint32_t(0x7fffffff));
    WriteBytes(path, bytes);
    EXPECT_NE(
        DescribeError(path).message().find(
            "damaged: grid metadata '__delayedload' counts 2147483647 leaves, more than "
            "the file can hold"),
        std::string::npos)
        << DescribeError(path).message();
}

TEST(VdbHostile, FileWithoutGridsSaysSo) {
    const std::string path = test::TempDir("vdb_hostile_empty") + "/none.vdb";
    WriteVdbFromFunctions(path, {1, 1, 1}, Transform(), {});
    EXPECT_EQ(DescribeError(path).message(), "the file has no grids");
    EXPECT_NE(VdbLoadError(VdbParams(path)).message().find("the file has no grids"),
              std::string::npos);
}

TEST(VdbHostile, SpecialFilesAreRefused) {
    EXPECT_EQ(DescribeError("/dev/zero").message(), "not a regular file");
    EXPECT_EQ(VdbLoadError(VdbParams("/dev/zero")).message(),
              "cannot read VDB file '/dev/zero': not a regular file");
}

// Two voxels 2^31 apart on every axis asked for 8.6e9 macro cells (std::bad_alloc).
TEST(VdbHostile, FarApartVoxelsLoadInBoundedMemory) {
    const std::string path = test::TempDir("vdb_hostile_far") + "/far.vdb";
    const int h = 1 << 30;
    WriteVdbVoxels(path, "density",
                   {{{-h, -h, -h}, 1.0f}, {{h - 1, h - 1, h - 1}, 1.0f}});
    const auto m = VdbMedium::Load(VdbParams(path));
    EXPECT_LE(m->MacroCellCount(), size_t(1) << 24);
    EXPECT_GE(m->Bounds().hi.x, float(h - 1));
    EXPECT_LE(m->Bounds().lo.x, -float(h));
}

// A NaN background was counted as billions of NaN voxels (every inactive tile).
TEST(VdbHostile, NanBackgroundIsNamedAsTheBackground) {
    const std::string path = test::TempDir("vdb_hostile_nan_bg") + "/nan.vdb";
    WriteVdbVoxels(path, "density", {{{0, 0, 0}, 1.0f}}, std::nanf(""));
    EXPECT_EQ(
        VdbLoadError(VdbParams(path)).message(),
        "grid 'density' has background value nan; a density must be finite, and the "
        "background 0");
}

// An emission grid's NaNs were called a density problem.
TEST(VdbHostile, EmissionProblemsAreCalledEmission) {
    const std::string path = test::TempDir("vdb_hostile_emission") + "/fire.vdb";
    WriteVdbFromFunctions(
        path, {8, 8, 8}, Transform(),
        {{"density", [](int, int, int) { return 1.0f; }},
         {"temperature", [](int i, int, int) { return i == 3 ? std::nanf("") : 1.0f; }}});
    VdbMediumParams p = VdbParams(path);
    p.flame = {"temperature", "/emission_grid"};
    const InputError e = VdbLoadError(p);
    EXPECT_EQ(e.field(), "/media/0/emission_grid");
    EXPECT_EQ(e.message(),
              "emission grid 'temperature' has 64 NaN or infinite voxel values; an "
              "emission must be finite");
}

// Class 8: a voxel size in the file's transform can carry a grid past the world limit.
TEST(VdbHostile, GridBeyondTheWorldLimitIsRefused) {
    const std::string path = test::TempDir("vdb_hostile_huge_voxels") + "/huge.vdb";
    WriteVdbFromFunction(path, "density", {4, 4, 4}, Transform::Scale(Vec3(1e30f)),
                         [](int, int, int) { return 1.0f; });
    const InputError e = VdbLoadError(VdbParams(path));
    EXPECT_EQ(e.field(), "/media/0/grid");
    EXPECT_NE(e.message().find("in world space; coordinates must be within +-1e+15"),
              std::string::npos)
        << e.message();
}

}  // namespace
}  // namespace mlt
