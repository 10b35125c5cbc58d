#include "mlt/scene/film.h"

#include "mlt/core/error.h"

namespace mlt {

Film::Film(int width, int height)
    : width_(width),
      height_(height),
      sum_(size_t(width) * size_t(height)),
      splat_(size_t(width) * size_t(height)),
      count_(size_t(width) * size_t(height), 0) {}

void Film::AddSample(int x, int y, const RGB& L) {
    MLT_DCHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
    size_t i = Index(x, y);
    sum_[i].Add(L);
    ++count_[i];
}

void Film::AddSplat(Vec2 p, const RGB& v) {
    int x = int(p.x), y = int(p.y);
    if (!(p.x >= 0 && p.y >= 0) || x >= width_ || y >= height_) return;
    splat_[Index(x, y)].Add(v);
}

void Film::Merge(const Film& o) {
    MLT_CHECK(o.width_ == width_ && o.height_ == height_);
    for (size_t i = 0; i < sum_.size(); ++i) {
        sum_[i].r += o.sum_[i].r;
        sum_[i].g += o.sum_[i].g;
        sum_[i].b += o.sum_[i].b;
        splat_[i].r += o.splat_[i].r;
        splat_[i].g += o.splat_[i].g;
        splat_[i].b += o.splat_[i].b;
        count_[i] += o.count_[i];
    }
}

uint64_t Film::TotalSamples() const {
    uint64_t n = 0;
    for (uint64_t c : count_) n += c;
    return n;
}

Image Film::Resolve(double splatScale) const {
    Image img(width_, height_);
    for (size_t i = 0; i < sum_.size(); ++i) {
        double inv = count_[i] ? 1.0 / double(count_[i]) : 0.0;
        img.pixels[i] = RGB(float(sum_[i].r * inv + splat_[i].r * splatScale),
                            float(sum_[i].g * inv + splat_[i].g * splatScale),
                            float(sum_[i].b * inv + splat_[i].b * splatScale));
    }
    return img;
}

}  // namespace mlt
