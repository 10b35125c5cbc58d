// The only translation unit that includes OpenEXR and Imath.
#include "mlt/io/exr.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>

#include <cstddef>
#include <filesystem>
#include <set>

#include "mlt/core/error.h"
#include "mlt/io/atomic_file.h"

namespace mlt {

static_assert(sizeof(RGB) == 3 * sizeof(float), "RGB must be three packed floats");

namespace {

/// String attributes that describe the file's structure rather than the image.
bool IsStructuralAttribute(const std::string& name) {
    static const std::set<std::string> names = {"type",  "name", "version",  "chunkCount",
                                                "tiles", "view", "multiView"};
    return names.count(name) > 0;
}

const char* const kColour[] = {"R", "G", "B"};
const char* const kVariance[] = {"variance.R", "variance.G", "variance.B"};

/// The three channels `names` of `plane` (RGB, row-major) as slices of `fb`.
void InsertPlane(Imf::FrameBuffer* fb, const char* const (&names)[3], RGB* plane,
                 const Imath::Box2i& dw, int width) {
    char* base = reinterpret_cast<char*>(plane);
    const size_t xStride = sizeof(RGB), yStride = xStride * size_t(width);
    for (int c = 0; c < 3; ++c)
        fb->insert(names[c], Imf::Slice::Make(Imf::FLOAT, base + c * sizeof(float), dw,
                                              xStride, yStride));
}

Imf::Header MakeHeader(const std::string& path, const Image& img) {
    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const char* c : kColour) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    if (img.HasVariance())
        for (const char* c : kVariance)
            header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    for (const auto& [key, value] : img.metadata) {
        if (key.empty()) throw InputError(path, "metadata", "empty attribute name");
        if (header.find(key) != header.end() || IsStructuralAttribute(key))
            throw InputError(path, "metadata/" + key, "reserved OpenEXR attribute name");
        header.insert(key, Imf::StringAttribute(value));
    }
    return header;
}

void WriteExrFile(const std::string& file, const Imf::Header& header, const Image& img) {
    const Imath::Box2i dw = header.dataWindow();
    Imf::FrameBuffer fb;
    InsertPlane(&fb, kColour, const_cast<RGB*>(img.pixels.data()), dw, img.width);
    if (img.HasVariance())
        InsertPlane(&fb, kVariance, const_cast<RGB*>(img.variance.data()), dw, img.width);
    Imf::OutputFile out(file.c_str(), header, Imf::globalThreadCount());
    out.setFrameBuffer(fb);
    out.writePixels(img.height);
}

void ReadMetadata(const Imf::Header& header, Image& img) {
    for (auto it = header.begin(); it != header.end(); ++it) {
        const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute());
        if (s && !IsStructuralAttribute(it.name())) img.metadata[it.name()] = s->value();
    }
}

bool HasChannel(const Imf::ChannelList& channels, const char* name) {
    const Imf::Channel* c = channels.findChannel(name);
    return c && c->xSampling == 1 && c->ySampling == 1;
}

/// R, G, B channels of any pixel type, converted to float by the library, and the
/// variance layer when the file has all of it.
void ReadRgbChannels(Imf::InputFile& in, Image& img) {
    const Imath::Box2i dw = in.header().dataWindow();
    Imf::FrameBuffer fb;
    InsertPlane(&fb, kColour, img.pixels.data(), dw, img.width);
    const Imf::ChannelList& channels = in.header().channels();
    if (HasChannel(channels, kVariance[0]) && HasChannel(channels, kVariance[1]) &&
        HasChannel(channels, kVariance[2])) {
        img.variance.resize(img.pixels.size());
        InsertPlane(&fb, kVariance, img.variance.data(), dw, img.width);
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
}

/// Luminance or luminance/chroma files: the RGBA interface converts them (in half).
void ReadLuminanceChroma(const std::string& path, Image& img) {
    Imf::RgbaInputFile in(path.c_str(), Imf::globalThreadCount());
    const Imath::Box2i dw = in.dataWindow();
    std::vector<Imf::Rgba> rgba(img.pixels.size());
    const std::ptrdiff_t origin = std::ptrdiff_t(dw.min.y) * img.width + dw.min.x;
    in.setFrameBuffer(rgba.data() - origin, 1, size_t(img.width));
    in.readPixels(dw.min.y, dw.max.y);
    for (size_t i = 0; i < rgba.size(); ++i)
        img.pixels[i] = RGB(float(rgba[i].r), float(rgba[i].g), float(rgba[i].b));
}

Image ReadExrFile(const std::string& path) {
    Imf::InputFile in(path.c_str(), Imf::globalThreadCount());
    const Imath::Box2i dw = in.header().dataWindow();
    Image img(dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1);
    ReadMetadata(in.header(), img);
    const Imf::ChannelList& channels = in.header().channels();
    if (HasChannel(channels, "R") && HasChannel(channels, "G") &&
        HasChannel(channels, "B"))
        ReadRgbChannels(in, img);
    else if (channels.findChannel("Y"))
        ReadLuminanceChroma(path, img);
    else
        throw InputError(path, "", "no R, G, B (or Y) channels at full resolution");
    return img;
}

}  // namespace

void WriteExr(const std::string& path, const Image& img) {
    MLT_CHECK(img.width > 0 && img.height > 0);
    MLT_CHECK(img.pixels.size() == size_t(img.width) * size_t(img.height));
    MLT_CHECK(img.variance.empty() || img.variance.size() == img.pixels.size());
    const Imf::Header header = MakeHeader(path, img);
    WriteFileAtomically(path, [&](const std::string& tmp) {
        try {
            WriteExrFile(tmp, header, img);
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& e) {
            throw InputError(path, "", std::string("cannot write OpenEXR: ") + e.what());
        }
    });
}

Image ReadExr(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path, "", "no such file");
    if (std::filesystem::is_directory(path, ec))
        throw InputError(path, "", "is a folder, not an OpenEXR file");
    try {
        return ReadExrFile(path);
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(path, "", std::string("cannot read OpenEXR: ") + e.what());
    }
}

}  // namespace mlt
