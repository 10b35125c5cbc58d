#include "mlt/io/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "mlt/core/error.h"

namespace mlt {
namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

Image Row(std::initializer_list<RGB> pixels) {
    Image img(int(pixels.size()), 1);
    img.pixels.assign(pixels);
    return img;
}

TEST(Metrics, StatsOfFinitePixels) {
    const ImageStats s = ComputeStats(Row({RGB(1, 2, 3), RGB(3, 0, -1)}));
    EXPECT_EQ(s.mean, RGB(2, 1, 1)) << s;
    EXPECT_EQ(s.min, RGB(1, 0, -1)) << s;
    EXPECT_EQ(s.max, RGB(3, 2, 3)) << s;
    EXPECT_EQ(s.nanCount, 0u);
    EXPECT_EQ(s.infCount, 0u);
    EXPECT_EQ(s.finiteCount, 2u);
    EXPECT_EQ(s.pixelCount, 2u);
}

TEST(Metrics, StatsCountNanAndInfAndSkipThem) {
    const ImageStats s =
        ComputeStats(Row({RGB(1), RGB(kNan, 0, 0), RGB(0, kInf, 0), RGB(0, 0, -kInf),
                          RGB(kNan, kInf, 0), RGB(3)}));
    EXPECT_EQ(s.nanCount, 2u) << s;
    EXPECT_EQ(s.infCount, 3u) << s;
    EXPECT_EQ(s.finiteCount, 2u) << s;
    EXPECT_EQ(s.pixelCount, 6u) << s;
    EXPECT_EQ(s.mean, RGB(2)) << s;
    EXPECT_EQ(s.min, RGB(1)) << s;
    EXPECT_EQ(s.max, RGB(3)) << s;
}

TEST(Metrics, StatsOfNoFinitePixelIsZero) {
    const ImageStats s = ComputeStats(Row({RGB(kNan)}));
    EXPECT_EQ(s.mean, RGB(0.0f));
    EXPECT_EQ(s.finiteCount, 0u);
    EXPECT_EQ(ComputeStats(Image()).pixelCount, 0u);
}

TEST(Metrics, StatsMeanIsAccumulatedInDouble) {
    // A float sum of a million 0.1s is about 1% off.
    Image img(1024, 1024);
    img.pixels.assign(img.pixels.size(), RGB(0.1f));
    EXPECT_NEAR(ComputeStats(img).mean.r, 0.1f, 1e-7);
}

TEST(Metrics, CompareHandComputed) {
    // a - b = (1, 0, -2), (0, 0, 0); b^2 = (1, 4, 9), (0, 0, 0).
    const Image a = Row({RGB(2, 2, 1), RGB(0, 0, 0)});
    const Image b = Row({RGB(1, 2, 3), RGB(0, 0, 0)});
    const ImageDiff d = CompareImages(a, b);
    EXPECT_NEAR(d.rmse, std::sqrt(5.0 / 6.0), 1e-12) << d;
    EXPECT_NEAR(d.relMse, (1 / 1.01 + 4 / 9.01) / 6.0, 1e-12) << d;
    EXPECT_NEAR(d.meanDiff, (5.0 - 6.0) / 6.0, 1e-12) << d;
    EXPECT_EQ(d.maxAbsDiff, 2.0) << d;
    EXPECT_EQ(d.nonFiniteCount, 0u);
    EXPECT_EQ(d.pixelCount, 2u);
}

TEST(Metrics, RelMseEpsilonDominatesNearBlack) {
    const ImageDiff d = CompareImages(Row({RGB(0.1f)}), Row({RGB(0.0f)}));
    EXPECT_NEAR(d.relMse, double(0.1f) * double(0.1f) / kRelMseEpsilon, 1e-12) << d;
    EXPECT_EQ(kRelMseEpsilon, 1e-2);
}

TEST(Metrics, IdenticalImagesHaveZeroError) {
    const Image a = Row({RGB(1, 2, 3), RGB(0.5f)});
    const ImageDiff d = CompareImages(a, a);
    EXPECT_EQ(d.rmse, 0.0);
    EXPECT_EQ(d.relMse, 0.0);
    EXPECT_EQ(d.meanDiff, 0.0);
}

TEST(Metrics, NonFinitePropagatesAndIsCounted) {
    const ImageDiff d =
        CompareImages(Row({RGB(kNan, 0, 0), RGB(1)}), Row({RGB(0), RGB(1)}));
    EXPECT_TRUE(std::isnan(d.rmse)) << d;
    EXPECT_EQ(d.nonFiniteCount, 1u);
}

TEST(Metrics, SizeMismatchThrows) {
    EXPECT_THROW(CompareImages(Image(2, 3), Image(3, 2)), InputError);
    EXPECT_THROW(CompareImages(Image(2, 2), Image(2, 3)), InputError);
}

TEST(Metrics, BlockMeans) {
    Image img(3, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) img.at(x, y) = RGB(float(x + 3 * y), 1, 0);
    // Blocks of 2: [0 1 3 4], [2 5], [6 7], [8].
    EXPECT_EQ(BlockMeans(img, 2, 0), (std::vector<double>{2, 3.5, 6.5, 8}));
    EXPECT_EQ(BlockMeans(img, 2, 1), (std::vector<double>{1, 1, 1, 1}));
    EXPECT_EQ(BlockMeans(img, 3, 0), (std::vector<double>{4}));
    const std::vector<double> lum = BlockMeans(img, 16, kLuminanceChannel);
    ASSERT_EQ(lum.size(), 1u);
    EXPECT_NEAR(lum[0], 0.2126 * 4 + 0.7152, 1e-6);
    EXPECT_THROW(BlockMeans(img, 0, 0), std::logic_error);
    EXPECT_THROW(BlockMeans(img, 2, 3), std::logic_error);
}

TEST(Metrics, Printable) {
    std::ostringstream os;
    os << ComputeStats(Row({RGB(1)})) << " "
       << CompareImages(Row({RGB(1)}), Row({RGB(1)}));
    EXPECT_NE(os.str().find("ImageStats(mean=1 1 1"), std::string::npos) << os.str();
    EXPECT_NE(os.str().find("ImageDiff(rmse=0"), std::string::npos) << os.str();
}

}  // namespace
}  // namespace mlt
