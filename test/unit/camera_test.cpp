#include "mlt/scene/camera.h"

#include <gtest/gtest.h>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"

namespace mlt {
namespace {

TEST(Camera, RasterPositionInvertsGenerateRay) {
    Camera cam({1, 2, 3}, {0, 1, 0}, {0, 1, 0}, 45, 64, 48);
    Rng rng(1);
    for (int i = 0; i < 1000; ++i) {
        Vec2 p(rng.Uniform() * 64, rng.Uniform() * 48);
        Ray r = cam.GenerateRay(p);
        EXPECT_NEAR(Length(r.d), 1, 1e-5);
        auto q = cam.RasterPosition(r.d);
        ASSERT_TRUE(q);
        EXPECT_NEAR(q->x, p.x, 1e-3);
        EXPECT_NEAR(q->y, p.y, 1e-3);
    }
    EXPECT_FALSE(cam.RasterPosition(-cam.Forward()));
}

TEST(Camera, OrientationAndFieldOfView) {
    Camera cam({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90, 100, 100);
    Ray top = cam.GenerateRay({50, 0});
    EXPECT_NEAR(top.d.y / -top.d.z, 1.0, 1e-5);  // tan(45 deg) at the top edge
    Ray right = cam.GenerateRay({100, 50});
    EXPECT_GT(right.d.x, 0);  // raster x grows to the right
}

TEST(Camera, DirectionPdfIntegratesToOne) {
    Camera cam({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 50, 80, 60);
    Rng rng(2);
    double sum = 0;
    const int n = 400000;
    for (int i = 0; i < n; ++i)
        sum += cam.DirectionPdf(SampleUniformSphere(rng.Uniform2())) / UniformSpherePdf();
    EXPECT_NEAR(sum / n, 1.0, 0.02);
}

}  // namespace
}  // namespace mlt
