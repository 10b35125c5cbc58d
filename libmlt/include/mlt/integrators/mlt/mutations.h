#pragma once
/// The list of mutations. Adding one touches: its class (own header and file), this
/// list, MakeMutation in src/integrators/mlt/mutations.cpp, its weight in the render
/// settings (scene/scene_desc.h, the parser, the CLI), and its tests.

#include <memory>

#include "mlt/integrators/mlt/bidirectional_mutation.h"
#include "mlt/integrators/mlt/light_perturbation.h"
#include "mlt/integrators/mlt/propagation_perturbation.h"
#include "mlt/integrators/mlt/sensor_perturbation.h"

namespace mlt {

/// A new mutation of type `t`.
std::unique_ptr<Mutation> MakeMutation(MutationType t);

}  // namespace mlt
