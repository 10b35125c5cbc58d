#pragma once
/// The image mlt writes, from its parts: the chains' image from their groups (given b),
/// plus the directly seen emitters and the light of emitting media, each rendered
/// outside the chains; the variance layer adds the three parts' (docs/accuracy.md). One
/// function for the integrator and for mlt-merge, so that merged shards give the same
/// image bit for bit (docs/farm.md).

#include <utility>

#include "mlt/core/image.h"
#include "mlt/integrators/error_figure.h"
#include "mlt/integrators/mlt/chain_groups.h"

namespace mlt {

struct MltImageParts {
    const ChainGroups& groups;
    double b = 0, bVariance = 0;  ///< the bootstrap's normalization and its variance
    const Image& direct;
    const Image& emission;       ///< empty when no medium emits
    bool chainsHadWork = false;  ///< b > 0 and mutations asked for: else no chains image
};

/// The image with its variance layer and error figure (the halves test on the chain
/// replicas, given b).
std::pair<Image, ErrorFigure> ComposeMltImage(const MltImageParts& p);

}  // namespace mlt
