#pragma once
/// Small fixed-size vectors in float: Vec2 (sample points, image points) and Vec3
/// (positions, directions, normals). Directions point away from a vertex (pbrt).

#include <algorithm>
#include <cmath>
#include <ostream>

namespace mlt {

struct Vec2 {
    float x = 0, y = 0;
    constexpr Vec2() = default;
    constexpr Vec2(float x_, float y_) : x(x_), y(y_) {}
    constexpr Vec2 operator+(Vec2 b) const { return {x + b.x, y + b.y}; }
    constexpr Vec2 operator-(Vec2 b) const { return {x - b.x, y - b.y}; }
    constexpr Vec2 operator*(float s) const { return {x * s, y * s}; }
    float operator[](int i) const { return i == 0 ? x : y; }
};

struct Vec3 {
    float x = 0, y = 0, z = 0;
    constexpr Vec3() = default;
    constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit Vec3(float s) : x(s), y(s), z(s) {}

    float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr Vec3 operator-() const { return {-x, -y, -z}; }
    constexpr Vec3 operator+(const Vec3& b) const { return {x + b.x, y + b.y, z + b.z}; }
    constexpr Vec3 operator-(const Vec3& b) const { return {x - b.x, y - b.y, z - b.z}; }
    constexpr Vec3 operator*(const Vec3& b) const { return {x * b.x, y * b.y, z * b.z}; }
    constexpr Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
    constexpr Vec3 operator/(float s) const { return *this * (1.0f / s); }
    Vec3& operator+=(const Vec3& b) {
        x += b.x;
        y += b.y;
        z += b.z;
        return *this;
    }
    Vec3& operator-=(const Vec3& b) {
        x -= b.x;
        y -= b.y;
        z -= b.z;
        return *this;
    }
    Vec3& operator*=(float s) {
        x *= s;
        y *= s;
        z *= s;
        return *this;
    }
    constexpr bool operator==(const Vec3& b) const {
        return x == b.x && y == b.y && z == b.z;
    }
    constexpr bool operator!=(const Vec3& b) const { return !(*this == b); }
};

constexpr Vec3 operator*(float s, const Vec3& v) { return v * s; }
constexpr float Dot(const Vec3& a, const Vec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline float AbsDot(const Vec3& a, const Vec3& b) { return std::abs(Dot(a, b)); }
constexpr Vec3 Cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float LengthSquared(const Vec3& v) { return Dot(v, v); }
inline float Length(const Vec3& v) { return std::sqrt(Dot(v, v)); }
inline Vec3 Normalize(const Vec3& v) { return v / Length(v); }
inline float Distance(const Vec3& a, const Vec3& b) { return Length(a - b); }
inline float DistanceSquared(const Vec3& a, const Vec3& b) {
    return LengthSquared(a - b);
}
inline Vec3 Min(const Vec3& a, const Vec3& b) {
    return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Vec3 Max(const Vec3& a, const Vec3& b) {
    return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline Vec3 Abs(const Vec3& v) { return {std::abs(v.x), std::abs(v.y), std::abs(v.z)}; }
inline float MaxComponent(const Vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }
inline int MaxDimension(const Vec3& v) {
    return (v.x > v.y) ? (v.x > v.z ? 0 : 2) : (v.y > v.z ? 1 : 2);
}
inline bool IsFinite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
/// Mirror reflection of `wo` about the normal `n` (both pointing away from the surface).
inline Vec3 Reflect(const Vec3& wo, const Vec3& n) { return -wo + 2 * Dot(wo, n) * n; }
/// `n` flipped, if needed, into the hemisphere of `v`.
inline Vec3 FaceForward(const Vec3& n, const Vec3& v) { return Dot(n, v) < 0 ? -n : n; }

inline std::ostream& operator<<(std::ostream& os, const Vec2& v) {
    return os << "[" << v.x << ", " << v.y << "]";
}
inline std::ostream& operator<<(std::ostream& os, const Vec3& v) {
    return os << "[" << v.x << ", " << v.y << ", " << v.z << "]";
}

}  // namespace mlt
