#include "mlt/materials/fresnel.h"

#include <cmath>

#include "mlt/core/math.h"

namespace mlt {

float FresnelDielectric(float cosThetaI, float eta) {
    cosThetaI = Clamp(cosThetaI, -1.0f, 1.0f);
    if (cosThetaI < 0) {
        eta = 1 / eta;
        cosThetaI = -cosThetaI;
    }
    // Snell's law gives the transmitted angle; none means total internal reflection.
    float sin2ThetaT = (1 - Sqr(cosThetaI)) / Sqr(eta);
    if (sin2ThetaT >= 1) return 1;
    float cosThetaT = SafeSqrt(1 - sin2ThetaT);
    float rParallel = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    float rPerpendicular = (cosThetaI - eta * cosThetaT) / (cosThetaI + eta * cosThetaT);
    return Clamp((Sqr(rParallel) + Sqr(rPerpendicular)) / 2, 0.0f, 1.0f);
}

std::optional<Vec3> Refract(const Vec3& wi, const Vec3& n, float eta) {
    float cosThetaI = Dot(n, wi);
    Vec3 normal = n;
    if (cosThetaI < 0) {
        eta = 1 / eta;
        cosThetaI = -cosThetaI;
        normal = -n;
    }
    float sin2ThetaT = std::max(0.0f, 1 - Sqr(cosThetaI)) / Sqr(eta);
    if (sin2ThetaT >= 1) return std::nullopt;
    float cosThetaT = SafeSqrt(1 - sin2ThetaT);
    return -wi / eta + (cosThetaI / eta - cosThetaT) * normal;
}

}  // namespace mlt
