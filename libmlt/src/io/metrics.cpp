#include "mlt/io/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mlt/core/error.h"

namespace mlt {

namespace {

bool HasNan(const RGB& c) {
    return std::isnan(c.r) || std::isnan(c.g) || std::isnan(c.b);
}
bool HasInf(const RGB& c) {
    return std::isinf(c.r) || std::isinf(c.g) || std::isinf(c.b);
}

RGB Min(const RGB& a, const RGB& b) {
    return {std::min(a.r, b.r), std::min(a.g, b.g), std::min(a.b, b.b)};
}
RGB Max(const RGB& a, const RGB& b) {
    return {std::max(a.r, b.r), std::max(a.g, b.g), std::max(a.b, b.b)};
}

double ChannelValue(const RGB& c, int channel) {
    return channel == kLuminanceChannel ? double(c.Luminance()) : double(c[channel]);
}

void PrintRgb(std::ostream& os, const RGB& c) { os << c.r << " " << c.g << " " << c.b; }

}  // namespace

ImageStats ComputeStats(const Image& img) {
    ImageStats s;
    s.pixelCount = img.pixels.size();
    double sum[3] = {0, 0, 0};
    const float inf = std::numeric_limits<float>::infinity();
    RGB lo(inf), hi(-inf);
    for (const RGB& p : img.pixels) {
        s.nanCount += HasNan(p);
        s.infCount += HasInf(p);
        if (!p.IsFinite()) continue;
        ++s.finiteCount;
        for (int c = 0; c < 3; ++c) sum[c] += p[c];
        lo = Min(lo, p);
        hi = Max(hi, p);
    }
    if (s.finiteCount == 0) return s;
    const double n = double(s.finiteCount);
    s.mean = RGB(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
    s.min = lo;
    s.max = hi;
    return s;
}

void RequireSameSize(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height)
        throw InputError("", "",
                         "image sizes differ: " + std::to_string(a.width) + "x" +
                             std::to_string(a.height) + " vs " + std::to_string(b.width) +
                             "x" + std::to_string(b.height));
}

ImageDiff CompareImages(const Image& a, const Image& b) {
    RequireSameSize(a, b);
    MLT_CHECK(a.pixels.size() == b.pixels.size());
    ImageDiff d;
    d.pixelCount = a.pixels.size();
    double sumSq = 0, sumRel = 0, sumA = 0, sumB = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const RGB& pa = a.pixels[i];
        const RGB& pb = b.pixels[i];
        d.nonFiniteCount += !(pa.IsFinite() && pb.IsFinite());
        for (int c = 0; c < 3; ++c) {
            const double va = pa[c], vb = pb[c], e = va - vb;
            sumSq += e * e;
            sumRel += e * e / (vb * vb + kRelMseEpsilon);
            sumA += va;
            sumB += vb;
            if (std::isfinite(e)) d.maxAbsDiff = std::max(d.maxAbsDiff, std::abs(e));
        }
    }
    if (d.pixelCount == 0) return d;
    const double n = 3.0 * double(d.pixelCount);
    d.rmse = std::sqrt(sumSq / n);
    d.relRmse = d.rmse / (sumB / n);
    d.relMse = sumRel / n;
    d.meanDiff = sumA / n - sumB / n;
    return d;
}

std::optional<ErrorEstimate> EstimateError(const Image& img) {
    return EstimateError(img.pixels, img.variance);
}

std::optional<ErrorEstimate> EstimateError(const std::vector<RGB>& pixels,
                                           const std::vector<RGB>& variance) {
    if (variance.empty() || pixels.empty()) return std::nullopt;
    MLT_CHECK(variance.size() == pixels.size());
    double sumVar = 0, sumRel = 0, sum = 0;
    for (size_t i = 0; i < pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            const double v = variance[i][c], x = pixels[i][c];
            sumVar += v;
            sumRel += v / (x * x + kRelMseEpsilon);
            sum += x;
        }
    }
    const double n = 3.0 * double(pixels.size());
    return ErrorEstimate{std::sqrt(sumVar / n) / (sum / n), sumRel / n};
}

std::vector<double> BlockMeans(const Image& img, int block, int channel) {
    MLT_CHECK(block > 0);
    MLT_CHECK(channel >= kLuminanceChannel && channel <= 2);
    const int bx = (img.width + block - 1) / block, by = (img.height + block - 1) / block;
    std::vector<double> sums(size_t(bx) * size_t(by), 0.0);
    std::vector<size_t> counts(sums.size(), 0);
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            const size_t k = size_t(y / block) * bx + size_t(x / block);
            sums[k] += ChannelValue(img.at(x, y), channel);
            ++counts[k];
        }
    }
    for (size_t k = 0; k < sums.size(); ++k) sums[k] /= double(counts[k]);
    return sums;
}

std::ostream& operator<<(std::ostream& os, const ImageStats& s) {
    os << "ImageStats(mean=";
    PrintRgb(os, s.mean);
    os << ", min=";
    PrintRgb(os, s.min);
    os << ", max=";
    PrintRgb(os, s.max);
    return os << ", nan=" << s.nanCount << ", inf=" << s.infCount
              << ", finite=" << s.finiteCount << ", pixels=" << s.pixelCount << ")";
}

std::ostream& operator<<(std::ostream& os, const ImageDiff& d) {
    return os << "ImageDiff(rmse=" << d.rmse << ", relRmse=" << d.relRmse
              << ", relMse=" << d.relMse << ", meanDiff=" << d.meanDiff
              << ", maxAbsDiff=" << d.maxAbsDiff << ", nonFinite=" << d.nonFiniteCount
              << ", pixels=" << d.pixelCount << ")";
}

}  // namespace mlt
