#pragma once
/// Paths that tests need: the source tree, the shared assets beside it, a fresh
/// temporary folder per test.

#include <string>

namespace mlt::test {

std::string SourcePath(const std::string& rel);
/// `../shared/<rel>` of the source tree (real-data assets that the project does not
/// ship).
std::string SharedPath(const std::string& rel);
bool SharedAvailable(const std::string& rel);
/// An empty folder under the system temp directory, unique to `name` and this process.
std::string TempDir(const std::string& name);

}  // namespace mlt::test
