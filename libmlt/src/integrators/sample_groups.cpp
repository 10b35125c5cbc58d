#include "mlt/integrators/sample_groups.h"

#include <algorithm>

#include "mlt/scene/group_moments.h"

namespace mlt {

SampleGroups::SampleGroups(int width, int height, int spp, int cells)
    : width_(width),
      height_(height),
      groups_(std::clamp(spp, 1, kMaxGroups)),
      cells_(cells > 1 ? cells : 0),
      sums_(3 * size_t(width) * size_t(height) * size_t(groups_), 0.0f),
      probes_(cells_ ? 3 * size_t(width) * size_t(height) : 0, 0.0f),
      first_(cells_ ? size_t(width) * size_t(height) : 0),
      varied_(first_.size(), 0) {}

void SampleGroups::AddSplat(int group, Vec2 p, const RGB& v) {
    const int x = int(p.x), y = int(p.y);
    if (!(p.x >= 0 && p.y >= 0) || x >= width_ || y >= height_) return;
    if (splats_.empty()) splats_.assign(sums_.size(), 0.0f);
    const size_t pixel = size_t(y) * size_t(width_) + size_t(x);
    float* s = &splats_[3 * (pixel * size_t(groups_) + size_t(group))];
    s[0] += v.r;
    s[1] += v.g;
    s[2] += v.b;
}

void SampleGroups::SetProbes(size_t pixel, double r, double g, double b) {
    probes_[3 * pixel] = float(r);
    probes_[3 * pixel + 1] = float(g);
    probes_[3 * pixel + 2] = float(b);
}

RGB SampleGroups::ProbeVariance(size_t i) const {
    const float n = float(cells_);
    return RGB(probes_[3 * i] / n, probes_[3 * i + 1] / n, probes_[3 * i + 2] / n);
}

RGB SampleGroups::GroupVariance(size_t i, uint64_t n, const std::vector<uint64_t>& taken,
                                GroupHalf half) const {
    const double pixels = double(width_) * double(height_);
    GroupMoments m;
    for (int g = 0; g < groups_; ++g) {
        const uint64_t ng = InGroup(n, g);
        if (ng == 0 || !InHalf(half, g)) continue;
        const size_t k = 3 * (i * size_t(groups_) + size_t(g));
        const double scale = pixels / double(taken[size_t(g)]);
        double x[3];
        for (int c = 0; c < 3; ++c)
            x[c] = sums_[k + size_t(c)] / double(ng) +
                   (splats_.empty() ? 0.0 : scale * splats_[k + size_t(c)]);
        m.Add(x[0], x[1], x[2], double(ng));
    }
    return m.VarianceOfMean(double(n));
}

std::vector<RGB> SampleGroups::Variance(const Film& film, GroupHalf half) const {
    const size_t pixels = size_t(width_) * size_t(height_);
    const uint64_t minSamples = half == GroupHalf::All ? 2 : uint64_t(kMaxGroups);
    if (half != GroupHalf::All && groups_ < kMaxGroups) return {};
    std::vector<uint64_t> counts(pixels), taken(size_t(groups_), 0);
    for (size_t i = 0; i < pixels; ++i) {
        counts[i] = film.SampleCount(int(i % size_t(width_)), int(i / size_t(width_)));
        if (counts[i] < minSamples) return {};
        for (int g = 0; g < groups_; ++g) taken[size_t(g)] += InGroup(counts[i], g);
    }
    std::vector<RGB> v(pixels);
    for (size_t i = 0; i < pixels; ++i)
        v[i] = half == GroupHalf::All && cells_ && counts[i] == uint64_t(cells_)
                   ? ProbeVariance(i)
                   : GroupVariance(i, counts[i], taken, half);
    return v;
}

}  // namespace mlt
