#pragma once
/// Warps from the unit square to common domains. Every Sample* has a matching *Pdf
/// (density with respect to the domain's own measure: solid angle for directions,
/// area for disks and triangles). Local directions have z as the pole.

#include "mlt/core/math.h"
#include "mlt/core/vec.h"

namespace mlt {

/// Concentric map of the square onto the unit disk (Shirley and Chiu 1997).
Vec2 SampleConcentricDisk(Vec2 u);
inline float ConcentricDiskPdf() { return kInvPi; }

Vec3 SampleUniformSphere(Vec2 u);
inline float UniformSpherePdf() { return kInv4Pi; }

Vec3 SampleUniformHemisphere(Vec2 u);
inline float UniformHemispherePdf() { return kInv2Pi; }

/// Cosine-weighted direction on the z >= 0 hemisphere (Malley's method).
Vec3 SampleCosineHemisphere(Vec2 u);
inline float CosineHemispherePdf(float cosTheta) {
    return cosTheta > 0 ? cosTheta * kInvPi : 0;
}

/// Uniform direction in the cone of half-angle acos(cosThetaMax) around +z.
Vec3 SampleUniformCone(Vec2 u, float cosThetaMax);
float UniformConePdf(float cosThetaMax);

/// Uniform barycentrics (b0, b1) on a triangle; b2 = 1 - b0 - b1. The area density
/// is 1 / area (Heitz 2019's low-distortion map).
Vec2 SampleUniformTriangle(Vec2 u);

/// Spherical direction from angles: theta from +z, phi from +x towards +y.
inline Vec3 SphericalDirection(float sinTheta, float cosTheta, float phi) {
    return {Clamp(sinTheta, -1.0f, 1.0f) * std::cos(phi),
            Clamp(sinTheta, -1.0f, 1.0f) * std::sin(phi), Clamp(cosTheta, -1.0f, 1.0f)};
}

}  // namespace mlt
