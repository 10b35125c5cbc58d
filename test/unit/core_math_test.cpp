#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "mlt/core/distribution.h"
#include "mlt/core/frame.h"
#include "mlt/core/rng.h"
#include "mlt/core/transform.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

TEST(Vec3, DotCrossNormalize) {
    Vec3 a(1, 2, 3), b(-2, 0.5f, 4);
    EXPECT_FLOAT_EQ(Dot(a, b), -2 + 1 + 12);
    Vec3 c = Cross(a, b);
    EXPECT_NEAR(Dot(c, a), 0, 1e-5);
    EXPECT_NEAR(Dot(c, b), 0, 1e-5);
    EXPECT_NEAR(Length(Normalize(b)), 1, 1e-6);
    EXPECT_EQ(Reflect(Vec3(1, 1, 0), Vec3(0, 1, 0)), Vec3(-1, 1, 0));
}

TEST(Frame, IsOrthonormalForManyNormals) {
    Rng rng(7);
    for (int i = 0; i < 10000; ++i) {
        Vec3 n = Normalize(
            Vec3(rng.Uniform() - 0.5f, rng.Uniform() - 0.5f, rng.Uniform() - 0.5f));
        if (i == 0) n = Vec3(0, 0, -1);  // the branch point of the basis
        if (i == 1) n = Vec3(0, 0, 1);
        Frame f = Frame::FromZ(n);
        EXPECT_NEAR(Length(f.s), 1, 1e-5) << f;
        EXPECT_NEAR(Length(f.t), 1, 1e-5) << f;
        EXPECT_NEAR(Dot(f.s, f.t), 0, 1e-5) << f;
        EXPECT_NEAR(Dot(f.s, f.n), 0, 1e-5) << f;
        EXPECT_NEAR(Dot(Cross(f.s, f.t), f.n), 1, 1e-5) << f;  // right-handed
        Vec3 v(0.3f, -0.4f, 0.5f);
        Vec3 back = f.ToLocal(f.ToWorld(v));
        EXPECT_NEAR(Distance(back, v), 0, 1e-5);
    }
}

TEST(Rng, StreamsDifferAndReplay) {
    Rng a(42, 1), b(42, 2), a2(42, 1);
    int same = 0;
    for (int i = 0; i < 1000; ++i) {
        uint32_t x = a.NextU32(), y = b.NextU32();
        same += x == y;
        EXPECT_EQ(x, a2.NextU32());
    }
    EXPECT_LT(same, 3);
}

// False-alarm rate: 2e-6 (one z-test with the known SE, support/stat_rule.h).
TEST(Rng, UniformInUnitInterval) {
    Rng r(test::Seed(3));
    double sum = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        float u = r.Uniform();
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
        sum += u;
    }
    // Mean of U(0,1): 1/2 with standard error sqrt(1/12/n).
    test::Family family(1);
    double z = (sum / n - 0.5) / std::sqrt(1.0 / 12 / n);
    EXPECT_TRUE(family.CheckNormal(z)) << family.Describe({z, HUGE_VAL});
}

TEST(Rng, UniformIntCoversRange) {
    Rng r(5);
    std::set<uint32_t> seen;
    for (int i = 0; i < 1000; ++i) {
        uint32_t v = r.UniformInt(7);
        ASSERT_LT(v, 7u);
        seen.insert(v);
    }
    EXPECT_EQ(seen.size(), 7u);
}

TEST(HashSeed, DistinctInputsGiveDistinctSeeds) {
    std::set<uint64_t> seeds;
    for (uint64_t s = 0; s < 4; ++s)
        for (uint64_t p = 0; p < 64; ++p)
            for (uint64_t k = 0; k < 16; ++k) seeds.insert(HashSeed(s, p, k));
    EXPECT_EQ(seeds.size(), 4u * 64 * 16);
}

TEST(Distribution1D, PmfAndSampling) {
    Distribution1D d({1, 0, 3});
    EXPECT_FLOAT_EQ(d.Pmf(0), 0.25f);
    EXPECT_FLOAT_EQ(d.Pmf(1), 0.0f);
    EXPECT_FLOAT_EQ(d.Pmf(2), 0.75f);
    float pmf, rem;
    EXPECT_EQ(d.Sample(0.1f, &pmf, &rem), 0);
    EXPECT_FLOAT_EQ(rem, 0.4f);
    EXPECT_EQ(d.Sample(0.25f, &pmf), 2);
    EXPECT_FLOAT_EQ(pmf, 0.75f);
    EXPECT_EQ(d.Sample(0.9999f), 2);
}

TEST(Transform, ComposeAndInvert) {
    Transform t = Transform::Translate({1, 2, 3}) * Transform::RotateAxis(1, 90) *
                  Transform::Scale({2, 2, 2});
    Vec3 p = t.ApplyPoint({1, 0, 0});
    EXPECT_NEAR(p.x, 1, 1e-5);
    EXPECT_NEAR(p.y, 2, 1e-5);
    EXPECT_NEAR(p.z, 1, 1e-5);  // x rotated 90 deg about y goes to -z
    Vec3 q = t.Inverse().ApplyPoint(p);
    EXPECT_NEAR(Distance(q, Vec3(1, 0, 0)), 0, 1e-5);
    // Normals stay perpendicular to tangents under a non-uniform scale.
    Transform s = Transform::Scale({1, 4, 1});
    Vec3 tangent = s.ApplyVector(Normalize(Vec3(1, -1, 0)));
    Vec3 n = s.ApplyNormal(Normalize(Vec3(1, 1, 0)));
    EXPECT_NEAR(Dot(tangent, n), 0, 1e-5);
    EXPECT_TRUE(Transform::Scale({-1, 1, 1}).SwapsHandedness());
    EXPECT_THROW(Transform(std::array<double, 16>{}), std::invalid_argument);
}

}  // namespace
}  // namespace mlt
