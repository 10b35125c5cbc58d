#include "support/block_stats.h"

#include "support/mlt_scenes.h"

namespace mlt::test {

std::vector<double> BlockMeans(const Image& img) {
    const int bx = (img.width + kBlock - 1) / kBlock, by = (img.height + kBlock - 1) / kBlock;
    std::vector<double> sum(size_t(bx * by), 0), count(size_t(bx * by), 0);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            size_t b = size_t((y / kBlock) * bx + x / kBlock);
            sum[b] += img.at(x, y).Luminance();
            count[b] += 1;
        }
    for (size_t b = 0; b < sum.size(); ++b) sum[b] /= count[b];
    return sum;
}

RunStats Runs(const std::vector<Image>& images) {
    RunStats st;
    std::vector<double> means;
    std::vector<std::vector<double>> blocks;
    for (const Image& img : images) {
        means.push_back(MeanOverPixels(img).mean);
        std::vector<double> b = BlockMeans(img);
        if (blocks.empty()) blocks.resize(b.size());
        for (size_t i = 0; i < b.size(); ++i) blocks[i].push_back(b[i]);
    }
    st.image = MeanOfRuns(means);
    for (const std::vector<double>& b : blocks) st.blocks.push_back(MeanOfRuns(b));
    return st;
}

}  // namespace mlt::test
