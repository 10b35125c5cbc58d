#pragma once
/// Image statistics and image-to-image error metrics, for tests and mlt-imgtool.
/// All sums are accumulated in double. Pure functions, thread-safe.

#include <cstddef>
#include <optional>
#include <ostream>
#include <vector>

#include "mlt/core/image.h"

namespace mlt {

/// Summary of one image. A pixel is finite when all three channels are finite; only
/// finite pixels enter mean, min and max (all zero when there is none).
struct ImageStats {
    RGB mean;                ///< per-channel mean over finite pixels
    RGB min, max;            ///< per-channel extremes over finite pixels
    size_t nanCount = 0;     ///< pixels with at least one NaN channel
    size_t infCount = 0;     ///< pixels with at least one infinite channel
    size_t finiteCount = 0;  ///< pixels with all channels finite
    size_t pixelCount = 0;   ///< width * height
};

/// Statistics of `img`.
ImageStats ComputeStats(const Image& img);

/// Differences between a test image `a` and a reference `b`, over all pixels and all
/// three channels. Non-finite values propagate (a NaN anywhere makes rmse NaN);
/// nonFiniteCount says how many pixels are to blame.
struct ImageDiff {
    double rmse = 0;            ///< sqrt(mean((a - b)^2))
    double relRmse = 0;         ///< rmse / mean(b) (docs/accuracy.md)
    double relMse = 0;          ///< mean((a - b)^2 / (b^2 + kRelMseEpsilon))
    double meanDiff = 0;        ///< mean(a) - mean(b), over all channel values
    double maxAbsDiff = 0;      ///< max |a - b| over finite values
    size_t nonFiniteCount = 0;  ///< pixels where a or b has a non-finite channel
    size_t pixelCount = 0;
};

/// The epsilon of the relative MSE: it keeps near-black reference pixels from
/// dominating (Rousselle, Knaus and Zwicker 2011, "Adaptive sampling and
/// reconstruction using greedy error minimization", sec. 4, uses 0.01 as well).
constexpr double kRelMseEpsilon = 1e-2;

/// Throws InputError("", "", "image sizes differ: ...") unless a and b have one size.
void RequireSameSize(const Image& a, const Image& b);

/// Compares `a` with the reference `b`.
/// Throws InputError("", "", ...) when the sizes differ.
ImageDiff CompareImages(const Image& a, const Image& b);

/// The error of an image estimated from its own variance plane (docs/accuracy.md):
/// what CompareImages would report against the exact image, for an unbiased render.
struct ErrorEstimate {
    double relRmse = 0;  ///< sqrt(mean(variance)) / mean(image)
    double relMse = 0;   ///< mean(variance / (image^2 + kRelMseEpsilon))
};
/// Empty when the image has no variance plane or no pixels; non-finite values
/// propagate.
std::optional<ErrorEstimate> EstimateError(const Image& img);
/// The same of `pixels` with their `variance` (of one size).
std::optional<ErrorEstimate> EstimateError(const std::vector<RGB>& pixels,
                                           const std::vector<RGB>& variance);

/// `channel` value of BlockMeans that selects Rec.709 luminance instead of R, G or B.
constexpr int kLuminanceChannel = -1;

/// Means of `block` x `block` tiles, tiles in row-major order starting at the top-left;
/// the tiles on the right and bottom edges may be smaller and average what they hold.
/// `channel` is 0, 1, 2 for R, G, B, or kLuminanceChannel. Non-finite values propagate.
/// Precondition: block > 0 and channel in {-1, 0, 1, 2} (MLT_CHECK).
std::vector<double> BlockMeans(const Image& img, int block, int channel);

std::ostream& operator<<(std::ostream& os, const ImageStats& s);
std::ostream& operator<<(std::ostream& os, const ImageDiff& d);

}  // namespace mlt
