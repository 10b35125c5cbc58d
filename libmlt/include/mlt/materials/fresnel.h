#pragma once
/// Fresnel reflectance and refraction at a smooth interface between two dielectrics.
/// Conventions (pbrt-v4): directions point away from the surface; `eta` is the
/// relative index of refraction eta_t / eta_i seen by light arriving on the side the
/// normal points to. A direction on the other side swaps the roles (eta -> 1 / eta).

#include <optional>

#include "mlt/core/vec.h"

namespace mlt {

/// Unpolarised Fresnel reflectance, the mean of the s- and p-polarised parts.
/// `cosThetaI` is the cosine between the incident direction and the normal; a
/// negative value means the incident side is the one opposite the normal, and the
/// interface is seen with relative index 1 / eta. Returns 1 at total internal
/// reflection. `eta` > 0.
float FresnelDielectric(float cosThetaI, float eta);

/// Direction refracted from `wi` (unit, pointing away from the surface) through the
/// interface with unit normal `n` and relative index `eta` (see above). The result is
/// unit length, on the side opposite `wi`. Empty at total internal reflection.
std::optional<Vec3> Refract(const Vec3& wi, const Vec3& n, float eta);

}  // namespace mlt
