#pragma once
/// The renderer's version (the project's, from CMake). It is part of every render's
/// identity: the scene hashes, the shard files and checkpoints, the frames a batch
/// skips. Bump it when a default changes the images. Only src/core/version.cpp sees the
/// string's definition, so a bump rebuilds one file.

namespace mlt {

const char* Version();

}  // namespace mlt
