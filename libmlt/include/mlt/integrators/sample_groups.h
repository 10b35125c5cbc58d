#pragma once
/// The variance layer of the pixel loop (pixel_loop.h; docs/accuracy.md). Sample s of
/// every pixel belongs to group s mod G, G = min(8, spp), and each group keeps its own
/// film: its pixels' sample sums and the splats of its samples. A pixel's estimate is
/// the mean of its n samples plus the splats of all samples scaled by pixels / (samples
/// taken); group g's estimate of it is the mean of its n_g samples of group g plus the
/// group's splats scaled by pixels / (the group's samples taken). The groups' estimates
/// are independent (every sample has its own random stream) and unbiased, with
/// variances inversely proportional to n_g, and the image is their n_g-weighted mean
/// (exactly, for whole passes), so GroupMoments gives its variance. Per-sample sums of
/// squares would miss the splats, which spread one sample over the whole image.
///
/// Groups of equal size (rather than, say, one per pass) matter for heavy tails: one
/// bright sample in a pixel is then judged the same whichever group it falls in.
///
/// Stratified samples (one in each of n cells of the pixel) are not independent groups:
/// their group means differ by where the groups' cells lie, and the groups' spread is
/// about the variance of unstratified samples. Where the value depends on the raster
/// point alone (the emitters seen directly) that is, at an emitter's edge, many times
/// the stratified estimate's (1/n^2) sum_k sigma_k^2 (4 to 10 times on cornell at 16 to
/// 64 samples). There (the loop's `probeCells`) a complete pixel (n = spp cells, one
/// sample each) takes its variance from probes: pairs of extra samples (not in the
/// image), both of a pair in one cell k chosen uniformly, for which
/// E[(a - b)^2 / 2] = E_k[sigma_k^2], so that (1/n) * the pairs' mean is unbiased.
/// Pixels whose samples are all equal are not probed (variance 0: what no sample saw,
/// no estimate sees); pixels cut short by a stop keep the groups' estimate.
///
/// Memory: 12 bytes a pixel per group for the sample sums, and as much again for the
/// splat sums once there is a splat (floats: a group holds a few hundred values); 12
/// more for the probes, 13 for each pixel's first sample and whether another differed.
/// Thread safety: AddSample from the task that owns the pixel; AddSplat from one thread.

#include <cstdint>
#include <vector>

#include "mlt/core/spectrum.h"
#include "mlt/core/vec.h"
#include "mlt/integrators/error_figure.h"
#include "mlt/scene/film.h"

namespace mlt {

class SampleGroups {
public:
    static constexpr int kMaxGroups = 8;
    /// `cells`: the cells of stratified samples to probe (spp == cells), else 0.
    SampleGroups(int width, int height, int spp, int cells);
    int Groups() const { return groups_; }
    int GroupOf(int sample) const { return sample % groups_; }
    /// Sample `sample` of pixel `pixel` (y * width + x).
    void AddSample(size_t pixel, int sample, const RGB& L) {
        float* s = &sums_[3 * (pixel * size_t(groups_) + size_t(GroupOf(sample)))];
        s[0] += L.r;
        s[1] += L.g;
        s[2] += L.b;
        if (cells_ == 0) return;
        if (sample == 0) first_[pixel] = L;
        varied_[pixel] |= uint8_t(!(L == first_[pixel]));
    }
    /// Whether pixel `pixel`'s samples so far differ (only with cells to probe).
    bool Varied(size_t pixel) const { return varied_[pixel] != 0; }
    /// A splat of a sample of group `group`, as Film::AddSplat.
    void AddSplat(int group, Vec2 p, const RGB& v);
    /// The mean of (a - b)^2 / 2 over the probes of pixel `pixel`.
    void SetProbes(size_t pixel, double r, double g, double b);
    /// The variance of every pixel of `film`'s image (whose sample counts say how many
    /// samples, 0 .. n - 1, each pixel took); empty when a pixel has fewer than two.
    /// A `half` of the groups (error_figure.h) gives its own estimate of the same, from
    /// the groups alone (no probes); empty unless there are 8 groups with samples.
    std::vector<RGB> Variance(const Film& film, GroupHalf half = GroupHalf::All) const;

private:
    /// The samples of group g among samples 0 .. n - 1.
    uint64_t InGroup(uint64_t n, int g) const {
        return n / uint64_t(groups_) + (uint64_t(g) < n % uint64_t(groups_) ? 1 : 0);
    }
    /// The variance of a complete stratified pixel from its probes, or of any pixel
    /// with n samples from its groups (pixel i of the image, `taken`: per group).
    RGB ProbeVariance(size_t i) const;
    RGB GroupVariance(size_t i, uint64_t n, const std::vector<uint64_t>& taken,
                      GroupHalf half) const;

    int width_, height_, groups_, cells_;
    std::vector<float> sums_;      ///< pixel-major: per pixel, per group, r g b
    std::vector<float> splats_;    ///< the same layout, allocated at the first splat
    std::vector<float> probes_;    ///< r g b per pixel, with cells_ > 1
    std::vector<RGB> first_;       ///< sample 0 of each pixel, with cells_ > 1
    std::vector<uint8_t> varied_;  ///< 1 when a sample differs from it
};

}  // namespace mlt
