// SplatBuffer: the list and the dense form add the same sums to a film (and to a chain
// group's float sums), and splats off the image are dropped, as Film::AddSplat drops
// them.
#include "mlt/integrators/mlt/splat_buffer.h"

#include <gtest/gtest.h>

#include "mlt/core/rng.h"

namespace mlt {
namespace {

TEST(SplatBuffer, ListAndDenseAddTheSameSumsAsTheFilm) {
    const int w = 7, h = 5;
    Rng rng(3);
    SplatBuffer shortList(w, h), longList(w, h);
    Film direct(w, h), fromShort(w, h), fromLong(w, h);
    for (int i = 0; i < 200; ++i) {
        Vec2 p(rng.Uniform() * (w + 2) - 1, rng.Uniform() * (h + 2) - 1);
        RGB v(rng.Uniform(), rng.Uniform(), 2 * rng.Uniform());
        longList.Add(p, v);
        if (i < 10) shortList.Add(p, v);
        if (i < 10) fromShort.AddSplat(p, v);  // reuse: the short buffer's reference
        direct.AddSplat(p, v);
    }
    EXPECT_FALSE(shortList.Dense());
    EXPECT_TRUE(longList.Dense());  // 200 * 16 bytes > 35 pixels * 24 bytes
    EXPECT_LE(longList.Bytes(), 3 * sizeof(double) * w * h);
    Film shortFilm(w, h);
    shortList.AddTo(&shortFilm);
    longList.AddTo(&fromLong);
    // The float sums of a chain group (chain_groups.h) get the same splats.
    std::vector<float> groupShort(3 * w * h, 0.0f), groupLong(3 * w * h, 0.0f);
    shortList.AddTo(groupShort.data());
    longList.AddTo(groupLong.data());
    Image a = direct.Resolve(1), b = fromLong.Resolve(1);
    Image c = fromShort.Resolve(1), d = shortFilm.Resolve(1);
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        EXPECT_NEAR(a.pixels[i].r, b.pixels[i].r, 1e-5);
        EXPECT_NEAR(a.pixels[i].b, b.pixels[i].b, 1e-5);
        EXPECT_EQ(c.pixels[i].g, d.pixels[i].g);
        EXPECT_NEAR(groupLong[3 * i], a.pixels[i].r, 1e-5);
        EXPECT_NEAR(groupLong[3 * i + 2], a.pixels[i].b, 1e-5);
        EXPECT_EQ(groupShort[3 * i + 1], c.pixels[i].g);
    }
}

TEST(SplatBuffer, OffImageSplatsAreDropped) {
    SplatBuffer s(4, 4);
    s.Add(Vec2(-0.5f, 1), RGB(1));
    s.Add(Vec2(1, 4.0f), RGB(1));
    s.Add(Vec2(std::nanf(""), 1), RGB(1));
    Film f(4, 4);
    s.AddTo(&f);
    for (const RGB& p : f.Resolve(1).pixels) EXPECT_EQ(p.r, 0);
}

}  // namespace
}  // namespace mlt
