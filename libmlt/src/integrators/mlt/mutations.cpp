#include "mlt/integrators/mlt/mutations.h"

#include <array>

#include "mlt/core/error.h"

namespace mlt {
namespace {

template <typename M>
std::unique_ptr<Mutation> Make() {
    return std::make_unique<M>();
}

/// The factory of each row of kMutationKinds (scene/mutation_kinds.h), in its order.
constexpr std::array<std::unique_ptr<Mutation> (*)(), kMutationTypes> kFactories{{
    &Make<BidirectionalMutation>,
    &Make<SensorPerturbation>,
    &Make<LightPerturbation>,
    &Make<PropagationPerturbation>,
}};

}  // namespace

std::unique_ptr<Mutation> MakeMutation(MutationType t) {
    MLT_CHECK(int(t) >= 0 && int(t) < kMutationTypes);
    std::unique_ptr<Mutation> m = kFactories[size_t(t)]();
    MLT_CHECK(m->Type() == t);
    return m;
}

}  // namespace mlt
