#pragma once
/// Image and 16 x 16 block means over independent runs (different seeds), and the one
/// comparison the agreement tests make between two estimators of the same image:
/// Welch's t of the image mean and of every block mean, judged at the case's Sidak
/// level (support/stat_rule.h).

#include <functional>
#include <string>
#include <vector>

#include "mlt/core/image.h"
#include "support/stat_rule.h"

namespace mlt::test {

constexpr int kBlock = 16;

/// Per-block mean luminance (blocks of kBlock x kBlock pixels, the last ones smaller).
std::vector<double> BlockMeans(const Image& img);
/// Number of blocks of a width x height image.
int BlockCount(int width, int height);

/// The share of the image's luminance in the pixels (x, y) where `inRegion` holds.
double LuminanceShare(const Image& img,
                      const std::function<bool(int x, int y)>& inRegion);
/// Mean luminance of the centre of the image (the middle half in x and in y) over the
/// image mean: blocks see the level of each part of the image, this its radial profile,
/// which stays the same in 2 x 2 blocks when an error is symmetric about the view axis
/// (a wrong camera Jacobian makes the image's centre too bright or too dark).
double CentreShare(const Image& img);

/// Per-run image means, block means and centre shares of independent renders.
struct RunSamples {
    std::vector<double> image;                ///< one value per run
    std::vector<std::vector<double>> blocks;  ///< [block][run]
    std::vector<double> centre;               ///< CentreShare, one per run
    void Add(const Image& img);
    SampleMean Image() const { return MeanOf(image); }
    SampleMean Block(size_t b) const { return MeanOf(blocks[b]); }
};
/// The comparisons ExpectAgreement makes for a width x height image: every block and
/// the centre share, and the image mean when `image`.
int AgreementComparisons(int width, int height, bool image = true);
RunSamples Samples(const std::vector<Image>& images);

/// Compares `test` against `ref` in `family`: the image mean (when `image`), every
/// block and the centre share, each an EXPECT naming `label`; prints the image difference
/// and the worst block. Returns the worst block's statistic.
TStat ExpectAgreement(const RunSamples& test, const RunSamples& ref, Family& family,
                      const std::string& label, bool image = true);

}  // namespace mlt::test
