#include "mlt/integrators/memory_estimate.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/integrators/mlt.h"

namespace mlt {
namespace {

constexpr uint64_t kMB = 1 << 20;
constexpr uint64_t kBase = 64 * kMB;  // libraries, scene, stacks
constexpr uint64_t kFilmBytes =
    56;  // a pixel's sample and splat sums (2 x 3 doubles) + a count
constexpr uint64_t kImageBytes = 12;          // float RGB
constexpr uint64_t kPoolBytes = 12;           // one bootstrap pool entry
constexpr uint64_t kRoundSplatBytes = 65536;  // 4096 splats of one round, 16 bytes each
// The variance estimate (docs/accuracy.md): the pixel loop's 8 groups of double RGB
// sums with a count (the image is resolved from them, sample_groups.h) and as many
// splat sums for bdpt, the direct image's probes, mlt's 8 chain groups (double RGB) and
// the variance layer of each image. The groups replace the films of the pixel loop and
// of mlt's chains.
constexpr uint64_t kPixelGroupBytes = 8 * 28, kPixelSplatBytes = 8 * 24;
constexpr uint64_t kGroupBytes = 8 * 24;
constexpr uint64_t kProbeBytes = 25;

/// Bytes a pixel of the variance estimate of `integrator`, less the film it replaces.
uint64_t VarianceBytes(const std::string& integrator) {
    if (integrator == "mlt")  // the pixel loop's groups and probes, the chain groups
        return kPixelGroupBytes - kFilmBytes + kProbeBytes + kGroupBytes - kFilmBytes +
               3 * kImageBytes;
    return kPixelGroupBytes - kFilmBytes + (integrator == "bdpt" ? kPixelSplatBytes : 0) +
           kImageBytes;
}

std::string Megabytes(uint64_t bytes) {
    char s[32];
    std::snprintf(s, sizeof s, "%.0f MB", double(bytes) / double(kMB));
    return s;
}

}  // namespace

MemoryEstimate EstimateRenderMemory(const SceneDesc& desc) {
    if (desc.render.integrator == "auto") {  // whichever it picks: the largest
        MemoryEstimate largest;
        for (const char* name : {"pt", "bdpt", "mlt"}) {
            SceneDesc d = desc;
            d.render.integrator = name;
            MemoryEstimate e = EstimateRenderMemory(d);
            if (e.bytes > largest.bytes) largest = e;
        }
        return largest;
    }
    const RenderDesc& r = desc.render;
    const uint64_t pixels = uint64_t(desc.film.width) * uint64_t(desc.film.height);
    MemoryEstimate e;
    std::ostringstream os;
    uint64_t largest = 0;
    auto add = [&](const std::string& what, uint64_t bytes, const std::string& field) {
        os << (e.bytes == 0 ? "" : ", ") << what << " " << Megabytes(bytes);
        e.bytes += bytes;
        if (bytes > largest) largest = bytes, e.largestField = field;
    };
    const std::string film = desc.film.loc.path, render = r.loc.path;
    add("film " + std::to_string(desc.film.width) + "x" +
            std::to_string(desc.film.height),
        pixels * (kFilmBytes + 3 * kImageBytes), film);
    add("variance estimate", pixels * VarianceBytes(r.integrator), film);
    if (r.integrator == "mlt") {
        add("direct and emission images", pixels * (kFilmBytes + kImageBytes), film);
        add("bootstrap pool", MltBootstrapSamples(r, pixels) * kPoolBytes,
            render + "/bootstrap_samples");
        const uint64_t threads = r.threads > 0
                                     ? uint64_t(r.threads)
                                     : std::max<long>(1, sysconf(_SC_NPROCESSORS_ONLN));
        add("chain splats",
            8 * threads * std::min<uint64_t>(kRoundSplatBytes, 24 * pixels),
            render + "/threads");
    }
    add("base", kBase, film);
    e.breakdown = os.str();
    return e;
}

uint64_t AvailableMemory() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    uint64_t kb = 0;
    while (in >> key >> kb) {
        if (key == "MemAvailable:") return kb * 1024;
        in.ignore(256, '\n');
    }
    return uint64_t(sysconf(_SC_PHYS_PAGES)) * uint64_t(sysconf(_SC_PAGE_SIZE));
}

void CheckRenderMemory(const SceneDesc& desc) {
    const MemoryEstimate e = EstimateRenderMemory(desc);
    const bool limited = desc.render.maxMemoryMB > 0;
    const uint64_t limit =
        limited ? uint64_t(desc.render.maxMemoryMB * double(kMB)) : AvailableMemory();
    if (e.bytes <= limit) return;
    const std::string where =
        limited ? desc.render.loc.path + "/max_memory" : e.largestField;
    throw InputError(desc.file, where,
                     "the render needs about " + Megabytes(e.bytes) + " (" + e.breakdown +
                         "), more than " + (limited ? "max_memory, " : "the ") +
                         Megabytes(limit) +
                         (limited ? "" : " this machine has available"));
}

}  // namespace mlt
