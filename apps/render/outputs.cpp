#include "outputs.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "mlt/core/error.h"

namespace mlt::app {
namespace {

namespace fs = std::filesystem;

/// Whether a and b name the same file: the same inode when both exist, else the same
/// absolute, normalised path.
bool SameFile(const std::string& a, const std::string& b) {
    std::error_code ec;
    if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec) && !ec;
    return fs::weakly_canonical(fs::absolute(a), ec) ==
           fs::weakly_canonical(fs::absolute(b), ec);
}

std::vector<std::string> Inputs(const SceneDesc& scene) {
    std::vector<std::string> inputs = {scene.file};
    for (const MediumDesc& m : scene.media)
        if (m.Vdb()) inputs.push_back(m.Vdb()->file);
    for (const ShapeDesc& s : scene.shapes)
        if (!s.file.empty()) inputs.push_back(s.file);
    return inputs;
}

void CheckOne(const OutputFile& out) {
    auto fail = [&](const std::string& why) { throw InputError("", out.flag, why); };
    std::error_code ec;
    fs::file_status st = fs::symlink_status(out.path, ec);
    if (fs::exists(st) && !fs::is_regular_file(fs::status(out.path, ec)))
        fail("'" + out.path + "' exists and is not a regular file");
    fs::path folder = fs::path(out.path).parent_path();
    if (folder.empty()) folder = ".";
    if (!fs::is_directory(folder, ec))
        fail("folder '" + folder.string() + "' does not exist");
    if (::access(folder.c_str(), W_OK) != 0)
        fail("folder '" + folder.string() + "' is not writable");
}

}  // namespace

void CheckOutputs(const std::vector<OutputFile>& outputs, const SceneDesc& scene) {
    const std::vector<std::string> inputs = Inputs(scene);
    for (size_t i = 0; i < outputs.size(); ++i) {
        const OutputFile& out = outputs[i];
        CheckOne(out);
        for (const std::string& in : inputs)
            if (SameFile(out.path, in))
                throw InputError(
                    "", out.flag,
                    "'" + out.path + "' is an input of the render (" + in + ")");
        for (size_t j = 0; j < i; ++j)
            if (SameFile(out.path, outputs[j].path))
                throw InputError("", out.flag,
                                 "'" + out.path + "' is also " + outputs[j].flag);
    }
}

}  // namespace mlt::app
