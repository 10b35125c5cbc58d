#include "mlt/integrators/sample_groups.h"

#include <algorithm>

#include "mlt/core/bytes.h"
#include "mlt/core/error.h"
#include "mlt/scene/group_moments.h"

namespace mlt {

SampleGroups::SampleGroups(int width, int height, int spp, int cells)
    : width_(width),
      height_(height),
      groups_(std::clamp(spp, 1, kMaxGroups)),
      cells_(cells > 1 ? cells : 0),
      sums_(3 * size_t(width) * size_t(height) * size_t(groups_), 0.0),
      counts_(size_t(width) * size_t(height) * size_t(groups_), 0),
      probes_(cells_ ? 3 * size_t(width) * size_t(height) : 0, 0.0f),
      first_(cells_ ? size_t(width) * size_t(height) : 0),
      varied_(first_.size(), 0) {}

void SampleGroups::Confine(const PixelSubset& subset) {
    MLT_CHECK(TotalSamples() == 0 && cells_ == 0);
    subset_ = subset;
    const uint64_t pixels = uint64_t(width_) * uint64_t(height_);
    subsetShare_ = pixels ? double(subset.Count(pixels)) / double(pixels) : 1;
}

void SampleGroups::AddSplat(int group, Vec2 p, const RGB& v) {
    const int x = int(p.x), y = int(p.y);
    if (!(p.x >= 0 && p.y >= 0) || x >= width_ || y >= height_) return;
    if (splats_.empty()) splats_.assign(sums_.size(), 0.0);
    const size_t pixel = size_t(y) * size_t(width_) + size_t(x);
    double* s = &splats_[3 * (pixel * size_t(groups_) + size_t(group))];
    s[0] += v.r;
    s[1] += v.g;
    s[2] += v.b;
}

void SampleGroups::SetProbes(size_t pixel, double r, double g, double b) {
    probes_[3 * pixel] = float(r);
    probes_[3 * pixel + 1] = float(g);
    probes_[3 * pixel + 2] = float(b);
}

uint64_t SampleGroups::Samples(size_t pixel) const {
    uint64_t n = 0;
    for (int g = 0; g < groups_; ++g) n += counts_[pixel * size_t(groups_) + size_t(g)];
    return n;
}

std::vector<uint64_t> SampleGroups::Taken() const {
    std::vector<uint64_t> taken(size_t(groups_), 0);
    for (size_t k = 0; k < counts_.size(); ++k) taken[k % size_t(groups_)] += counts_[k];
    return taken;
}

uint64_t SampleGroups::TotalSamples() const {
    uint64_t n = 0;
    for (uint32_t c : counts_) n += c;
    return n;
}

Image SampleGroups::Resolve() const {
    const size_t pixels = size_t(width_) * size_t(height_);
    const uint64_t taken = TotalSamples();
    const double scale = taken ? double(pixels) / double(taken) : 0.0;
    Image img;
    img.width = width_;
    img.height = height_;
    img.pixels.resize(pixels);
    for (size_t i = 0; i < pixels; ++i) {
        if (!subset_.Contains(i)) continue;  // 0 outside the subset
        double sum[3] = {0, 0, 0}, splat[3] = {0, 0, 0};
        const size_t k0 = 3 * i * size_t(groups_);
        for (size_t k = 0; k < 3 * size_t(groups_); ++k) {
            sum[k % 3] += sums_[k0 + k];
            if (!splats_.empty()) splat[k % 3] += splats_[k0 + k];
        }
        const uint64_t n = Samples(i);
        for (int c = 0; c < 3; ++c)
            img.pixels[i][c] = float((n ? sum[c] / double(n) : 0.0) + scale * splat[c]);
    }
    return img;
}

RGB SampleGroups::ProbeVariance(size_t i) const {
    const float n = float(cells_);
    return RGB(probes_[3 * i] / n, probes_[3 * i + 1] / n, probes_[3 * i + 2] / n);
}

RGB SampleGroups::GroupVariance(size_t i, const std::vector<uint64_t>& taken,
                                GroupHalf half, bool asWhole) const {
    const double pixels = double(width_) * double(height_);
    // As a whole render: the samples' own means (m) and their splats (s) apart
    // (sample_groups.h).
    const bool apart = asWhole && subset_.Active() && !splats_.empty();
    GroupMoments m, s;
    uint64_t n = 0;
    for (int g = 0; g < groups_; ++g) {
        const size_t k = i * size_t(groups_) + size_t(g);
        const uint64_t ng = counts_[k];
        n += ng;
        if (ng == 0 || !InHalf(half, g)) continue;
        const double scale = pixels / double(taken[size_t(g)]);
        double x[3], y[3] = {0, 0, 0};
        for (size_t c = 0; c < 3; ++c) {
            x[c] = sums_[3 * k + c] / double(ng);
            if (!splats_.empty()) (apart ? y[c] : x[c]) += scale * splats_[3 * k + c];
        }
        m.Add(x[0], x[1], x[2], double(ng));
        if (apart) s.Add(y[0], y[1], y[2], double(ng));
    }
    if (!apart) return m.VarianceOfMean(double(n));
    const RGB vm = m.VarianceOfMean(double(n)), vs = s.VarianceOfMean(double(n));
    const float share = float(subsetShare_);
    return RGB(vm.r + share * vs.r, vm.g + share * vs.g, vm.b + share * vs.b);
}

std::vector<RGB> SampleGroups::Variance(GroupHalf half, bool asWhole) const {
    const size_t pixels = size_t(width_) * size_t(height_);
    if (half != GroupHalf::All && groups_ < kMaxGroups) return {};
    // All: two groups with samples in every pixel (one sample each, with samples taken
    // in order, in one process; a shard may hold a single group); a half: all 8.
    const int need = half == GroupHalf::All ? 2 : groups_;
    for (size_t i = 0; i < pixels; ++i) {
        if (!subset_.Contains(i)) continue;
        int with = 0;
        for (int g = 0; g < groups_; ++g)
            with += counts_[i * size_t(groups_) + size_t(g)] > 0 ? 1 : 0;
        if (with < need) return {};
    }
    const std::vector<uint64_t> taken = Taken();
    std::vector<RGB> v(pixels);
    for (size_t i = 0; i < pixels; ++i)
        v[i] = !subset_.Contains(i) ? RGB(0)
               : half == GroupHalf::All && cells_ && Samples(i) == uint64_t(cells_)
                   ? ProbeVariance(i)
                   : GroupVariance(i, taken, half, asWhole);
    return v;
}

bool SampleGroups::HasGroup(int g) const {
    for (size_t k = size_t(g); k < counts_.size(); k += size_t(groups_))
        if (counts_[k]) return true;
    return false;
}

void SampleGroups::TakeGroups(const SampleGroups& o) {
    MLT_CHECK(o.width_ == width_ && o.height_ == height_ && o.groups_ == groups_ &&
              o.cells_ == 0 && cells_ == 0);
    if (splats_.empty() && !o.splats_.empty()) splats_.assign(sums_.size(), 0.0);
    for (int g = 0; g < groups_; ++g) {
        if (!o.HasGroup(g)) continue;
        MLT_CHECK(!HasGroup(g));
        for (size_t k = size_t(g); k < counts_.size(); k += size_t(groups_)) {
            counts_[k] = o.counts_[k];
            for (size_t c = 0; c < 3; ++c) {
                sums_[3 * k + c] = o.sums_[3 * k + c];
                if (!o.splats_.empty()) splats_[3 * k + c] = o.splats_[3 * k + c];
            }
        }
    }
}

std::string SampleGroups::Save() const {
    ByteWriter w("MLTGRP1\n");
    for (int v : {width_, height_, groups_, cells_}) w.Put(int32_t(v));
    w.PutArray(sums_);
    w.PutArray(counts_);
    w.PutArray(splats_);
    w.PutArray(probes_);
    w.PutArray(first_);
    w.PutArray(varied_);
    return w.Take();
}

SampleGroups SampleGroups::Load(const std::string& bytes, const std::string& file) {
    ByteReader r(bytes, file, "MLTGRP1\n", "sample groups");
    SampleGroups s;
    s.width_ = r.Get<int32_t>();
    s.height_ = r.Get<int32_t>();
    s.groups_ = r.Get<int32_t>();
    s.cells_ = r.Get<int32_t>();
    if (s.width_ <= 0 || s.height_ <= 0 || s.groups_ < 1 || s.groups_ > kMaxGroups ||
        s.cells_ < 0 || double(s.width_) * s.height_ > 1e9)
        throw InputError(file, "", "sample groups with a bad size");
    const size_t pixels = size_t(s.width_) * size_t(s.height_);
    const size_t slots = pixels * size_t(s.groups_);
    s.sums_ = r.GetArray<double>(3 * slots);
    s.counts_ = r.GetArray<uint32_t>(slots);
    s.splats_ = r.GetArray<double>(3 * slots, true);
    s.probes_ = r.GetArray<float>(s.cells_ ? 3 * pixels : 0);
    s.first_ = r.GetArray<RGB>(s.cells_ ? pixels : 0);
    s.varied_ = r.GetArray<uint8_t>(s.cells_ ? pixels : 0);
    r.End();
    return s;
}

}  // namespace mlt
