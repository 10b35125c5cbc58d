#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "mlt/core/error.h"
#include "mlt/io/png.h"
#include "support/paths.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;

/// The 8-bit codes of a PNG as read back (decode to linear, re-encode: exact).
std::vector<int> Codes(const Image& img) {
    std::vector<int> codes;
    for (const RGB& p : img.pixels)
        for (int c = 0; c < 3; ++c) codes.push_back(LinearToSrgb8(p[c]));
    return codes;
}

Image Row(std::initializer_list<RGB> pixels) {
    Image img(int(pixels.size()), 1);
    img.pixels.assign(pixels);
    return img;
}

TEST(Png, KnownSrgbCodes) {
    EXPECT_EQ(LinearToSrgb8(0.0f), 0);
    EXPECT_EQ(LinearToSrgb8(1.0f), 255);
    EXPECT_EQ(LinearToSrgb8(0.5f), 188);
    EXPECT_EQ(LinearToSrgb8(0.0031308f * 0.5f), 5);  // linear segment: 12.92 * x * 255
    EXPECT_EQ(LinearToSrgb8(0.2158605f), 128);
    EXPECT_EQ(LinearToSrgb8(-1.0f), 0);
    EXPECT_EQ(LinearToSrgb8(7.0f), 255);
    EXPECT_EQ(LinearToSrgb8(std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(Png, DecodeInvertsEncodeOnEveryCode) {
    for (int c = 0; c < 256; ++c) {
        EXPECT_EQ(LinearToSrgb8(Srgb8ToLinear(uint8_t(c))), c)
            << Srgb8ToLinear(uint8_t(c));
        if (c > 0) {
            EXPECT_LT(Srgb8ToLinear(uint8_t(c - 1)), Srgb8ToLinear(uint8_t(c)));
        }
    }
    EXPECT_EQ(Srgb8ToLinear(0), 0.0f);
    EXPECT_EQ(Srgb8ToLinear(255), 1.0f);
}

TEST(Png, WritesKnownCodes) {
    const std::string path = test::TempDir("png_codes") + "/a.png";
    WritePng(path, Row({RGB(0, 0.5f, 1), RGB(2, -1, 0.2158605f)}));
    const Image back = ReadPng(path);
    ASSERT_EQ(back.width, 2);
    ASSERT_EQ(back.height, 1);
    EXPECT_EQ(Codes(back), (std::vector<int>{0, 188, 255, 255, 0, 128}));
}

TEST(Png, ExposurePlusOneDoubles) {
    const std::string dir = test::TempDir("png_exposure");
    const Image img = Row({RGB(0.25f, 0.1f, 0.01f)});
    WritePng(dir + "/plus1.png", img, 1.0f);
    WritePng(dir + "/doubled.png", Row({RGB(0.5f, 0.2f, 0.02f)}));
    EXPECT_EQ(Codes(ReadPng(dir + "/plus1.png")), Codes(ReadPng(dir + "/doubled.png")));
    EXPECT_EQ(Codes(ReadPng(dir + "/plus1.png"))[0], 188);
    WritePng(dir + "/minus1.png", Row({RGB(1.0f)}), -1.0f);
    EXPECT_EQ(Codes(ReadPng(dir + "/minus1.png"))[0], 188);
}

TEST(Png, NonFinitePixelsAreBlack) {
    const std::string path = test::TempDir("png_nan") + "/a.png";
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    WritePng(path, Row({RGB(nan, 0.5f, 0.5f), RGB(0.5f, inf, 0.5f), RGB(-inf, 1, 1),
                        RGB(0.5f)}));
    EXPECT_EQ(Codes(ReadPng(path)),
              (std::vector<int>{0, 0, 0, 0, 0, 0, 0, 0, 0, 188, 188, 188}));
    // Finite values that overflow under exposure are also non-finite: black.
    EXPECT_EQ(ToneMapPixel(RGB(3e38f), PngOptions{10, ToneMap::Clamp}), RGB(0.0f));
}

TEST(Png, ReinhardKeepsHueAndCompressesHighlights) {
    PngOptions reinhard{0, ToneMap::ReinhardLuminance};
    const RGB grey = ToneMapPixel(RGB(1.0f), reinhard);
    EXPECT_NEAR(grey.r, 0.5f, 1e-6f);
    const RGB bright = ToneMapPixel(RGB(100.0f), reinhard);
    EXPECT_NEAR(bright.g, 100.0f / 101.0f, 1e-6f);
    const RGB colour = ToneMapPixel(RGB(0.4f, 0.2f, 0.1f), reinhard);
    EXPECT_NEAR(colour.r / colour.g, 2.0f, 1e-5f);
    EXPECT_EQ(ToneMapPixel(RGB(0.5f), PngOptions()), RGB(0.5f));
}

TEST(Png, NonFiniteExposureIsInputError) {
    const std::string dir = test::TempDir("png_bad_exposure");
    EXPECT_THROW(
        WritePng(dir + "/a.png", Image(1, 1), std::numeric_limits<float>::quiet_NaN()),
        InputError);
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Png, ReadErrorsAreInputErrorsNamingTheFile) {
    const std::string dir = test::TempDir("png_errors");
    try {
        ReadPng(dir + "/nope.png");
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), dir + "/nope.png");
    }
    std::ofstream(dir + "/junk.png") << "not a png";
    EXPECT_THROW(ReadPng(dir + "/junk.png"), InputError);
}

TEST(Png, AtomicAndNoTempLeft) {
    const std::string dir = test::TempDir("png_atomic");
    WritePng(dir + "/a.png", Image(8, 8));
    WritePng(dir + "/a.png", Row({RGB(1.0f)}));
    EXPECT_EQ(ReadPng(dir + "/a.png").width, 1);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    EXPECT_THROW(WritePng(dir + "/missing/a.png", Image(1, 1)), InputError);
}

TEST(Png, RowZeroIsTheTopRow) {
    const std::string path = test::TempDir("png_rows") + "/a.png";
    Image img(1, 2);
    img.at(0, 0) = RGB(1, 0, 0);
    WritePng(path, img);
    const Image back = ReadPng(path);
    EXPECT_EQ(back.at(0, 0), RGB(1, 0, 0));
    EXPECT_EQ(back.at(0, 1), RGB(0, 0, 0));
}

}  // namespace
}  // namespace mlt
