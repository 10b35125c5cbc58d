#include "mlt/integrators/mlt/mutations.h"

#include "mlt/core/error.h"

namespace mlt {

std::unique_ptr<Mutation> MakeMutation(MutationType t) {
    switch (t) {
        case MutationType::Bidirectional: return std::make_unique<BidirectionalMutation>();
        default: break;
    }
    throw std::logic_error(std::string("mutation not implemented yet: ") + ToString(t));
}

}  // namespace mlt
