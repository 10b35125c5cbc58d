#include "mlt/core/sampling.h"

namespace mlt {

Vec2 SampleConcentricDisk(Vec2 u) {
    Vec2 o(2 * u.x - 1, 2 * u.y - 1);
    if (o.x == 0 && o.y == 0) return {0, 0};
    float r, theta;
    if (std::abs(o.x) > std::abs(o.y)) {
        r = o.x;
        theta = (kPi / 4) * (o.y / o.x);
    } else {
        r = o.y;
        theta = kPi / 2 - (kPi / 4) * (o.x / o.y);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

Vec3 SampleUniformSphere(Vec2 u) {
    float z = 1 - 2 * u.x;
    float r = SafeSqrt(1 - z * z);
    float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Vec3 SampleUniformHemisphere(Vec2 u) {
    float z = u.x;
    float r = SafeSqrt(1 - z * z);
    float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Vec3 SampleCosineHemisphere(Vec2 u) {
    Vec2 d = SampleConcentricDisk(u);
    float z = SafeSqrt(1 - d.x * d.x - d.y * d.y);
    return {d.x, d.y, z};
}

Vec3 SampleUniformCone(Vec2 u, float cosThetaMax) {
    float cosTheta = (1 - u.x) + u.x * cosThetaMax;
    float sinTheta = SafeSqrt(1 - cosTheta * cosTheta);
    return SphericalDirection(sinTheta, cosTheta, 2 * kPi * u.y);
}

float UniformConePdf(float cosThetaMax) { return 1.0f / (2 * kPi * (1 - cosThetaMax)); }

Vec2 SampleUniformTriangle(Vec2 u) {
    float b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2;
        b0 = u.x - b1;
    }
    return {b0, b1};
}

}  // namespace mlt
