#include "support/paths.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace mlt::test {

std::string SourcePath(const std::string& rel) {
    return std::string(MLT_SOURCE_DIR) + "/" + rel;
}

std::string SharedPath(const std::string& rel) {
    return std::string(MLT_SHARED_DIR) + "/" + rel;
}

bool SharedAvailable(const std::string& rel) {
    return std::filesystem::exists(SharedPath(rel));
}

std::string TempDir(const std::string& name) {
    // The process id keeps parallel test processes (ctest -j, other build trees on the
    // same machine) out of each other's folders.
    auto dir = std::filesystem::temp_directory_path() /
               ("mlt-test-" + name + "-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

}  // namespace mlt::test
