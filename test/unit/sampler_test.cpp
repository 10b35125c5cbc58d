#include "mlt/core/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mlt/core/roulette.h"

namespace mlt {
namespace {

/// The dimensions the tests look at: the raster point, uses of the first bounces and a
/// deep one.
const uint32_t kDims[] = {
    kPixelDim, SampleDim(0, SampleUse::LightPoint), SampleDim(1, SampleUse::Direction),
    SampleDim(7, SampleUse::EmitDirection), SampleDim(63, SampleUse::Roulette)};

bool Same(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }

/// The first 2^k points of dimension `dim` of one group's sequences.
std::vector<Vec2> GroupPoints(uint64_t scramble, uint32_t dim, int k) {
    Rng stream(1);
    std::vector<Vec2> points;
    for (uint32_t j = 0; j < (1u << k); ++j)
        points.push_back(PixelSampler::Sobol(scramble, j, stream).Get2D(dim));
    return points;
}

/// Whether every elementary interval [a 2^-i, (a+1) 2^-i) x [b 2^-(k-i), ...) of area
/// 2^-k, for every i = 0..k, holds exactly one of the 2^k points: a (0,k,2)-net.
::testing::AssertionResult IsNet(const std::vector<Vec2>& points, int k) {
    for (int i = 0; i <= k; ++i) {
        const int nx = 1 << i, ny = 1 << (k - i);
        std::vector<int> count(size_t(nx) * size_t(ny), 0);
        for (const Vec2& p : points) {
            if (!(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1))
                return ::testing::AssertionFailure() << "point outside [0,1)^2";
            ++count[size_t(int(p.y * float(ny))) * size_t(nx) +
                    size_t(int(p.x * float(nx)))];
        }
        for (size_t c = 0; c < count.size(); ++c)
            if (count[c] != 1)
                return ::testing::AssertionFailure()
                       << "k = " << k << ", intervals " << nx << " x " << ny << ": cell "
                       << c << " holds " << count[c] << " points";
    }
    return ::testing::AssertionSuccess();
}

TEST(SobolSampler, EachGroupsPairIsANetAtEveryPowerOfTwo) {
    for (uint64_t pixel : {0ull, 1ull, 977ull, 123456ull})
        for (int group : {0, 3, 7})
            for (uint32_t dim : kDims)
                for (int k = 2; k <= 10; ++k) {
                    const uint64_t scramble =
                        PixelSampler::SobolScramble(42, pixel, group);
                    EXPECT_TRUE(IsNet(GroupPoints(scramble, dim, k), k))
                        << "pixel " << pixel << " group " << group << " dim " << dim;
                }
}

TEST(SobolSampler, OneDimensionalDrawsAreStratified) {
    // The first 2^k values of a dimension fall one in each interval of width 2^-k.
    Rng stream(1);
    for (uint64_t pixel : {5ull, 4000ull})
        for (uint32_t dim : kDims)
            for (int k = 1; k <= 12; ++k) {
                const uint64_t scramble = PixelSampler::SobolScramble(9, pixel, 2);
                std::vector<int> count(size_t(1) << k, 0);
                for (uint32_t j = 0; j < (1u << k); ++j) {
                    const float u = PixelSampler::Sobol(scramble, j, stream).Get1D(dim);
                    ASSERT_TRUE(u >= 0 && u < 1);
                    ++count[size_t(u * float(1 << k))];
                }
                for (int c : count) EXPECT_EQ(c, 1) << "k " << k << " dim " << dim;
            }
}

TEST(SobolSampler, CoordinatesOfThe32BitPointsAreNets) {
    // The integer points too, at the finest levels floats cannot show.
    const uint64_t seed = HashSeed(3, 4);
    const int k = 16;
    std::vector<int> count(size_t(1) << k, 0);
    for (uint32_t j = 0; j < (1u << k); ++j) {
        const SobolPoint p = ScrambledSobol(j, seed);
        ++count[(p.y >> 24) * 256 + (p.x >> 24)];  // 256 x 256 intervals
        EXPECT_EQ(p.x, ScrambledSobol1D(j, seed));
    }
    for (int c : count) ASSERT_EQ(c, 1);
}

TEST(SobolSampler, IsDeterministicAndLeavesItsStreamAlone) {
    Rng a(77), b(77);
    const uint64_t scramble = PixelSampler::SobolScramble(1, 2, 3);
    const PixelSampler s = PixelSampler::Sobol(scramble, 5, a);
    const PixelSampler t = PixelSampler::Sobol(scramble, 5, b);
    for (uint32_t dim : kDims) {
        EXPECT_EQ(s.Get1D(dim), t.Get1D(dim));
        EXPECT_TRUE(Same(s.Get2D(dim), t.Get2D(dim)));
        EXPECT_TRUE(Same(s.Get2D(dim), s.Get2D(dim)));  // a dimension, not a counter
    }
    EXPECT_EQ(a, Rng(77));  // the draws do not touch the stream
    EXPECT_EQ(&s.Stream(), &a);
    // Other groups, pixels, seeds and indices: other numbers.
    const uint32_t dim = SampleDim(0, SampleUse::Direction);
    for (const PixelSampler& o :
         {PixelSampler::Sobol(PixelSampler::SobolScramble(1, 2, 4), 5, a),
          PixelSampler::Sobol(PixelSampler::SobolScramble(1, 3, 3), 5, a),
          PixelSampler::Sobol(PixelSampler::SobolScramble(2, 2, 3), 5, a),
          PixelSampler::Sobol(scramble, 6, a)})
        EXPECT_FALSE(Same(o.Get2D(dim), s.Get2D(dim))) << o;
    EXPECT_FALSE(Same(s.Get2D(SampleDim(0, SampleUse::LightPoint)), s.Get2D(dim)));
}

TEST(IndependentSampler, DrawsTheStreamInOrderWhateverTheDimension) {
    Rng rng(123, 4), copy(123, 4);
    const PixelSampler s = PixelSampler::Independent(rng);
    for (int i = 0; i < 1000; ++i) {
        const uint32_t dim = uint32_t(i * 7 % 40);
        if (i % 3 == 0) {
            EXPECT_TRUE(Same(s.Get2D(dim), copy.Uniform2()));
        } else if (i % 3 == 1) {
            EXPECT_EQ(s.Get1D(dim), copy.Uniform());
        } else {
            EXPECT_EQ(s.Stream().NextU32(), copy.NextU32());
        }
    }
    EXPECT_EQ(rng, copy);
    // Roulette through the sampler draws as through the stream.
    Rng r1(5), r2(5);
    const PixelSampler s1 = PixelSampler::Independent(r1);
    for (int b = 0; b < 50; ++b) {
        const RGB t(float(b % 10) / 10.0f);
        EXPECT_EQ(RouletteFactor(b, t, s1, SampleDim(b, SampleUse::Roulette)),
                  RouletteFactor(b, t, r2));
    }
    EXPECT_EQ(r1, r2);
}

TEST(SamplerKind, NamesRoundTrip) {
    for (SamplerKind k : {SamplerKind::Independent, SamplerKind::Sobol})
        EXPECT_EQ(ParseSamplerKind(ToString(k)), k);
    EXPECT_FALSE(ParseSamplerKind("halton"));
}

}  // namespace
}  // namespace mlt
