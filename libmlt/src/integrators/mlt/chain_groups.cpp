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

std::vector<RGB> ChainGroups::ReplicaVariance(double b, GroupHalf half) const {
    int ran = 0;
    uint64_t all = 0;
    for (int g = 0; g < groups_; ++g) {
        all += mutations_[size_t(g)];
        ran += mutations_[size_t(g)] > 0 && InHalf(half, g);
    }
    if (ran < 2 || !(b > 0) || (half != GroupHalf::All && groups_ < kMaxGroups))
        return {};
    std::vector<RGB> v(pixels_);
    for (size_t i = 0; i < pixels_; ++i) {
        GroupMoments m;
        for (size_t g = 0; g < size_t(groups_); ++g) {
            if (mutations_[g] == 0 || !InHalf(half, int(g))) continue;
            const float* s = sums_.data() + 3 * (pixels_ * g + i);
            const double scale = double(pixels_) * b / double(mutations_[g]);
            m.Add(scale * s[0], scale * s[1], scale * s[2], double(mutations_[g]));
        }
        v[i] = m.VarianceOfMean(double(all));
    }
    return v;
}

std::vector<RGB> ChainGroups::Variance(const Image& chains, double b,
                                       double bVariance) const {
    std::vector<RGB> v = ReplicaVariance(b, GroupHalf::All);
    if (v.empty()) return v;
    const double relVarB = bVariance / (b * b);
    for (size_t i = 0; i < pixels_; ++i) {
        const RGB& c = chains.pixels[i];
        v[i] += RGB(float(relVarB * c.r * c.r), float(relVarB * c.g * c.g),
                    float(relVarB * c.b * c.b));
    }
    return v;
}

}  // namespace mlt
