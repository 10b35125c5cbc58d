#pragma once
/// Linear RGB radiometric quantity (Rec.709 primaries): radiance, throughput, albedo.

#include <cmath>
#include <ostream>

namespace mlt {

struct RGB {
    float r = 0, g = 0, b = 0;
    constexpr RGB() = default;
    constexpr RGB(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
    constexpr explicit RGB(float v) : r(v), g(v), b(v) {}

    float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
    float& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
    constexpr RGB operator+(const RGB& o) const { return {r + o.r, g + o.g, b + o.b}; }
    constexpr RGB operator-(const RGB& o) const { return {r - o.r, g - o.g, b - o.b}; }
    constexpr RGB operator*(const RGB& o) const { return {r * o.r, g * o.g, b * o.b}; }
    constexpr RGB operator/(const RGB& o) const { return {r / o.r, g / o.g, b / o.b}; }
    constexpr RGB operator*(float s) const { return {r * s, g * s, b * s}; }
    constexpr RGB operator/(float s) const { return *this * (1.0f / s); }
    RGB& operator+=(const RGB& o) {
        r += o.r;
        g += o.g;
        b += o.b;
        return *this;
    }
    RGB& operator*=(const RGB& o) {
        r *= o.r;
        g *= o.g;
        b *= o.b;
        return *this;
    }
    RGB& operator*=(float s) {
        r *= s;
        g *= s;
        b *= s;
        return *this;
    }
    constexpr bool operator==(const RGB& o) const {
        return r == o.r && g == o.g && b == o.b;
    }

    constexpr bool IsBlack() const { return r == 0 && g == 0 && b == 0; }
    bool IsFinite() const {
        return std::isfinite(r) && std::isfinite(g) && std::isfinite(b);
    }
    bool HasNegative() const { return r < 0 || g < 0 || b < 0; }
    float MaxComponent() const { return std::fmax(r, std::fmax(g, b)); }
    float Average() const { return (r + g + b) / 3.0f; }
    /// Rec.709 luminance Y: the scalar contribution used for importance (MLT's f).
    float Luminance() const { return 0.2126f * r + 0.7152f * g + 0.0722f * b; }
};

constexpr RGB operator*(float s, const RGB& c) { return c * s; }
inline RGB Exp(const RGB& c) { return {std::exp(c.r), std::exp(c.g), std::exp(c.b)}; }

inline std::ostream& operator<<(std::ostream& os, const RGB& c) {
    return os << "RGB(" << c.r << ", " << c.g << ", " << c.b << ")";
}

}  // namespace mlt
