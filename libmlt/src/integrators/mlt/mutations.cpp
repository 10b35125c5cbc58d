#include "mlt/integrators/mlt/mutations.h"

#include "mlt/core/error.h"

namespace mlt {

std::unique_ptr<Mutation> MakeMutation(MutationType t) {
    switch (t) {
        case MutationType::Bidirectional: return std::make_unique<BidirectionalMutation>();
        case MutationType::Sensor: return std::make_unique<SensorPerturbation>();
        case MutationType::Light: return std::make_unique<LightPerturbation>();
        case MutationType::Propagation: return std::make_unique<PropagationPerturbation>();
    }
    throw std::logic_error("unknown mutation type");
}

}  // namespace mlt
