#pragma once
/// One Markov chain's splats, kept until the integrator adds them to the image in chain
/// order (which makes the image independent of the thread count). A chain of n
/// mutations makes at most 2n splats, usually far fewer than the image has pixels, so
/// the buffer is a list while that is smaller and turns into a dense image of double
/// sums when the list would outgrow it: memory min(16 * splats, 24 * pixels) bytes.

#include <cstdint>
#include <vector>

#include "mlt/core/spectrum.h"
#include "mlt/core/vec.h"

namespace mlt {

class SplatBuffer {
public:
    SplatBuffer(int width, int height);
    /// Adds `v` at raster point `p` (ignored outside the image).
    void Add(Vec2 p, const RGB& v);
    /// Adds every splat to `rgb`, r, g, b per pixel of the image (a chain group's sums):
    /// the list in the order of the splats, or the dense sums pixel by pixel.
    void AddTo(double* rgb) const;
    size_t Bytes() const;
    bool Dense() const { return !dense_.empty(); }

private:
    struct Entry {
        uint32_t pixel;
        float r, g, b;
    };
    void MakeDense();

    int width_, height_;
    std::vector<Entry> list_;
    std::vector<double> dense_;  ///< r, g, b per pixel once dense
};

}  // namespace mlt
