#pragma once
/// The list of BSDF variants. Adding one touches four places: its class (a header
/// and a source file in this folder), this list, its line in the scene builder, and
/// its tests (test/stat/bsdf_*_test.cpp).

#include "mlt/materials/bsdf.h"
#include "mlt/materials/dielectric.h"
#include "mlt/materials/lambert.h"
#include "mlt/materials/mirror.h"
#include "mlt/materials/ward.h"

namespace mlt {

/// The material `type` names of the scene format, one per variant above.
inline constexpr const char* kBsdfTypeNames[] = {"lambert", "ward", "mirror",
                                                 "dielectric"};

}  // namespace mlt
