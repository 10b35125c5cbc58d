#pragma once
/// Whether a test image differs from a reference beyond their noise, from the two
/// images' variance planes (mlt-imgtool check; docs/accuracy.md).
///
/// The images are cut into block x block tiles (smaller at the right and bottom
/// edges). For each tile and channel, z = (mean_A - mean_B) / sqrt(V_A + V_B), with V
/// the variance of the tile mean, sum of the pixels' variances over n^2 (pixels taken
/// as independent estimates). With m = tiles x 3 comparisons at Sidak's level
/// 1 - (1 - alpha)^(1/m) each, two unbiased renders of one scene are called different
/// with probability about alpha, provided the variance planes are right and the tile
/// means are near normal (tiles of 16 x 16 pixels hold 256 estimates each).

#include <vector>

#include "mlt/core/image.h"

namespace mlt {

struct ImageCheckOptions {
    int block = 16;       ///< tile size in pixels, > 0
    double alpha = 1e-3;  ///< false-alarm rate for the whole image, in (0, 1)
};

/// One tile and channel's comparison.
struct TileZ {
    int x0 = 0, y0 = 0;  ///< the tile's top-left pixel
    int channel = 0;     ///< 0, 1, 2 = R, G, B
    double meanA = 0, meanB = 0;
    double z = 0;  ///< infinite where the means differ and both variances are zero,
                   ///< or where a value is not finite
};

struct ImageCheck {
    bool agree = true;
    int comparisons = 0;         ///< tiles x 3
    double critical = 0;         ///< |z| above which a tile differs
    int failed = 0;              ///< comparisons with |z| > critical
    std::vector<TileZ> worst;    ///< the largest |z|, in decreasing order (at most 10)
    int tilesX = 0, tilesY = 0;  ///< tile grid
    std::vector<double> tileZ;   ///< per tile, the largest |z| of its channels
};

/// Compares `test` with `reference`. Throws InputError("", "", ...) when the sizes
/// differ or an image has no variance plane (the caller names the file).
/// Precondition: options in range (MLT_CHECK).
ImageCheck CheckImages(const Image& test, const Image& reference,
                       const ImageCheckOptions& options);

/// A heat map of the check, one pixel per image pixel: tiles within the noise in grey
/// (darker the smaller |z| / critical), tiles beyond it in red.
Image CheckHeatMap(const ImageCheck& check, int width, int height, int block);

}  // namespace mlt
