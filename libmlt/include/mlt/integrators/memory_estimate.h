#pragma once
/// The memory a render will need, estimated from its description before anything is
/// allocated, so that a film of 32768^2 pixels or 2^31 bootstrap samples is refused with
/// a message instead of ending in an out-of-memory kill halfway.
///
/// Counted: the film (56 bytes a pixel: double sums, splats, sample counts), the
/// resolved image and its copies for the EXR and PNG writers (~28 bytes a pixel), the
/// variance estimate (108 bytes a pixel for pt, 204 for bdpt, 253 for mlt), and for
/// mlt the direct and emission images, the bootstrap pool (12 bytes a sample) and the
/// chains' splat window; not counted: the scene itself (its files are bounded by their
/// size), which the 64 MB base allowance covers for ordinary scenes.

#include <cstdint>
#include <string>

#include "mlt/scene/scene_desc.h"

namespace mlt {

struct MemoryEstimate {
    uint64_t bytes = 0;
    std::string breakdown;     ///< e.g. "film 1024x768: 84 MB, bootstrap pool: 1 MB"
    std::string largestField;  ///< JSON pointer of the setting behind the largest part
};
MemoryEstimate EstimateRenderMemory(const SceneDesc& desc);

/// MemAvailable of /proc/meminfo (physical memory where that is missing), in bytes.
uint64_t AvailableMemory();

/// Throws InputError at /render/max_memory (with no limit set: at the setting behind the
/// largest part) when the estimate exceeds render.max_memory, or, with no limit set, the
/// available memory.
void CheckRenderMemory(const SceneDesc& desc);

}  // namespace mlt
