#pragma once
/// OpenEXR input and output of an Image. OpenEXR itself is used only in src/io/exr.cpp.

#include <string>

#include "mlt/core/image.h"

namespace mlt {

/// Writes `img` as a scanline EXR with 32-bit FLOAT R, G, B channels (and, when the
/// image has a variance plane, variance.R, variance.G, variance.B: the layer
/// "variance") and ZIP compression (lossless: every float, NaN payloads included,
/// reads back bit-exactly).
/// Each metadata entry becomes a string attribute of the header. Atomic (see
/// atomic_file.h): on failure the target is left as it was.
/// Precondition: width, height > 0, pixels.size() == width * height, and variance
/// empty or as large (MLT_CHECK).
/// Throws InputError(path, ...) when the file cannot be written or a metadata key is
/// empty or collides with a structural EXR attribute ("channels", "compression", ...).
void WriteExr(const std::string& path, const Image& img);

/// Reads the first part of an EXR (scanline or tiled, half, float or uint channels)
/// with R, G, B channels (and the variance layer when it has all three; alpha and
/// other channels ignored), or a luminance (Y, RY, BY) image, converted to RGB. The data
/// window becomes the image; every string attribute of the header except the structural
/// ones goes to `metadata`. Throws InputError(path, "", ...) when the file is missing,
/// unreadable or has no colour channels.
Image ReadExr(const std::string& path);

}  // namespace mlt
