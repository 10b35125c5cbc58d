#include "support/block_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace mlt::test {

int BlockCount(int width, int height) {
    return ((width + kBlock - 1) / kBlock) * ((height + kBlock - 1) / kBlock);
}

std::vector<double> BlockMeans(const Image& img) {
    const int bx = (img.width + kBlock - 1) / kBlock;
    const size_t n = size_t(BlockCount(img.width, img.height));
    std::vector<double> sum(n, 0), count(n, 0);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            size_t b = size_t((y / kBlock) * bx + x / kBlock);
            sum[b] += img.at(x, y).Luminance();
            count[b] += 1;
        }
    for (size_t b = 0; b < n; ++b) sum[b] /= count[b];
    return sum;
}

double LuminanceShare(const Image& img,
                      const std::function<bool(int x, int y)>& inRegion) {
    double part = 0, total = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            double l = img.at(x, y).Luminance();
            total += l;
            if (inRegion(x, y)) part += l;
        }
    return total > 0 ? part / total : 0;
}

double CentreShare(const Image& img) {
    return LuminanceShare(img, [&](int x, int y) {
        return 4 * x >= img.width && 4 * x < 3 * img.width && 4 * y >= img.height &&
               4 * y < 3 * img.height;
    });
}

int AgreementComparisons(int width, int height, bool image) {
    return BlockCount(width, height) + 1 + (image ? 1 : 0);
}

void RunSamples::Add(const mlt::Image& img) {
    centre.push_back(CentreShare(img));
    double total = 0;
    for (const RGB& p : img.pixels) total += p.Luminance();
    image.push_back(total / double(img.pixels.size()));
    std::vector<double> b = BlockMeans(img);
    if (blocks.empty()) blocks.resize(b.size());
    for (size_t i = 0; i < b.size(); ++i) blocks[i].push_back(b[i]);
}

RunSamples Samples(const std::vector<mlt::Image>& images) {
    RunSamples s;
    for (const mlt::Image& img : images) s.Add(img);
    return s;
}

TStat ExpectAgreement(const RunSamples& test, const RunSamples& ref, Family& family,
                      const std::string& label, bool image) {
    if (image) {
        SampleMean a = test.Image(), b = ref.Image();
        TStat t = Welch(a, b);
        std::printf(
            "%-28s image mean %.5f +- %.5f vs %.5f +- %.5f (%d, %d runs): %+.2f%%, "
            "t %+.2f (critical %.2f)\n",
            label.c_str(), a.mean, a.stdErr, b.mean, b.stdErr, a.n, b.n,
            100 * (a.mean / b.mean - 1), t.t, family.Critical(t.dof));
        EXPECT_TRUE(family.Check(t)) << label << " image mean " << a.mean << " vs "
                                     << b.mean << ": " << family.Describe(t);
    }
    TStat worst;
    int worstBlock = -1;
    for (size_t i = 0; i < test.blocks.size(); ++i) {
        TStat t = Welch(test.Block(i), ref.Block(i));
        if (worstBlock < 0 || std::abs(t.t) > std::abs(worst.t))
            worst = t, worstBlock = int(i);
        EXPECT_TRUE(family.Check(t))
            << label << " block " << i << ": " << test.Block(i).mean << " vs "
            << ref.Block(i).mean << ": " << family.Describe(t);
    }
    TStat c = Welch(MeanOf(test.centre), MeanOf(ref.centre));
    EXPECT_TRUE(family.Check(c))
        << label << " centre share " << MeanOf(test.centre).mean << " vs "
        << MeanOf(ref.centre).mean << ": " << family.Describe(c);
    std::printf("%-28s centre share %.4f vs %.4f, t %+.2f\n", label.c_str(),
                MeanOf(test.centre).mean, MeanOf(ref.centre).mean, c.t);
    std::printf("%-28s worst of %zu blocks: %d at t %+.2f (%.1f dof, critical %.2f)\n",
                label.c_str(), test.blocks.size(), worstBlock, worst.t, worst.dof,
                family.Critical(worst.dof));
    return worst;
}

}  // namespace mlt::test
