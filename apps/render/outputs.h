#pragma once
/// The output files of a render, checked before any work: each is a new path or an
/// existing regular file (never a device, a FIFO or a folder, which an atomic rename
/// would replace), in a writable folder, distinct from every input the scene reads
/// (the scene file, its .vdb and .obj files) and from the other outputs.

#include <string>
#include <vector>

#include "mlt/scene/scene_desc.h"

namespace mlt::app {

struct OutputFile {
    std::string path;
    std::string flag;  ///< names it in errors: "--output", "--png"
};

/// Throws InputError naming the flag on the first output that breaks a rule.
void CheckOutputs(const std::vector<OutputFile>& outputs, const SceneDesc& scene);

}  // namespace mlt::app
