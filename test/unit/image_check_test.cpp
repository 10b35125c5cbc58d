// mlt-imgtool check's statistics (io/image_check.h) and the error figures of
// io/metrics.h on images whose answer is known exactly. The calibration of the check
// against noise: test/stat/image_check_stat_test.cpp.
#include "mlt/io/image_check.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mlt/core/error.h"
#include "mlt/core/statistics.h"
#include "mlt/io/metrics.h"

namespace mlt {
namespace {

Image Flat(int w, int h, RGB value, RGB variance) {
    Image img(w, h);
    for (RGB& p : img.pixels) p = value;
    img.variance.assign(img.pixels.size(), variance);
    return img;
}

TEST(ErrorFigures, EstimateAndDiffUseOneDefinition) {
    // Variance 0.01 per channel value around a mean of 0.5: rel RMSE 0.1 / 0.5.
    Image img = Flat(4, 3, RGB(0.5f), RGB(0.01f));
    std::optional<ErrorEstimate> e = EstimateError(img);
    ASSERT_TRUE(e);
    EXPECT_NEAR(e->relRmse, 0.2, 1e-6);
    EXPECT_NEAR(e->relMse, 0.01 / (0.25 + kRelMseEpsilon), 1e-7);
    // An image off the reference by exactly 0.1 everywhere has the same rel RMSE.
    Image off = Flat(4, 3, RGB(0.6f), RGB(0));
    ImageDiff d = CompareImages(off, Flat(4, 3, RGB(0.5f), RGB(0)));
    EXPECT_NEAR(d.relRmse, 0.2, 1e-6);
    img.variance.clear();
    EXPECT_FALSE(EstimateError(img));
}

TEST(ImageCheck, ZOfATileIsTheDifferenceOverItsStandardError) {
    // 4 x 4 tiles of 16 pixels, variance 0.16 per pixel in each image: the tile means'
    // difference has variance 2 * 0.16 / 16 = 0.02.
    Image a = Flat(8, 8, RGB(1.0f), RGB(0.16f)), b = Flat(8, 8, RGB(1.0f), RGB(0.16f));
    for (int y = 0; y < 4; ++y)
        for (int x = 4; x < 8; ++x) a.at(x, y).g = 1.6f;  // the top-right tile, green
    ImageCheck c = CheckImages(a, b, {4, 1e-3});
    EXPECT_EQ(c.comparisons, 12);
    EXPECT_NEAR(c.critical, NormalTwoSidedCritical(SidakLevel(1e-3, 12)), 1e-12);
    ASSERT_FALSE(c.worst.empty());
    EXPECT_EQ(c.worst[0].x0, 4);
    EXPECT_EQ(c.worst[0].y0, 0);
    EXPECT_EQ(c.worst[0].channel, 1);
    EXPECT_NEAR(c.worst[0].z, 0.6 / std::sqrt(0.02), 1e-5);
    EXPECT_FALSE(c.agree);  // z = 4.24 > critical 3.94
    EXPECT_EQ(c.failed, 1);
    // A difference of 0.3 is z = 2.1: within the noise.
    for (int y = 0; y < 4; ++y)
        for (int x = 4; x < 8; ++x) a.at(x, y).g = 1.3f;
    EXPECT_TRUE(CheckImages(a, b, {4, 1e-3}).agree);
}

TEST(ImageCheck, NoiselessImagesMustBeEqualAndNonFiniteValuesFail) {
    Image a = Flat(5, 5, RGB(2), RGB(0)), b = Flat(5, 5, RGB(2), RGB(0));
    EXPECT_TRUE(CheckImages(a, b, {}).agree);
    a.pixels[7].b = 2.0001f;
    EXPECT_FALSE(CheckImages(a, b, {}).agree);
    a = b;
    a.variance[3].r = NAN;
    EXPECT_FALSE(CheckImages(a, b, {}).agree);
}

TEST(ImageCheck, RefusesImagesWithoutVarianceOrOfOtherSizes) {
    Image a = Flat(4, 4, RGB(1), RGB(1)), b = a;
    b.variance.clear();
    EXPECT_THROW(CheckImages(a, b, {}), InputError);
    EXPECT_THROW(CheckImages(a, Flat(4, 5, RGB(1), RGB(1)), {}), InputError);
}

TEST(ImageCheck, HeatMapMarksTheFailedTiles) {
    Image a = Flat(8, 8, RGB(1.0f), RGB(0.16f)), b = a;
    for (int y = 0; y < 4; ++y)
        for (int x = 4; x < 8; ++x) a.at(x, y).r = 3;
    ImageCheck c = CheckImages(a, b, {4, 1e-3});
    Image map = CheckHeatMap(c, 8, 8, 4);
    EXPECT_EQ(map.at(5, 1).r, 1.0f);  // red
    EXPECT_EQ(map.at(5, 1).b, 0.0f);
    EXPECT_EQ(map.at(1, 5), RGB(0.05f));  // identical tile: dark grey
}

}  // namespace
}  // namespace mlt
