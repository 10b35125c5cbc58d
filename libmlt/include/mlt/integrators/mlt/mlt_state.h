#pragma once
/// mlt's state between two tasks of its chains, as bytes (core/bytes.h), for a
/// checkpoint that resumes the render bit for bit (docs/farm.md): each chain's path and
/// random stream, the bootstrap, the direct and emission images, the statistics. A
/// path's pointers (BSDF, light) are saved as indices into the scene's shapes and
/// lights and restored against the same scene (the checkpoint's render hash ensures it).

#include <string>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/integrators/integrator.h"
#include "mlt/integrators/mlt/bootstrap.h"
#include "mlt/integrators/mlt/chain.h"
#include "mlt/integrators/mlt/medium_emission.h"
#include "mlt/integrators/mlt/path_state.h"

namespace mlt {

/// A chain between tasks: not started (its first round draws it from the pool), dead
/// (no start path), or at `path` with `rng` after `done` mutations.
struct ChainState {
    bool started = false, dead = false;
    uint64_t done = 0;
    MltPath path;
    Rng rng;
};

std::string SaveChainStates(const std::vector<ChainState>& chains, const Scene& scene);
/// InputError naming `file` when malformed or not of `scene`.
std::vector<ChainState> LoadChainStates(const std::string& bytes, const Scene& scene,
                                        const std::string& file);

std::string SaveBootstrap(const Bootstrap& bs);
Bootstrap LoadBootstrap(const std::string& bytes, const std::string& file);

std::string SaveEmission(const MediumEmission& e);
MediumEmission LoadEmission(const std::string& bytes, const std::string& file);

/// The direct image's result: its image (pixels, variance) and statistics.
std::string SaveDirect(const RenderResult& r);
RenderResult LoadDirect(const std::string& bytes, const std::string& file);

std::string SaveChainStats(const ChainStats& s);
ChainStats LoadChainStats(const std::string& bytes, const std::string& file);

}  // namespace mlt
