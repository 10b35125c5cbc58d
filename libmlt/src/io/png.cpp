// The only translation unit that includes libpng. It uses the simplified API
// (png_image), which reports errors by return value instead of longjmp.
#include "mlt/io/png.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include "mlt/core/error.h"
#include "mlt/io/atomic_file.h"

namespace mlt {

namespace {

/// sRGB OETF on [0, 1] (IEC 61966-2-1).
float SrgbEncode(float v) {
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

/// sRGB EOTF on [0, 1], the inverse of SrgbEncode.
float SrgbDecode(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

RGB ApplyToneMap(const RGB& c, ToneMap toneMap) {
    RGB out = c;
    if (toneMap == ToneMap::ReinhardLuminance) {
        const float lum = c.Luminance();
        if (lum > 0) out = c * (1.0f / (1.0f + lum));
    }
    return {std::clamp(out.r, 0.0f, 1.0f), std::clamp(out.g, 0.0f, 1.0f),
            std::clamp(out.b, 0.0f, 1.0f)};
}

std::vector<png_byte> EncodePixels(const Image& img, const PngOptions& options) {
    std::vector<png_byte> bytes(img.pixels.size() * 3);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        const RGB display = ToneMapPixel(img.pixels[i], options);
        for (int c = 0; c < 3; ++c) bytes[3 * i + c] = LinearToSrgb8(display[c]);
    }
    return bytes;
}

png_image MakePngImage(int width, int height) {
    png_image image;
    std::memset(&image, 0, sizeof(image));
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(width);
    image.height = png_uint_32(height);
    image.format = PNG_FORMAT_RGB;
    return image;
}

}  // namespace

std::ostream& operator<<(std::ostream& os, ToneMap t) {
    return os << (t == ToneMap::Clamp ? "clamp" : "reinhard");
}

std::ostream& operator<<(std::ostream& os, const PngOptions& o) {
    return os << "PngOptions(exposureStops=" << o.exposureStops
              << ", toneMap=" << o.toneMap << ")";
}

std::uint8_t LinearToSrgb8(float linear) {
    if (!(linear > 0)) return 0;  // also NaN
    if (linear >= 1) return 255;
    return std::uint8_t(std::lround(SrgbEncode(linear) * 255.0f));
}

float Srgb8ToLinear(std::uint8_t code) { return SrgbDecode(code / 255.0f); }

RGB ToneMapPixel(const RGB& linear, const PngOptions& options) {
    const RGB exposed = linear * std::exp2(options.exposureStops);
    if (!exposed.IsFinite()) return RGB(0.0f);
    return ApplyToneMap(exposed, options.toneMap);
}

void WritePng(const std::string& path, const Image& img, const PngOptions& options) {
    MLT_CHECK(img.width > 0 && img.height > 0);
    MLT_CHECK(img.pixels.size() == size_t(img.width) * size_t(img.height));
    if (!std::isfinite(options.exposureStops))
        throw InputError(path, "exposure", "not a finite number of stops");
    const std::vector<png_byte> bytes = EncodePixels(img, options);
    WriteFileAtomically(path, [&](const std::string& tmp) {
        png_image image = MakePngImage(img.width, img.height);
        if (!png_image_write_to_file(&image, tmp.c_str(), 0, bytes.data(), 0, nullptr))
            throw InputError(path, "", std::string("cannot write PNG: ") + image.message);
    });
}

void WritePng(const std::string& path, const Image& img, float exposureStops) {
    PngOptions options;
    options.exposureStops = exposureStops;
    WritePng(path, img, options);
}

Image ReadPng(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(
            path, "",
            std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
    png_image image = MakePngImage(0, 0);
    if (!png_image_begin_read_from_file(&image, path.c_str()))
        throw InputError(path, "", std::string("cannot read PNG: ") + image.message);
    image.format = PNG_FORMAT_RGB;
    std::vector<png_byte> bytes(PNG_IMAGE_SIZE(image), 0);  // zero: alpha onto black
    if (!png_image_finish_read(&image, nullptr, bytes.data(), 0, nullptr)) {
        png_image_free(&image);
        throw InputError(path, "", std::string("cannot read PNG: ") + image.message);
    }
    Image img(int(image.width), int(image.height));
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = RGB(Srgb8ToLinear(bytes[3 * i]), Srgb8ToLinear(bytes[3 * i + 1]),
                            Srgb8ToLinear(bytes[3 * i + 2]));
    return img;
}

}  // namespace mlt
