#include "mlt/integrators/mlt/chain_groups.h"

#include <algorithm>

#include "mlt/scene/group_moments.h"

namespace mlt {

ChainGroups::ChainGroups(int width, int height, int chains)
    : groups_(std::clamp(chains, 1, kMaxGroups)),
      pixels_(size_t(width) * size_t(height)),
      sums_(3 * pixels_ * size_t(groups_), 0.0f),
      mutations_(size_t(groups_), 0) {}

void ChainGroups::Add(int chain, const SplatBuffer& splats, uint64_t mutations) {
    const size_t g = size_t(chain % groups_);
    splats.AddTo(sums_.data() + 3 * pixels_ * g);
    mutations_[g] += mutations;
}

std::vector<RGB> ChainGroups::Variance(const Image& chains, double b,
                                       double bVariance) const {
    int ran = 0;
    for (uint64_t m : mutations_) ran += m > 0;
    if (ran < 2 || !(b > 0)) return {};
    const double relVarB = bVariance / (b * b);
    std::vector<RGB> v(pixels_);
    for (size_t i = 0; i < pixels_; ++i) {
        GroupMoments m;
        for (size_t g = 0; g < size_t(groups_); ++g) {
            if (mutations_[g] == 0) continue;
            const float* s = sums_.data() + 3 * (pixels_ * g + i);
            const double scale = double(pixels_) * b / double(mutations_[g]);
            m.Add(scale * s[0], scale * s[1], scale * s[2], double(mutations_[g]));
        }
        const RGB& c = chains.pixels[i];
        v[i] = m.VarianceOfMean() + RGB(float(relVarB * c.r * c.r),
                                        float(relVarB * c.g * c.g),
                                        float(relVarB * c.b * c.b));
    }
    return v;
}

}  // namespace mlt
