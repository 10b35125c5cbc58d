#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "mlt/core/error.h"
#include "mlt/io/atomic_file.h"
#include "support/paths.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteText(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

size_t FileCount(const std::string& dir) {
    return size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, TempPathIsHiddenBesideTargetAndKeepsExtension) {
    const std::string tmp = AtomicTempPath("/some/dir/out.exr");
    EXPECT_EQ(fs::path(tmp).parent_path(), fs::path("/some/dir"));
    EXPECT_EQ(fs::path(tmp).extension(), ".exr");
    EXPECT_EQ(fs::path(tmp).filename().string()[0], '.');
    EXPECT_NE(tmp, AtomicTempPath("/some/dir/out.exr"));
}

TEST(AtomicFile, WritesThenRenamesAndLeavesNoTemp) {
    const std::string dir = test::TempDir("atomic_write");
    const std::string path = dir + "/a.txt";
    std::string seenTmp;
    WriteFileAtomically(path, [&](const std::string& tmp) {
        seenTmp = tmp;
        EXPECT_FALSE(fs::exists(path));
        WriteText(tmp, "new");
    });
    EXPECT_EQ(ReadText(path), "new");
    EXPECT_FALSE(fs::exists(seenTmp));
    EXPECT_EQ(FileCount(dir), 1u);
}

TEST(AtomicFile, ExceptionKeepsOldFileAndRemovesTemp) {
    const std::string dir = test::TempDir("atomic_throw");
    const std::string path = dir + "/a.txt";
    WriteText(path, "old");
    EXPECT_THROW(WriteFileAtomically(path,
                                     [&](const std::string& tmp) {
                                         WriteText(tmp, "half");
                                         throw std::runtime_error("disk full");
                                     }),
                 std::runtime_error);
    EXPECT_EQ(ReadText(path), "old");
    EXPECT_EQ(FileCount(dir), 1u);
}

TEST(AtomicFile, ReplacesTheTargetByRename) {
    const std::string dir = test::TempDir("atomic_replace");
    const std::string path = dir + "/a.txt";
    WriteText(path, "old");
    std::ifstream oldReader(path);  // a reader that opened the file before the write
    WriteFileAtomically(path, [&](const std::string& tmp) { WriteText(tmp, "new"); });
    EXPECT_EQ(ReadText(path), "new");
    std::string seen(std::istreambuf_iterator<char>(oldReader), {});
    EXPECT_EQ(seen, "old");  // still the complete old file: replaced, not truncated
}

TEST(AtomicFile, MissingFolderOrNoFileIsInputError) {
    const std::string dir = test::TempDir("atomic_errors");
    try {
        WriteFileAtomically(dir + "/no/such/a.txt", [](const std::string&) {});
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), dir + "/no/such/a.txt");
    }
    EXPECT_THROW(WriteFileAtomically(dir + "/b.txt", [](const std::string&) {}),
                 InputError);
    EXPECT_EQ(FileCount(dir), 0u);
}

}  // namespace
}  // namespace mlt
