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
/// The groups are also the whole image: its pixels are formed from the groups' sums in
/// group order (Resolve), so that shards of a render (pixel_loop.h: a shard renders the
/// groups g with g mod N = I) merged group by group give the same image, bit for bit,
/// as one process (docs/farm.md). Sums are in double: long renders add many samples.
///
/// Confined to a subset of the pixels (integrator.h: `auto`'s pilots), the image is 0
/// and the variance 0 outside it. A whole render at the same samples a pixel would
/// spread (pixels / subset's pixels) times as many splats: its variance (Variance's
/// `asWhole`) counts the splats' groups' variance at the subset's share of it, the
/// samples' own at all of it (their covariance, from the few splats a sample puts in
/// its own pixel, is left out).
///
/// Memory: 24 bytes a pixel per group for the sample sums and 4 for their count, and 24
/// again for the splat sums once there is a splat; 12 more for the probes, 13 for each
/// pixel's first sample and whether another differed.
/// Thread safety: AddSample from the task that owns the pixel; AddSplat from one thread.

#include <cstdint>
#include <string>
#include <vector>

#include "mlt/core/image.h"
#include "mlt/core/spectrum.h"
#include "mlt/core/vec.h"
#include "mlt/integrators/error_figure.h"
#include "mlt/integrators/integrator.h"

namespace mlt {

class SampleGroups {
public:
    static constexpr int kMaxGroups = 8;
    /// `cells`: the cells of stratified samples to probe (spp == cells), else 0.
    SampleGroups(int width, int height, int spp, int cells);
    int Width() const { return width_; }
    int Height() const { return height_; }
    int Groups() const { return groups_; }
    int GroupOf(int sample) const { return sample % groups_; }
    /// Confines the image and its variance to `subset` (before any sample; not saved).
    void Confine(const PixelSubset& subset);
    const PixelSubset& Subset() const { return subset_; }
    /// Sample `sample` of pixel `pixel` (y * width + x).
    void AddSample(size_t pixel, int sample, const RGB& L) {
        const size_t k = pixel * size_t(groups_) + size_t(GroupOf(sample));
        double* s = &sums_[3 * k];
        s[0] += L.r;
        s[1] += L.g;
        s[2] += L.b;
        ++counts_[k];
        if (cells_ == 0) return;
        if (sample == 0) first_[pixel] = L;
        varied_[pixel] |= uint8_t(!(L == first_[pixel]));
    }
    /// Whether pixel `pixel`'s samples so far differ (only with cells to probe).
    bool Varied(size_t pixel) const { return varied_[pixel] != 0; }
    /// A splat of a sample of group `group`: v added to the pixel holding p (none when
    /// p is outside the image).
    void AddSplat(int group, Vec2 p, const RGB& v);
    /// The mean of (a - b)^2 / 2 over the probes of pixel `pixel`.
    void SetProbes(size_t pixel, double r, double g, double b);
    /// The samples of pixel `pixel` over all groups, and of the whole image.
    uint64_t Samples(size_t pixel) const;
    uint64_t TotalSamples() const;
    /// The image: per pixel the mean of its samples plus the splats scaled by
    /// pixels / (samples taken), the groups' sums added in group order.
    Image Resolve() const;
    /// The variance of every pixel of the image; empty when a pixel has fewer than two
    /// samples. A `half` of the groups (error_figure.h) gives its own estimate of the
    /// same, from the groups alone (no probes); empty unless all 8 groups have samples
    /// in every pixel.
    /// `asWhole`, confined to a subset: the variance of a whole render instead (the
    /// splats' at the subset's share; Confine).
    std::vector<RGB> Variance(GroupHalf half = GroupHalf::All,
                              bool asWhole = false) const;

    /// Shards (docs/farm.md): whether group g has any sample, and the groups of `other`
    /// (same size and groups, none of them in this) added to this one.
    bool HasGroup(int g) const;
    void TakeGroups(const SampleGroups& other);
    /// The state as bytes (little-endian, versioned) and back; Load throws
    /// InputError(`file`, ...) on a malformed or truncated buffer.
    std::string Save() const;
    static SampleGroups Load(const std::string& bytes, const std::string& file);

private:
    SampleGroups() = default;
    /// The variance of a complete stratified pixel from its probes, or of pixel i from
    /// its groups (`taken`: samples per group).
    RGB ProbeVariance(size_t i) const;
    RGB GroupVariance(size_t i, const std::vector<uint64_t>& taken, GroupHalf half,
                      bool asWhole) const;
    /// Samples per group over the image.
    std::vector<uint64_t> Taken() const;

    int width_ = 0, height_ = 0, groups_ = 0, cells_ = 0;
    PixelSubset subset_;
    double subsetShare_ = 1;        ///< the subset's share of the pixels
    std::vector<double> sums_;      ///< pixel-major: per pixel, per group, r g b
    std::vector<uint32_t> counts_;  ///< per pixel, per group
    std::vector<double> splats_;    ///< as sums_, allocated at the first splat
    std::vector<float> probes_;     ///< r g b per pixel, with cells_ > 1
    std::vector<RGB> first_;        ///< sample 0 of each pixel, with cells_ > 1
    std::vector<uint8_t> varied_;   ///< 1 when a sample differs from it
};

}  // namespace mlt
