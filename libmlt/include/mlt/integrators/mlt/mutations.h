#pragma once
/// The list of mutations. Adding one touches: its class (own header and file), its row
/// in scene/mutation_kinds.h (name, weight key, default weight: the parser, the
/// command line and the statistics read it), this list, its factory line in
/// src/integrators/mlt/mutations.cpp, and its tests.

#include <memory>

#include "mlt/integrators/mlt/bidirectional_mutation.h"
#include "mlt/integrators/mlt/light_perturbation.h"
#include "mlt/integrators/mlt/propagation_perturbation.h"
#include "mlt/integrators/mlt/sensor_perturbation.h"

namespace mlt {

/// A new mutation of type `t`.
std::unique_ptr<Mutation> MakeMutation(MutationType t);

}  // namespace mlt
