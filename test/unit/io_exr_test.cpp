#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "mlt/core/error.h"
#include "mlt/io/exr.h"
#include "support/paths.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;

uint32_t Bits(float v) {
    uint32_t u;
    std::memcpy(&u, &v, sizeof(u));
    return u;
}

/// A 5x3 image whose values include the extremes of float.
Image ExtremeImage() {
    const float values[] = {0.0f,
                            -0.0f,
                            1.0f,
                            0.1f,
                            -3.5f,
                            std::numeric_limits<float>::min(),
                            std::numeric_limits<float>::denorm_min(),
                            1e-30f,
                            std::numeric_limits<float>::max(),
                            -std::numeric_limits<float>::max(),
                            1e30f,
                            65504.0f,
                            65505.0f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            123456.789f};
    Image img(5, 3);
    size_t n = sizeof(values) / sizeof(values[0]);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = RGB(values[i % n], values[(i + 5) % n], values[(i + 11) % n]);
    return img;
}

/// Little-endian bytes of a minimal uncompressed scanline EXR with HALF channels,
/// written by hand so that the test needs no OpenEXR: `channels` sorted by name,
/// data window [x0, x0 + w) x [y0, y0 + h), value(channel, x, y) a half bit pattern.
class TinyExrWriter {
public:
    std::string bytes;

    void Int(int32_t v) { Raw(&v, 4); }
    void Raw(const void* p, size_t n) { bytes.append(static_cast<const char*>(p), n); }
    void Str(const std::string& s) {
        bytes += s;
        bytes += '\0';
    }
    void Attr(const std::string& name, const std::string& type, int32_t size) {
        Str(name);
        Str(type);
        Int(size);
    }
    void Box(int x0, int y0, int x1, int y1) {
        for (int v : {x0, y0, x1, y1}) Int(v);
    }
};

std::string TinyHalfExr(const std::vector<std::string>& channels, int x0, int y0, int w,
                        int h, uint16_t (*value)(const std::string&, int, int)) {
    TinyExrWriter o;
    o.Raw("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
    int32_t chlistSize = 1;
    for (const auto& c : channels) chlistSize += int32_t(c.size()) + 1 + 16;
    o.Attr("channels", "chlist", chlistSize);
    for (const auto& c : channels) {
        o.Str(c);
        for (int32_t v : {1, 0, 1, 1}) o.Int(v);  // HALF, pLinear + reserved, sampling
    }
    o.Raw("", 1);
    o.Attr("compression", "compression", 1);
    o.Raw("", 1);  // NO_COMPRESSION
    o.Attr("dataWindow", "box2i", 16);
    o.Box(x0, y0, x0 + w - 1, y0 + h - 1);
    o.Attr("displayWindow", "box2i", 16);
    o.Box(x0, y0, x0 + w - 1, y0 + h - 1);
    o.Attr("lineOrder", "lineOrder", 1);
    o.Raw("", 1);  // INCREASING_Y
    const float one = 1, zero = 0;
    o.Attr("pixelAspectRatio", "float", 4);
    o.Raw(&one, 4);
    o.Attr("screenWindowCenter", "v2f", 8);
    o.Raw(&zero, 4);
    o.Raw(&zero, 4);
    o.Attr("screenWindowWidth", "float", 4);
    o.Raw(&one, 4);
    o.Attr("owner", "string", 5);
    o.Raw("tests", 5);
    o.Raw("", 1);  // end of header
    const int32_t lineSize = int32_t(channels.size()) * w * 2;
    const uint64_t tableEnd = o.bytes.size() + 8 * size_t(h);
    for (int y = 0; y < h; ++y) {
        uint64_t offset = tableEnd + uint64_t(y) * (8 + lineSize);
        o.Raw(&offset, 8);
    }
    for (int y = y0; y < y0 + h; ++y) {
        o.Int(y);
        o.Int(lineSize);
        for (const auto& c : channels)
            for (int x = x0; x < x0 + w; ++x) {
                uint16_t v = value(c, x, y);
                o.Raw(&v, 2);
            }
    }
    return o.bytes;
}

/// Half bit patterns: 0.25, 0.5, 1, 2 for R, G, B, A, plus x and y in the mantissa.
uint16_t RgbaValue(const std::string& c, int x, int y) {
    const uint16_t base = c == "R"   ? 0x3400
                          : c == "G" ? 0x3800
                          : c == "B" ? 0x3C00
                                     : 0x4000;
    return uint16_t(base + (x - 10) + 2 * (y - 20));
}

float HalfToFloat(uint16_t h) {
    // Normal numbers only, which is all the tests use.
    const uint32_t bits = (uint32_t(h & 0x8000) << 16) |
                          ((uint32_t((h >> 10) & 0x1F) - 15 + 127) << 23) |
                          (uint32_t(h & 0x3FF) << 13);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

uint16_t LuminanceValue(const std::string&, int x, int) { return uint16_t(0x3800 + x); }

TEST(Exr, FloatRoundTripIsBitExact) {
    const std::string path = test::TempDir("exr_roundtrip") + "/a.exr";
    const Image img = ExtremeImage();
    WriteExr(path, img);
    const Image back = ReadExr(path);
    ASSERT_EQ(back.width, img.width);
    ASSERT_EQ(back.height, img.height);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(Bits(back.pixels[i][c]), Bits(img.pixels[i][c]))
                << "pixel " << i << " channel " << c << ": " << img.pixels[i];
}

TEST(Exr, VarianceLayerRoundTripsBitExactly) {
    const std::string path = test::TempDir("exr_variance") + "/a.exr";
    Image img = ExtremeImage();
    img.variance.resize(img.pixels.size());
    for (size_t i = 0; i < img.variance.size(); ++i)
        img.variance[i] = RGB(float(i) * 0.25f, 1e-30f * float(i), 7.0f + float(i));
    WriteExr(path, img);
    const Image back = ReadExr(path);
    ASSERT_EQ(back.variance.size(), img.variance.size());
    for (size_t i = 0; i < img.variance.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(Bits(back.variance[i][c]), Bits(img.variance[i][c])) << i;
            EXPECT_EQ(Bits(back.pixels[i][c]), Bits(img.pixels[i][c])) << i;
        }
    // Without a variance plane the file has none, and reads back without one.
    img.variance.clear();
    WriteExr(path, img);
    EXPECT_FALSE(ReadExr(path).HasVariance());
}

TEST(Exr, NanRoundTrips) {
    const std::string path = test::TempDir("exr_nan") + "/a.exr";
    Image img(2, 1);
    img.pixels[0] = RGB(std::numeric_limits<float>::quiet_NaN(), 1, 2);
    WriteExr(path, img);
    EXPECT_TRUE(std::isnan(ReadExr(path).pixels[0].r));
}

TEST(Exr, RowZeroIsTheTopRow) {
    const std::string path = test::TempDir("exr_rows") + "/a.exr";
    Image img(1, 2);
    img.at(0, 0) = RGB(1, 0, 0);
    img.at(0, 1) = RGB(0, 0, 1);
    WriteExr(path, img);
    const Image back = ReadExr(path);
    EXPECT_EQ(back.at(0, 0), RGB(1, 0, 0));
    EXPECT_EQ(back.at(0, 1), RGB(0, 0, 1));
}

TEST(Exr, MetadataRoundTrips) {
    const std::string path = test::TempDir("exr_metadata") + "/a.exr";
    Image img(2, 2);
    img.metadata["integrator"] = "mlt";
    img.metadata["spp"] = "1024";
    img.metadata["empty"] = "";
    img.metadata["note"] = "with spaces, unicode \xc3\xa9 and = signs";
    WriteExr(path, img);
    EXPECT_EQ(ReadExr(path).metadata, img.metadata);
}

TEST(Exr, ReservedOrEmptyMetadataKeyIsInputError) {
    const std::string dir = test::TempDir("exr_reserved");
    for (const char* key : {"compression", "channels", "dataWindow", "type", ""}) {
        Image img(1, 1);
        img.metadata[key] = "x";
        EXPECT_THROW(WriteExr(dir + "/a.exr", img), InputError) << key;
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Exr, ReadsHalfRgbaWithOffsetDataWindow) {
    const std::string path = test::TempDir("exr_half_rgba") + "/rgba.exr";
    std::ofstream(path, std::ios::binary)
        << TinyHalfExr({"A", "B", "G", "R"}, 10, 20, 3, 2, RgbaValue);
    const Image img = ReadExr(path);
    ASSERT_EQ(img.width, 3);
    ASSERT_EQ(img.height, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) {
            const RGB expected(HalfToFloat(RgbaValue("R", x + 10, y + 20)),
                               HalfToFloat(RgbaValue("G", x + 10, y + 20)),
                               HalfToFloat(RgbaValue("B", x + 10, y + 20)));
            EXPECT_EQ(img.at(x, y), expected) << x << " " << y;
        }
    EXPECT_EQ(img.at(0, 0), RGB(0.25f, 0.5f, 1.0f));
    EXPECT_EQ(img.metadata.at("owner"), "tests");
}

TEST(Exr, ReadsLuminanceOnlyAsGrey) {
    const std::string path = test::TempDir("exr_half_y") + "/y.exr";
    std::ofstream(path, std::ios::binary)
        << TinyHalfExr({"Y"}, 0, 0, 4, 1, LuminanceValue);
    const Image img = ReadExr(path);
    ASSERT_EQ(img.width, 4);
    for (int x = 0; x < 4; ++x) {
        const float y = HalfToFloat(LuminanceValue("Y", x, 0));
        EXPECT_NEAR(img.at(x, 0).Luminance(), y, 1e-3f * y) << img.at(x, 0);
        EXPECT_NEAR(img.at(x, 0).r, img.at(x, 0).b, 1e-3f * y) << img.at(x, 0);
    }
}

TEST(Exr, NoColourChannelsIsInputError) {
    const std::string path = test::TempDir("exr_no_rgb") + "/z.exr";
    std::ofstream(path, std::ios::binary)
        << TinyHalfExr({"Z"}, 0, 0, 2, 2, LuminanceValue);
    EXPECT_THROW(ReadExr(path), InputError);
}

TEST(Exr, MissingFileIsInputErrorNamingTheFile) {
    const std::string path = test::TempDir("exr_missing") + "/nope.exr";
    try {
        ReadExr(path);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
}

TEST(Exr, BrokenFileIsInputError) {
    const std::string dir = test::TempDir("exr_broken");
    std::ofstream(dir + "/junk.exr") << "this is not an OpenEXR file";
    EXPECT_THROW(ReadExr(dir + "/junk.exr"), InputError);

    // A valid file cut in half.
    WriteExr(dir + "/full.exr", ExtremeImage());
    const auto size = fs::file_size(dir + "/full.exr");
    fs::copy_file(dir + "/full.exr", dir + "/cut.exr");
    fs::resize_file(dir + "/cut.exr", size / 2);
    EXPECT_THROW(ReadExr(dir + "/cut.exr"), InputError);
    EXPECT_THROW(ReadExr(dir), InputError);
}

TEST(Exr, LeavesNoTempFileAndReplacesTarget) {
    const std::string dir = test::TempDir("exr_atomic");
    const std::string path = dir + "/a.exr";
    WriteExr(path, Image(4, 4));
    std::ifstream oldReader(path, std::ios::binary);
    const std::string oldBytes(std::istreambuf_iterator<char>(oldReader), {});
    oldReader.clear();
    oldReader.seekg(0);

    Image second(3, 2);
    second.pixels.assign(6, RGB(0.25f, 0.5f, 2.0f));
    WriteExr(path, second);
    const Image back = ReadExr(path);
    EXPECT_EQ(back.width, 3);
    EXPECT_EQ(back.pixels[5], RGB(0.25f, 0.5f, 2.0f));
    // The reader opened before the second write still sees the whole first file.
    const std::string seen(std::istreambuf_iterator<char>(oldReader), {});
    EXPECT_EQ(seen, oldBytes);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(Exr, UnwritableTargetIsInputErrorAndKeepsNoFile) {
    const std::string dir = test::TempDir("exr_unwritable");
    EXPECT_THROW(WriteExr(dir + "/missing/a.exr", Image(1, 1)), InputError);
    fs::create_directory(dir + "/sub");
    EXPECT_THROW(WriteExr(dir + "/sub", Image(1, 1)), InputError);  // a folder
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    EXPECT_TRUE(fs::is_empty(dir + "/sub"));
}

}  // namespace
}  // namespace mlt
