#include "mlt/integrators/mlt/chain_groups.h"

#include <algorithm>

#include "mlt/core/bytes.h"
#include "mlt/core/error.h"
#include "mlt/scene/group_moments.h"

namespace mlt {

ChainGroups::ChainGroups(int width, int height, int chains)
    : width_(width),
      height_(height),
      groups_(std::clamp(chains, 1, kMaxGroups)),
      pixels_(size_t(width) * size_t(height)),
      sums_(3 * pixels_ * size_t(groups_), 0.0),
      mutations_(size_t(groups_), 0) {}

void ChainGroups::Add(int chain, const SplatBuffer& splats, uint64_t mutations) {
    const size_t g = size_t(GroupOf(chain));
    splats.AddTo(sums_.data() + 3 * pixels_ * g);
    mutations_[g] += mutations;
}

uint64_t ChainGroups::Mutations() const {
    uint64_t m = 0;
    for (uint64_t v : mutations_) m += v;
    return m;
}

Image ChainGroups::Resolve(double b) const {
    Image img(width_, height_);
    const uint64_t m = Mutations();
    const double scale = m ? double(pixels_) * b / double(m) : 0.0;
    for (size_t i = 0; i < pixels_; ++i) {
        double sum[3] = {0, 0, 0};
        for (size_t g = 0; g < size_t(groups_); ++g)
            for (size_t c = 0; c < 3; ++c) sum[c] += sums_[3 * (pixels_ * g + i) + c];
        img.pixels[i] =
            RGB(float(sum[0] * scale), float(sum[1] * scale), float(sum[2] * scale));
    }
    return img;
}

void ChainGroups::TakeGroups(const ChainGroups& o) {
    MLT_CHECK(o.width_ == width_ && o.height_ == height_ && o.groups_ == groups_);
    for (size_t g = 0; g < size_t(groups_); ++g) {
        if (o.mutations_[g] == 0) continue;
        MLT_CHECK(mutations_[g] == 0);
        mutations_[g] = o.mutations_[g];
        std::copy_n(o.sums_.begin() + std::ptrdiff_t(3 * pixels_ * g), 3 * pixels_,
                    sums_.begin() + std::ptrdiff_t(3 * pixels_ * g));
    }
}

std::string ChainGroups::Save() const {
    ByteWriter w("MLTCHG1\n");
    w.Put(int32_t(width_));
    w.Put(int32_t(height_));
    w.Put(int32_t(groups_));
    w.PutArray(sums_);
    w.PutArray(mutations_);
    return w.Take();
}

ChainGroups ChainGroups::Load(const std::string& bytes, const std::string& file) {
    ByteReader r(bytes, file, "MLTCHG1\n", "chain groups");
    ChainGroups c;
    c.width_ = r.Get<int32_t>();
    c.height_ = r.Get<int32_t>();
    c.groups_ = r.Get<int32_t>();
    if (c.width_ <= 0 || c.height_ <= 0 || c.groups_ < 1 || c.groups_ > kMaxGroups ||
        double(c.width_) * c.height_ > 1e9)
        throw InputError(file, "", "chain groups with a bad size");
    c.pixels_ = size_t(c.width_) * size_t(c.height_);
    c.sums_ = r.GetArray<double>(3 * c.pixels_ * size_t(c.groups_));
    c.mutations_ = r.GetArray<uint64_t>(size_t(c.groups_));
    r.End();
    return c;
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
            const double* s = sums_.data() + 3 * (pixels_ * g + i);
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
