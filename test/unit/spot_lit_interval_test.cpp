// SpotLight::LitInterval (equiangular sampling aims only at a spot's cone): against
// the cone itself, by marching many random rays: every point the spot lights lies in
// the interval, whose middle is inside the cone and which ends where the light does.
#include <gtest/gtest.h>

#include <cmath>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/lights/spot_light.h"

namespace mlt {
namespace {

/// Whether the spot lights x (its intensity towards x is positive).
bool Lit(const SpotLight& spot, const Vec3& x) {
    const Vec3 d = x - spot.Position();
    return LengthSquared(d) > 0 && !spot.Intensity(Normalize(d)).IsBlack();
}

void CheckRays(const SpotLight& spot, float coneDeg, uint64_t seed) {
    const float cosCone = std::cos(coneDeg * 3.14159265f / 180);
    Rng rng(seed);
    int lit = 0;
    for (int i = 0; i < 4000; ++i) {
        const Vec3 o(4 * rng.Uniform() - 2, 4 * rng.Uniform() - 2, 4 * rng.Uniform() - 2);
        const Vec3 d = SampleUniformSphere(rng.Uniform2());
        const Ray ray(o, d);
        float a = 0, b = 6;
        const bool any = spot.LitInterval(ray, &a, &b);
        ASSERT_TRUE(!any || (a >= 0 && b <= 6 && a <= b)) << i << " " << a << " " << b;
        // March the ray: lit points outside [a, b] are misses (beyond 1e-4 of it).
        for (int k = 0; k <= 600; ++k) {
            const float t = 6.0f * float(k) / 600;
            if (!Lit(spot, ray(t))) continue;
            ++lit;
            ASSERT_TRUE(any) << "ray " << i << " lit at " << t << " but no interval";
            ASSERT_GE(t, a - 1e-4f) << "ray " << i;
            ASSERT_LE(t, b + 1e-4f) << "ray " << i;
        }
        // The interval is tight: lit in its middle, and unlit just beyond its ends
        // (unless they are the ray's own).
        if (any) {
            const float m = 1e-3f;
            // (The interval is that of a cone 1e-5 wider in cosine, for rounding.)
            const Vec3 mid = Normalize(ray(0.5f * (a + b)) - spot.Position());
            EXPECT_GE(Dot(mid, spot.Axis()), cosCone - 2e-5f) << "ray " << i;
            EXPECT_TRUE(a == 0 || !Lit(spot, ray(a - m))) << "ray " << i << " a " << a;
            EXPECT_TRUE(b == 6 || !Lit(spot, ray(b + m))) << "ray " << i << " b " << b;
        }
    }
    EXPECT_GT(lit, 1000);
}

TEST(SpotLitInterval, HoldsEveryLitPointOfARay) {
    CheckRays(SpotLight({0.2f, -0.1f, 0.3f}, {0.05f, -1, 0.02f}, RGB(1), 24, 16), 24, 1);
    CheckRays(SpotLight({0, 0, 0}, {2.6f, -1.3f, -2.2f}, RGB(1), 12, 8), 12, 2);
    CheckRays(SpotLight({0, 0, 0}, {0, 0, 1}, RGB(1), 70, 60), 70, 3);
}

TEST(SpotLitInterval, WideConesLeaveTheIntervalWhole) {
    const SpotLight spot({0, 0, 0}, {0, 0, 1}, RGB(1), 89, 80);
    float a = 1, b = 2;
    EXPECT_TRUE(spot.LitInterval(Ray(Vec3(5, 5, -5), Vec3(1, 0, 0)), &a, &b));
    EXPECT_EQ(a, 1);
    EXPECT_EQ(b, 2);
}

}  // namespace
}  // namespace mlt
