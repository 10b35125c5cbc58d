#pragma once
/// A float RGB image in scanline order, row 0 at the top. Plain data: the film
/// accumulates into doubles and resolves to this; io/ reads and writes it.

#include <map>
#include <string>
#include <vector>

#include "mlt/core/spectrum.h"

namespace mlt {

struct Image {
    int width = 0, height = 0;
    std::vector<RGB> pixels;  // width * height, row-major
    /// The estimated variance of each pixel's value (of the estimate, not of one
    /// sample), as pixels; empty when the image carries none. EXR layer "variance".
    std::vector<RGB> variance;
    /// Free-form string attributes stored in the EXR header (integrator, spp, ...).
    std::map<std::string, std::string> metadata;

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(size_t(w) * size_t(h)) {}
    RGB& at(int x, int y) { return pixels[size_t(y) * width + x]; }
    const RGB& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
    bool HasVariance() const { return !variance.empty(); }
};

}  // namespace mlt
