// The pinhole's importance We = 1 / (A cos^4) (Camera::We), for light tracing: it
// integrates to 1 against cos theta over the image, vanishes outside, and agrees with
// the ray density and the raster mapping.
#include <gtest/gtest.h>

#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/scene/camera.h"
#include "support/skew_mean.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

// False-alarm rate: 2e-6 (one t-test at 4e5 - 1 dof, support/stat_rule.h and
// skew_mean.h; the
// weights are bounded: We cos <= 1 / (A cos^3) over a 50 degree image).
TEST(CameraImportance, IntegratesToOneOverTheImage) {
    Camera camera({0.3f, 1, 3}, {0, 0.8f, 0}, {0, 1, 0}, 50, 64, 40);
    Rng rng(test::Seed(3));
    std::vector<double> values;
    const int n = 400000;
    for (int i = 0; i < n; ++i) {
        Vec3 w = SampleUniformSphere(rng.Uniform2());
        values.push_back(camera.We(w) * std::max(0.0f, Dot(w, camera.Forward())) /
                         UniformSpherePdf());
    }
    test::Family family(1);
    std::string why;
    EXPECT_TRUE(
        test::WithinSkewRobustBound(family, test::SkewedMeanOf(values), 1.0, 0, &why))
        << why;
}

TEST(CameraImportance, MatchesRayDensityAndRasterMapping) {
    Camera camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 40, 32, 24);
    Rng rng(4);
    for (int i = 0; i < 1000; ++i) {
        Vec2 raster(rng.Uniform() * 32, rng.Uniform() * 24);
        Ray ray = camera.GenerateRay(raster);
        float cosTheta = Dot(ray.d, camera.Forward());
        // We cos theta is the ray density: both are 1 / (A cos^3).
        EXPECT_NEAR(camera.We(ray.d) * cosTheta, camera.DirectionPdf(ray.d),
                    1e-4f * camera.DirectionPdf(ray.d));
        std::optional<Vec2> back = camera.RasterPosition(ray.d);
        ASSERT_TRUE(back);
        EXPECT_NEAR(back->x, raster.x, 1e-3f);
        EXPECT_NEAR(back->y, raster.y, 1e-3f);
    }
    EXPECT_EQ(camera.We({0, 0, 1}), 0.0f);                     // behind
    EXPECT_EQ(camera.We(Normalize(Vec3(1, 0, -0.1f))), 0.0f);  // outside the image
    EXPECT_NEAR(camera.We({0, 0, -1}), 1 / camera.ImagePlaneArea(), 1e-6f);
}

}  // namespace
}  // namespace mlt
