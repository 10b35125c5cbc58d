#pragma once
/// The film: per-pixel sums of radiance samples (box filter over each pixel) with
/// their counts, plus a splat buffer for contributions that land at arbitrary raster
/// points (light tracing, Metropolis). Sums are in double: sums over many samples are
/// long. A Film is not thread-safe: tasks either own disjoint pixels or their own film.

#include <cstdint>
#include <vector>

#include "mlt/core/image.h"
#include "mlt/core/spectrum.h"
#include "mlt/core/vec.h"

namespace mlt {

class Film {
public:
    Film(int width, int height);

    int Width() const { return width_; }
    int Height() const { return height_; }
    /// Adds one radiance sample to pixel (x, y). `L` must be finite and non-negative.
    void AddSample(int x, int y, const RGB& L);
    /// Adds `v` to the splat buffer at raster point `p` (ignored outside the image).
    void AddSplat(Vec2 p, const RGB& v);
    /// Adds (r, g, b) to the splat sum of the pixel with index y * width + x.
    void AddSplatSum(size_t pixel, double r, double g, double b) {
        Sum& s = splat_[pixel];
        s.r += r;
        s.g += g;
        s.b += b;
    }
    /// Adds another film of the same size, sample sums, counts and splats.
    void Merge(const Film& other);
    uint64_t SampleCount(int x, int y) const { return count_[Index(x, y)]; }
    uint64_t TotalSamples() const;

    /// Pixel value: (sum of samples / their count) + splatScale * splats.
    Image Resolve(double splatScale = 0) const;

private:
    size_t Index(int x, int y) const { return size_t(y) * size_t(width_) + size_t(x); }
    struct Sum {
        double r = 0, g = 0, b = 0;
        void Add(const RGB& c) {
            r += c.r;
            g += c.g;
            b += c.b;
        }
    };
    int width_, height_;
    std::vector<Sum> sum_, splat_;
    std::vector<uint64_t> count_;
};

}  // namespace mlt
