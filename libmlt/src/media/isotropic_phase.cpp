#include "mlt/media/isotropic_phase.h"

#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

float IsotropicPhase::Eval(const Vec3&, const Vec3&) const { return kInv4Pi; }

std::optional<PhaseSample> IsotropicPhase::Sample(const Vec3&, Vec2 u) const {
    PhaseSample s;
    s.wi = SampleUniformSphere(u);
    s.p = kInv4Pi;
    s.pdf = kInv4Pi;
    return s;
}

float IsotropicPhase::Pdf(const Vec3&, const Vec3&) const { return kInv4Pi; }

}  // namespace mlt
