// mlt-imgtool: statistics, comparison and conversion of the renderer's images.
// Exit codes: 0 success, 1 bad input or usage (one line on stderr), 2 internal error;
// `check` also exits 1 when the images differ beyond their noise.

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <iostream>
#include <string>

#include "mlt/core/error.h"
#include "mlt/io/image_check.h"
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

void PrintStats(const std::string& path, bool metadata) {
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
    if (std::optional<mlt::ErrorEstimate> e = mlt::EstimateError(img))
        std::cout << "est_rel_rmse: " << Num(e->relRmse) << "\n"
                  << "est_rel_mse: " << Num(e->relMse) << "\n";
    if (metadata)
        for (const auto& [key, value] : img.metadata)
            std::cout << "meta " << key << ": " << value << "\n";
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
              << "rel_rmse: " << Num(d.relRmse) << "\n"
              << "rel_mse: " << Num(d.relMse) << "\n"
              << "mean_diff: " << Num(d.meanDiff) << "\n"
              << "max_abs_diff: " << Num(d.maxAbsDiff) << "\n"
              << "non_finite_pixels: " << d.nonFiniteCount << "\n"
              << "pixels: " << d.pixelCount << "\n";
}

const char* const kChannel[] = {"R", "G", "B"};

/// Prints the verdict and the worst tiles; writes the heat map; true when they agree.
bool Check(const std::string& pathA, const std::string& pathB,
           const mlt::ImageCheckOptions& options, const std::string& heatmap) {
    const mlt::Image a = mlt::ReadImage(pathA), b = mlt::ReadImage(pathB);
    mlt::ImageCheck c;
    try {
        c = mlt::CheckImages(a, b, options);
    } catch (const mlt::InputError& e) {
        throw mlt::InputError(pathA, "", e.message() + " (" + pathB + ")");
    }
    std::cout << "verdict: " << (c.agree ? "agree" : "differ") << "\n"
              << "comparisons: " << c.comparisons << "\n"
              << "alpha: " << Num(options.alpha) << "\n"
              << "critical_z: " << Num(c.critical) << "\n"
              << "failed: " << c.failed << "\n";
    for (const mlt::TileZ& t : c.worst)
        std::cout << "tile: x " << t.x0 << " y " << t.y0 << " channel "
                  << kChannel[t.channel] << " z " << Num(t.z) << " test " << Num(t.meanA)
                  << " reference " << Num(t.meanB) << "\n";
    if (!heatmap.empty())
        mlt::WriteImage(heatmap, mlt::CheckHeatMap(c, a.width, a.height, options.block),
                        mlt::PngOptions());
    return c.agree;
}

void Convert(const std::string& in, const std::string& out,
             const mlt::PngOptions& options) {
    mlt::ImageFormat outFormat = mlt::FormatFromPath(out);
    mlt::Image img = mlt::ReadImage(in);
    if (outFormat == mlt::ImageFormat::Exr) {
        const float scale = std::exp2(options.exposureStops);
        for (mlt::RGB& p : img.pixels) p *= scale;
        for (mlt::RGB& v : img.variance) v *= scale * scale;
    }
    mlt::WriteImage(out, img, options);
}

struct Options {
    std::string statsImage, diffA, diffB, convertIn, convertOut;
    std::string checkA, checkB, heatmap;
    mlt::ImageCheckOptions check;
    std::string toneMap = "clamp";
    mlt::PngOptions png;
    bool metadata = false;
};

void AddCommands(CLI::App& app, Options& o) {
    CLI::App* stats = app.add_subcommand(
        "stats",
        "Print size, per-channel mean/min/max over finite pixels and the counts "
        "of pixels with a NaN or an infinite channel, one 'key: value' a line.");
    stats->add_option("IMG", o.statsImage, "image (.exr or .png)")->required();
    stats->add_flag("--metadata", o.metadata,
                    "also the EXR's metadata, one 'meta key: value' a line");

    CLI::App* diff = app.add_subcommand(
        "diff",
        "Compare A with the reference B: rmse, rel_mse = mean((a-b)^2 / (b^2 + "
        "0.01)), mean_diff = mean(A) - mean(B), max_abs_diff, non_finite_pixels.");
    diff->add_option("A", o.diffA, "test image (.exr or .png)")->required();
    diff->add_option("B", o.diffB, "reference image (.exr or .png)")->required();

    CLI::App* check = app.add_subcommand(
        "check",
        "Decide from the two images' variance layers whether TEST differs from "
        "REFERENCE beyond noise: a z-test per tile and channel, Sidak across them, "
        "so that two unbiased renders of one scene differ with probability alpha. "
        "Prints the verdict and the worst tiles; exit 0 when they agree, 1 when they "
        "differ (or on bad input, with a one-line error).");
    check->add_option("TEST", o.checkA, "test image (.exr with a variance layer)")
        ->required();
    check->add_option("REFERENCE", o.checkB, "reference image (.exr, variance layer)")
        ->required();
    check->add_option("--block", o.check.block, "tile size in pixels (default 16)")
        ->check(CLI::Range(1, 1 << 20));
    check
        ->add_option("--alpha", o.check.alpha,
                     "false-alarm rate for the whole image (default 1e-3)")
        ->check(CLI::Range(1e-300, 0.5));
    check->add_option(
        "--heatmap", o.heatmap,
        "write a PNG of the tiles' |z| (grey within the noise, red beyond)");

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
    if (app.got_subcommand("stats")) PrintStats(o.statsImage, o.metadata);
    if (app.got_subcommand("diff")) PrintDiff(o.diffA, o.diffB);
    if (app.got_subcommand("check") && !Check(o.checkA, o.checkB, o.check, o.heatmap))
        return 1;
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
