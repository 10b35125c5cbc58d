// Damaged, special and extreme .vdb files (issue 11, classes 6, 8 and 10): each is
// refused with one InputError that says what is wrong, or loads within bounded memory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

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
    p.emissionGrid = "temperature";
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
