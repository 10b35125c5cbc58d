#include "mlt/integrators/mlt/compose.h"

#include <cmath>
#include <vector>

namespace mlt {
namespace {

/// The variance layer of the image: the chains' (`chains`: given b, plus b's own), the
/// direct image's and the emission image's (when rendered); independent estimates,
/// so their variances add. Empty when one of them has none.
std::vector<RGB> AddVariances(std::vector<RGB> chains, const Image& direct,
                              const Image& emission) {
    const bool emits = !emission.pixels.empty();
    if (chains.empty() || !direct.HasVariance() || (emits && !emission.HasVariance()))
        return {};
    for (size_t i = 0; i < chains.size(); ++i) {
        chains[i] += direct.variance[i];
        if (emits) chains[i] += emission.variance[i];
    }
    return chains;
}

}  // namespace

std::pair<Image, ErrorFigure> ComposeMltImage(const MltImageParts& p) {
    Image image = p.groups.Resolve(p.b);
    std::vector<RGB> variance = p.chainsHadWork
                                    ? p.groups.Variance(image, p.b, p.bVariance)
                                    : std::vector<RGB>(image.pixels.size());
    std::vector<RGB> halfA, halfB;
    if (p.chainsHadWork) {
        halfA = p.groups.ReplicaVariance(p.b, GroupHalf::Even);
        halfB = p.groups.ReplicaVariance(p.b, GroupHalf::Odd);
    }
    for (size_t i = 0; i < image.pixels.size(); ++i)
        image.pixels[i] += p.direct.pixels[i];
    for (size_t i = 0; i < p.emission.pixels.size(); ++i)
        image.pixels[i] += p.emission.pixels[i];
    image.variance = AddVariances(std::move(variance), p.direct, p.emission);
    ErrorFigure f = AssessError(image.pixels, image.variance, halfA, halfB);
    // Without chains there is nothing random left to disagree on but the direct image.
    if (!p.chainsHadWork) f.reliable = f.valid && std::isfinite(f.relRmse);
    return {std::move(image), f};
}

}  // namespace mlt
