#pragma once
/// Image and 16 x 16 block means over independent runs (different seeds), with their
/// standard errors: what the agreement tests compare between two integrators.

#include <vector>

#include "mlt/core/image.h"
#include "support/render.h"

namespace mlt::test {

constexpr int kBlock = 16;

/// Per-block mean luminance (blocks of kBlock x kBlock pixels, the last ones smaller).
std::vector<double> BlockMeans(const Image& img);

/// Means and standard errors over runs, of the image and of every block.
struct RunStats {
    PixelMean image;
    std::vector<PixelMean> blocks;
};
RunStats Runs(const std::vector<Image>& images);

}  // namespace mlt::test
