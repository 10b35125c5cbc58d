#include "mlt/geometry/ray_caster.h"

#include <gtest/gtest.h>

#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"

namespace mlt {
namespace {

void ExpectNear(const Vec3& a, const Vec3& b, float tol) {
    EXPECT_NEAR(Distance(a, b), 0, tol) << a << " vs " << b;
}

/// Shape 0: a 2 x 2 quad in z = 0 facing +z. Shape 1: a box [4, 6]^3, outward.
/// Shape 2: a sphere of radius 2 at (0, 10, 0). Shape 3: the same, flipped, at (0, -10,
/// 0).
struct TestScene {
    std::vector<Shape> shapes;
    std::unique_ptr<RayCaster> caster;
    TestScene() {
        shapes.emplace_back(MakeQuad(Vec3(0), Vec3(0, 0, 1), Vec3(1, 0, 0), 2, 2));
        shapes.emplace_back(MakeBox(Vec3(4), Vec3(6), false));
        shapes.emplace_back(Sphere{Vec3(0, 10, 0), 2, false});
        shapes.emplace_back(Sphere{Vec3(0, -10, 0), 2, true});
        std::vector<const Shape*> ptrs;
        for (const Shape& s : shapes) ptrs.push_back(&s);
        caster = std::make_unique<RayCaster>(ptrs);
    }
};

TEST(RayCaster, HitsQuadWithTNormalAndShape) {
    TestScene scene;
    auto hit = scene.caster->Intersect(Ray(Vec3(0.2f, 0.3f, 5), Vec3(0, 0, -1)));
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->t, 5, 1e-5);
    ExpectNear(hit->p, Vec3(0.2f, 0.3f, 0), 1e-6f);
    ExpectNear(hit->ng, Vec3(0, 0, 1), 1e-6f);
    EXPECT_EQ(hit->shapeId, 0u);
    // From below: the normal is the shape's, not flipped towards the ray.
    hit = scene.caster->Intersect(Ray(Vec3(-0.5f, 0.5f, -2), Vec3(0, 0, 1)));
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->t, 2, 1e-5);
    ExpectNear(hit->ng, Vec3(0, 0, 1), 1e-6f);
}

TEST(RayCaster, UnnormalisedDirectionAndTMax) {
    TestScene scene;
    auto hit = scene.caster->Intersect(Ray(Vec3(0.2f, 0.3f, 5), Vec3(0, 0, -2)));
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->t, 2.5f, 1e-5);
    ExpectNear(hit->p, Vec3(0.2f, 0.3f, 0), 1e-6f);
    EXPECT_FALSE(scene.caster->Intersect(Ray(Vec3(0.2f, 0.3f, 5), Vec3(0, 0, -2), 2.4f)));
    EXPECT_FALSE(scene.caster->Occluded(Ray(Vec3(0.2f, 0.3f, 5), Vec3(0, 0, -2), 2.4f)));
    EXPECT_TRUE(scene.caster->Occluded(Ray(Vec3(0.2f, 0.3f, 5), Vec3(0, 0, -2), 2.6f)));
}

TEST(RayCaster, HitsBoxFromOutsideAndInside) {
    TestScene scene;
    auto hit = scene.caster->Intersect(Ray(Vec3(10, 5.5f, 4.5f), Vec3(-1, 0, 0)));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->shapeId, 1u);
    EXPECT_NEAR(hit->t, 4, 1e-5);
    ExpectNear(hit->p, Vec3(6, 5.5f, 4.5f), 1e-5f);
    ExpectNear(hit->ng, Vec3(1, 0, 0), 1e-6f);
    hit = scene.caster->Intersect(Ray(Vec3(5, 5, 5), Vec3(0, 0, 1)));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->shapeId, 1u);
    EXPECT_NEAR(hit->t, 1, 1e-5);
    ExpectNear(hit->ng, Vec3(0, 0, 1), 1e-6f);  // outward, as the box defines it
}

TEST(RayCaster, HitsSpheresWithOutwardOrFlippedNormals) {
    TestScene scene;
    auto hit = scene.caster->Intersect(Ray(Vec3(0, 10, -5), Vec3(0, 0, 1)));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->shapeId, 2u);
    EXPECT_NEAR(hit->t, 3, 1e-5);
    ExpectNear(hit->p, Vec3(0, 10, -2), 1e-5f);
    ExpectNear(hit->ng, Vec3(0, 0, -1), 1e-5f);
    // From the centre: the far side, one radius away.
    hit = scene.caster->Intersect(Ray(Vec3(0, 10, 0), Vec3(1, 0, 0)));
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->t, 2, 1e-5);
    ExpectNear(hit->ng, Vec3(1, 0, 0), 1e-5f);
    hit = scene.caster->Intersect(Ray(Vec3(0, -10, 0), Vec3(0, 0, 0.5f)));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->shapeId, 3u);
    EXPECT_NEAR(hit->t, 4, 1e-5);
    ExpectNear(hit->p, Vec3(0, -10, 2), 1e-5f);
    ExpectNear(hit->ng, Vec3(0, 0, -1), 1e-5f);  // flipped: inwards
    // Off-axis: the hit point lies on the sphere.
    hit = scene.caster->Intersect(Ray(Vec3(5, 11, 0.5f), Normalize(Vec3(-1, 0, 0.1f))));
    ASSERT_TRUE(hit);
    EXPECT_NEAR(Distance(hit->p, Vec3(0, 10, 0)), 2, 1e-5);
    ExpectNear(hit->ng, (hit->p - Vec3(0, 10, 0)) / 2.0f, 1e-5f);
}

TEST(RayCaster, MissesAndBounds) {
    TestScene scene;
    EXPECT_FALSE(scene.caster->Intersect(Ray(Vec3(0.2f, 0.3f, 5), Vec3(0, 0, 1))));
    EXPECT_FALSE(scene.caster->Intersect(Ray(Vec3(3, 0, 5), Vec3(0, 0, -1))));
    EXPECT_FALSE(scene.caster->Intersect(Ray(Vec3(0, 10, -5), Vec3(0, 1, 0))));
    EXPECT_FALSE(scene.caster->Occluded(Ray(Vec3(0, 10, -5), Vec3(0, 1, 0))));
    AABB b = scene.caster->Bounds();
    EXPECT_EQ(b.lo, Vec3(-2, -12, -2));
    EXPECT_EQ(b.hi, Vec3(6, 12, 6));
}

TEST(RayCaster, OccludedAgreesWithIntersect) {
    TestScene scene;
    Rng rng(3);
    int hits = 0;
    for (int i = 0; i < 20000; ++i) {
        Vec3 o(rng.Uniform() * 20 - 10, rng.Uniform() * 30 - 15, rng.Uniform() * 20 - 10);
        Vec3 d = SampleUniformSphere(rng.Uniform2()) * (0.1f + 3 * rng.Uniform());
        float tMax = rng.Uniform() < 0.5f ? kInfinity : 10 * rng.Uniform();
        Ray ray(o, d, tMax);
        auto hit = scene.caster->Intersect(ray);
        ASSERT_EQ(bool(hit), scene.caster->Occluded(ray)) << ray;
        if (hit) {
            ++hits;
            EXPECT_GT(hit->t, 0);
            EXPECT_LT(hit->t, tMax);
            EXPECT_LT(Distance(hit->p, ray(hit->t)), 1e-4f * (1 + Length(o)));
        }
    }
    EXPECT_GT(hits, 300);
}

TEST(SpawnRay, OffsetsTowardsTheDirectionOnlyOnSurfaces) {
    Vec3 p(1, 2, 3), n(0, 0, 1);
    Ray up = SpawnRay(p, n, Vec3(0, 1, 1));
    EXPECT_GT(up.o.z, p.z);
    EXPECT_EQ(up.d, Vec3(0, 1, 1));
    Ray down = SpawnRay(p, n, Vec3(0, 1, -1));
    EXPECT_LT(down.o.z, p.z);
    EXPECT_LT(Distance(up.o, p), 1e-4f);
    Ray medium = SpawnRay(p, Vec3(0), Vec3(0, 1, -1));
    EXPECT_EQ(medium.o, p);
    EXPECT_EQ(medium.tMax, kInfinity);
}

TEST(SpawnRay, ToEndsJustShortOfTheTarget) {
    Vec3 p0(0, 0, 0), p1(0, 0, 10);
    Ray r = SpawnRayTo(p0, Vec3(0), p1, Vec3(0, 0, 1));  // medium -> surface facing away
    EXPECT_EQ(r.o, p0);
    EXPECT_LT(r.tMax, 1);
    EXPECT_GT(r.tMax, 0.999f);
    EXPECT_LT(r(1).z, 10.0f);  // the far end is moved towards p0
    EXPECT_GT(r(1).z, 9.999f);
    Ray m = SpawnRayTo(p0, Vec3(0), p1, Vec3(0));
    EXPECT_EQ(m.o + m.d, p1);
}

TEST(SpawnRay, ShadowRaysAreBlockedOnlyByWhatLiesBetween) {
    TestScene scene;
    // Quad (z = 0) to the box bottom (z = 4): unblocked; through the quad: blocked.
    Ray clear =
        SpawnRayTo(Vec3(0.5f, 0.5f, 0), Vec3(0, 0, 1), Vec3(5, 5, 4), Vec3(0, 0, -1));
    EXPECT_FALSE(scene.caster->Occluded(clear));
    Ray blocked = SpawnRayTo(Vec3(0.5f, 0.5f, -1), Vec3(0), Vec3(0.5f, 0.5f, 1), Vec3(0));
    EXPECT_TRUE(scene.caster->Occluded(blocked));
}

}  // namespace
}  // namespace mlt
