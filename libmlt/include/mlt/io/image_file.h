#pragma once
/// Image files by extension: ".exr" (exr.h) or ".png" (png.h), case-insensitive.

#include <string>

#include "mlt/core/image.h"
#include "mlt/io/png.h"

namespace mlt {

/// The formats ReadImage and WriteImage know.
enum class ImageFormat { Exr, Png };

/// The format named by the extension of `path`.
/// Throws InputError(path, "", ...) for any other extension.
ImageFormat FormatFromPath(const std::string& path);

/// ReadExr or ReadPng, chosen by the extension. Throws InputError as they do.
Image ReadImage(const std::string& path);

/// WriteExr (linear floats, `pngOptions` ignored) or WritePng (with `pngOptions`),
/// chosen by the extension. Atomic. Throws InputError as they do.
void WriteImage(const std::string& path, const Image& img,
                const PngOptions& pngOptions = PngOptions());

}  // namespace mlt
