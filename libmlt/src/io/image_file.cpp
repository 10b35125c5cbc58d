#include "mlt/io/image_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "mlt/core/error.h"
#include "mlt/io/exr.h"

namespace mlt {

ImageFormat FormatFromPath(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".exr") return ImageFormat::Exr;
    if (ext == ".png") return ImageFormat::Png;
    throw InputError(path, "", "unknown image format (expected .exr or .png)");
}

Image ReadImage(const std::string& path) {
    return FormatFromPath(path) == ImageFormat::Exr ? ReadExr(path) : ReadPng(path);
}

void WriteImage(const std::string& path, const Image& img, const PngOptions& pngOptions) {
    if (FormatFromPath(path) == ImageFormat::Exr)
        WriteExr(path, img);
    else
        WritePng(path, img, pngOptions);
}

}  // namespace mlt
