#pragma once
/// 8-bit sRGB PNG output (and input) of a linear Image. libpng is used only in
/// src/io/png.cpp.

#include <cstdint>
#include <ostream>
#include <string>

#include "mlt/core/image.h"

namespace mlt {

/// How linear radiance (after exposure) is brought into [0, 1] before the sRGB OETF.
enum class ToneMap {
    /// Clamp each channel to [0, 1]: a linear 0.5 becomes sRGB code 188.
    Clamp,
    /// Reinhard et al. 2002, eq. 3, on Rec.709 luminance: the colour is scaled by
    /// (L / (1 + L)) / L, keeping its hue, then clamped.
    ReinhardLuminance,
};

/// Display options for WritePng.
struct PngOptions {
    float exposureStops = 0;  ///< the image is scaled by 2^exposureStops first
    ToneMap toneMap = ToneMap::Clamp;
};

std::ostream& operator<<(std::ostream& os, ToneMap t);
std::ostream& operator<<(std::ostream& os, const PngOptions& o);

/// sRGB OETF (IEC 61966-2-1) of a display-linear value, clamped to [0, 1], as an 8-bit
/// code rounded to nearest. NaN gives 0. Pure, thread-safe.
std::uint8_t LinearToSrgb8(float linear);

/// Inverse of LinearToSrgb8 on codes: LinearToSrgb8(Srgb8ToLinear(c)) == c for all c.
float Srgb8ToLinear(std::uint8_t code);

/// The display RGB in [0, 1] of one linear pixel: exposure, then the tone map. A pixel
/// with any NaN or infinite channel (before or after exposure) becomes black.
RGB ToneMapPixel(const RGB& linear, const PngOptions& options);

/// Writes `img` as an 8-bit RGB PNG (sRGB chunk set): ToneMapPixel, then
/// LinearToSrgb8 per channel. Metadata is not stored. Atomic (see atomic_file.h).
/// Precondition: pixels.size() == width * height, both > 0 (MLT_CHECK).
/// Throws InputError(path, ...) when the file cannot be written, or with field
/// "exposure" when exposureStops is not finite.
void WritePng(const std::string& path, const Image& img, const PngOptions& options);

/// WritePng with the clamp tone map and the given exposure.
void WritePng(const std::string& path, const Image& img, float exposureStops = 0);

/// Reads any PNG (grey, palette, 16-bit and alpha are converted by libpng to 8-bit
/// sRGB, alpha composited onto black) and decodes it to linear with Srgb8ToLinear.
/// Throws InputError(path, "", ...) when the file is missing or not a valid PNG.
Image ReadPng(const std::string& path);

}  // namespace mlt
