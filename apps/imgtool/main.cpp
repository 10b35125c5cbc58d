// mlt-imgtool: statistics, comparison and conversion of the renderer's images.
// Exit codes: 0 success, 1 bad input or usage (one line on stderr), 2 internal error.

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <iostream>
#include <string>

#include "mlt/core/error.h"
#include "mlt/io/image_file.h"
#include "mlt/io/metrics.h"

namespace {

/// The shortest decimal text that reads back as the same value.
template <typename T>
std::string Num(T v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof(buf), v);
    return std::string(buf, res.ptr);
}

std::string Rgb(const mlt::RGB& c) { return Num(c.r) + " " + Num(c.g) + " " + Num(c.b); }

void PrintStats(const std::string& path) {
    const mlt::Image img = mlt::ReadImage(path);
    const mlt::ImageStats s = mlt::ComputeStats(img);
    std::cout << "size: " << img.width << " " << img.height << "\n"
              << "pixels: " << s.pixelCount << "\n"
              << "mean: " << Rgb(s.mean) << "\n"
              << "min: " << Rgb(s.min) << "\n"
              << "max: " << Rgb(s.max) << "\n"
              << "nan_pixels: " << s.nanCount << "\n"
              << "inf_pixels: " << s.infCount << "\n"
              << "finite_pixels: " << s.finiteCount << "\n";
}

void PrintDiff(const std::string& pathA, const std::string& pathB) {
    const mlt::Image a = mlt::ReadImage(pathA), b = mlt::ReadImage(pathB);
    mlt::ImageDiff d;
    try {
        d = mlt::CompareImages(a, b);
    } catch (const mlt::InputError& e) {
        throw mlt::InputError(pathA, "", e.message() + " (" + pathB + ")");
    }
    std::cout << "rmse: " << Num(d.rmse) << "\n"
              << "rel_mse: " << Num(d.relMse) << "\n"
              << "mean_diff: " << Num(d.meanDiff) << "\n"
              << "max_abs_diff: " << Num(d.maxAbsDiff) << "\n"
              << "non_finite_pixels: " << d.nonFiniteCount << "\n"
              << "pixels: " << d.pixelCount << "\n";
}

void Convert(const std::string& in, const std::string& out,
             const mlt::PngOptions& options) {
    mlt::ImageFormat outFormat = mlt::FormatFromPath(out);
    mlt::Image img = mlt::ReadImage(in);
    if (outFormat == mlt::ImageFormat::Exr) {
        for (mlt::RGB& p : img.pixels) p *= std::exp2(options.exposureStops);
    }
    mlt::WriteImage(out, img, options);
}

struct Options {
    std::string statsImage, diffA, diffB, convertIn, convertOut;
    std::string toneMap = "clamp";
    mlt::PngOptions png;
};

void AddCommands(CLI::App& app, Options& o) {
    CLI::App* stats = app.add_subcommand(
        "stats",
        "Print size, per-channel mean/min/max over finite pixels and the counts "
        "of pixels with a NaN or an infinite channel, one 'key: value' a line.");
    stats->add_option("IMG", o.statsImage, "image (.exr or .png)")->required();

    CLI::App* diff = app.add_subcommand(
        "diff",
        "Compare A with the reference B: rmse, rel_mse = mean((a-b)^2 / (b^2 + "
        "0.01)), mean_diff = mean(A) - mean(B), max_abs_diff, non_finite_pixels.");
    diff->add_option("A", o.diffA, "test image (.exr or .png)")->required();
    diff->add_option("B", o.diffB, "reference image (.exr or .png)")->required();

    CLI::App* convert = app.add_subcommand(
        "convert",
        "Convert between .exr and .png. PNG output: scale by 2^exposure, tone "
        "map, sRGB, 8 bits; NaN/Inf pixels become black. EXR output: 32-bit "
        "float RGB scaled by 2^exposure, metadata kept.");
    convert->add_option("IN", o.convertIn, "input image (.exr or .png)")->required();
    convert->add_option("OUT", o.convertOut, "output image (.exr or .png)")->required();
    convert->add_option("--exposure", o.png.exposureStops,
                        "exposure in stops (default 0)");
    convert
        ->add_option("--tonemap", o.toneMap,
                     "PNG tone map: clamp (default; each channel clamped to [0, 1]) or "
                     "reinhard (colour scaled by 1/(1+L), L the Rec.709 luminance)")
        ->transform(CLI::IsMember({"clamp", "reinhard"}, CLI::ignore_case));
    app.require_subcommand(1);
}

int Run(CLI::App& app, const Options& o) {
    if (app.got_subcommand("stats")) PrintStats(o.statsImage);
    if (app.got_subcommand("diff")) PrintDiff(o.diffA, o.diffB);
    if (app.got_subcommand("convert")) {
        mlt::PngOptions png = o.png;
        png.toneMap = o.toneMap == "reinhard" ? mlt::ToneMap::ReinhardLuminance
                                              : mlt::ToneMap::Clamp;
        Convert(o.convertIn, o.convertOut, png);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app(
        "mlt-imgtool: statistics, comparison and conversion of images.\n"
        "Errors print one line 'mlt-imgtool: <file>: <message>' on stderr and "
        "exit with code 1 (2 for an internal error); no output file is left.");
    app.name("mlt-imgtool");
    Options options;
    AddCommands(app, options);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "mlt-imgtool: " << e.what() << " (see --help)\n";
        return 1;
    }
    try {
        return Run(app, options);
    } catch (const mlt::InputError& e) {
        std::cerr << "mlt-imgtool: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "mlt-imgtool: internal error: " << e.what() << "\n";
        return 2;
    }
}
