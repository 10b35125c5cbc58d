// SplatBuffer: the list and the dense form add the same sums to a chain group's double
// sums as the film does, and splats off the image are dropped, as Film::AddSplat drops
// them.
#include "mlt/integrators/mlt/splat_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/scene/film.h"

namespace mlt {
namespace {

TEST(SplatBuffer, ListAndDenseAddTheSameSumsAsTheFilm) {
    const int w = 7, h = 5;
    Rng rng(3);
    SplatBuffer shortList(w, h), longList(w, h);
    Film direct(w, h), fromShort(w, h);
    for (int i = 0; i < 200; ++i) {
        Vec2 p(rng.Uniform() * (w + 2) - 1, rng.Uniform() * (h + 2) - 1);
        RGB v(rng.Uniform(), rng.Uniform(), 2 * rng.Uniform());
        longList.Add(p, v);
        if (i < 10) shortList.Add(p, v);
        if (i < 10) fromShort.AddSplat(p, v);  // the short buffer's reference
        direct.AddSplat(p, v);
    }
    EXPECT_FALSE(shortList.Dense());
    EXPECT_TRUE(longList.Dense());  // 200 * 16 bytes > 35 pixels * 24 bytes
    EXPECT_LE(longList.Bytes(), 3 * sizeof(double) * w * h);
    std::vector<double> groupShort(3 * w * h, 0.0), groupLong(3 * w * h, 0.0);
    shortList.AddTo(groupShort.data());
    longList.AddTo(groupLong.data());
    const Image a = direct.Resolve(1), c = fromShort.Resolve(1);
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        EXPECT_NEAR(groupLong[3 * i], a.pixels[i].r, 1e-5);
        EXPECT_NEAR(groupLong[3 * i + 2], a.pixels[i].b, 1e-5);
        // A list adds in splat order, as the film does: the same double sums.
        EXPECT_EQ(float(groupShort[3 * i + 1]), c.pixels[i].g);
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
