#pragma once
/// Scalar helpers and constants.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace mlt {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;
constexpr float kInv2Pi = 0.15915494309189533577f;
constexpr float kInv4Pi = 0.07957747154594766788f;
constexpr float kInfinity = std::numeric_limits<float>::infinity();
/// The largest coordinate magnitude anything in a scene may have, in any space: every
/// vector of the scene file and every shape in world space. Areas (up to 1e30), squared
/// distances and light powers then stay finite in float, and rays inside Embree's
/// limit (1.8e18); 1e30 coordinates once made the light distribution's weights
/// infinite and Embree abort on invalid rays.
constexpr double kMaxWorldCoordinate = 1e15;
/// The largest float below 1: the top of every [0, 1) sample.
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

template <typename T>
constexpr T Clamp(T v, T lo, T hi) {
    return v < lo ? lo : (v > hi ? hi : v);
}
template <typename T>
constexpr T Sqr(T v) {
    return v * v;
}
inline float SafeSqrt(float v) { return std::sqrt(std::max(0.0f, v)); }
inline float SafeAcos(float v) { return std::acos(Clamp(v, -1.0f, 1.0f)); }
inline float Radians(float deg) { return deg * (kPi / 180.0f); }
inline float Degrees(float rad) { return rad * (180.0f / kPi); }
inline float Lerp(float t, float a, float b) { return (1 - t) * a + t * b; }
/// Hermite smoothstep on [a, b]: 0 below a, 1 above b, C1 in between.
inline float SmoothStep(float x, float a, float b) {
    if (a == b) return x < a ? 0.0f : 1.0f;
    float t = Clamp((x - a) / (b - a), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

/// Power heuristic with exponent 2 (Veach 1997, eq. 9.13), for nf and ng samples.
inline float PowerHeuristic(int nf, float fPdf, int ng, float gPdf) {
    float f = nf * fPdf, g = ng * gPdf;
    if (std::isinf(f * f)) return 1.0f;
    if (f == 0 && g == 0) return 0.0f;
    return (f * f) / (f * f + g * g);
}

}  // namespace mlt
