// SplatBuffer: the list and the dense form add the same sums to a chain group's double
// sums as adding each splat to its pixel in order does, and splats off the image are
// dropped.
#include "mlt/integrators/mlt/splat_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mlt/core/rng.h"

namespace mlt {
namespace {

/// The reference: v added to the double sums of the pixel holding p, if any.
void AddSplat(std::vector<double>& sums, int w, int h, Vec2 p, const RGB& v) {
    const int x = int(p.x), y = int(p.y);
    if (!(p.x >= 0 && p.y >= 0) || x >= w || y >= h) return;
    for (int c = 0; c < 3; ++c)
        sums[3 * (size_t(y) * size_t(w) + size_t(x)) + size_t(c)] += v[c];
}

TEST(SplatBuffer, ListAndDenseAddTheSameSumsAsOneSplatAtATime) {
    const int w = 7, h = 5;
    Rng rng(3);
    SplatBuffer shortList(w, h), longList(w, h);
    std::vector<double> direct(3 * w * h, 0.0), fromShort(3 * w * h, 0.0);
    for (int i = 0; i < 200; ++i) {
        Vec2 p(rng.Uniform() * (w + 2) - 1, rng.Uniform() * (h + 2) - 1);
        RGB v(rng.Uniform(), rng.Uniform(), 2 * rng.Uniform());
        longList.Add(p, v);
        if (i < 10) shortList.Add(p, v);
        if (i < 10) AddSplat(fromShort, w, h, p, v);  // the short buffer's reference
        AddSplat(direct, w, h, p, v);
    }
    EXPECT_FALSE(shortList.Dense());
    EXPECT_TRUE(longList.Dense());  // 200 * 16 bytes > 35 pixels * 24 bytes
    EXPECT_LE(longList.Bytes(), 3 * sizeof(double) * w * h);
    std::vector<double> groupShort(3 * w * h, 0.0), groupLong(3 * w * h, 0.0);
    shortList.AddTo(groupShort.data());
    longList.AddTo(groupLong.data());
    for (size_t i = 0; i < direct.size(); ++i) {
        EXPECT_NEAR(groupLong[i], direct[i], 1e-5);
        // A list adds in splat order: the same double sums.
        EXPECT_EQ(groupShort[i], fromShort[i]);
    }
}

TEST(SplatBuffer, OffImageSplatsAreDropped) {
    SplatBuffer s(4, 4);
    s.Add(Vec2(-0.5f, 1), RGB(1));
    s.Add(Vec2(1, 4.0f), RGB(1));
    s.Add(Vec2(std::nanf(""), 1), RGB(1));
    std::vector<double> sums(3 * 16, 0.0);
    s.AddTo(sums.data());
    for (double v : sums) EXPECT_EQ(v, 0);
}

}  // namespace
}  // namespace mlt
