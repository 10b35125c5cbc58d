#include "mlt/integrators/mlt/splat_buffer.h"

#include "mlt/core/error.h"

namespace mlt {

SplatBuffer::SplatBuffer(int width, int height) : width_(width), height_(height) {}

void SplatBuffer::Add(Vec2 p, const RGB& v) {
    const int x = int(p.x), y = int(p.y);
    if (!(p.x >= 0 && p.y >= 0) || x >= width_ || y >= height_) return;
    const size_t i = size_t(y) * size_t(width_) + size_t(x);
    if (!dense_.empty()) {
        dense_[3 * i] += double(v.r);
        dense_[3 * i + 1] += double(v.g);
        dense_[3 * i + 2] += double(v.b);
        return;
    }
    if ((list_.size() + 1) * sizeof(Entry) >
        3 * sizeof(double) * size_t(width_) * size_t(height_)) {
        MakeDense();
        Add(p, v);
        return;
    }
    list_.push_back({uint32_t(i), v.r, v.g, v.b});
}

void SplatBuffer::MakeDense() {
    dense_.assign(3 * size_t(width_) * size_t(height_), 0.0);
    for (const Entry& e : list_) {
        dense_[3 * size_t(e.pixel)] += double(e.r);
        dense_[3 * size_t(e.pixel) + 1] += double(e.g);
        dense_[3 * size_t(e.pixel) + 2] += double(e.b);
    }
    std::vector<Entry>().swap(list_);
}

void SplatBuffer::AddTo(double* rgb) const {
    for (const Entry& e : list_) {
        rgb[3 * size_t(e.pixel)] += double(e.r);
        rgb[3 * size_t(e.pixel) + 1] += double(e.g);
        rgb[3 * size_t(e.pixel) + 2] += double(e.b);
    }
    for (size_t i = 0; i < dense_.size(); ++i) rgb[i] += dense_[i];
}

size_t SplatBuffer::Bytes() const {
    return list_.capacity() * sizeof(Entry) + dense_.capacity() * sizeof(double);
}

}  // namespace mlt
