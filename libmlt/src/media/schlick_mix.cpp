#include "mlt/media/schlick_mix.h"

#include <cmath>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/core/math.h"

namespace mlt {

SchlickMix::SchlickMix(const std::vector<SchlickLobe>& lobes) {
    double total = 0;
    for (const SchlickLobe& lobe : lobes) {
        MLT_CHECK(std::isfinite(lobe.weight) && lobe.weight >= 0);
        total += lobe.weight;
    }
    MLT_CHECK(total > 0 && std::isfinite(total));
    double below = 0, meanCosine = 0;
    for (const SchlickLobe& lobe : lobes) {
        if (lobe.weight == 0) continue;
        double weight = lobe.weight / total;
        phases_.emplace_back(lobe.k);
        lobes_.push_back({lobe.k, float(weight)});
        cdfBelow_.push_back(float(below));
        below += weight;
        meanCosine += weight * phases_.back().MeanCosine();
    }
    meanCosine_ = float(meanCosine);
}

float SchlickMix::Eval(const Vec3& wo, const Vec3& wi) const {
    float p = 0;
    for (size_t i = 0; i < phases_.size(); ++i)
        p += lobes_[i].weight * phases_[i].Eval(wo, wi);
    return p;
}

std::optional<PhaseSample> SchlickMix::Sample(const Vec3& wo, Vec2 u) const {
    size_t i = 0;
    while (i + 1 < phases_.size() && u.x >= cdfBelow_[i + 1]) ++i;
    float uLobe = std::min((u.x - cdfBelow_[i]) / lobes_[i].weight, kOneMinusEpsilon);
    std::optional<PhaseSample> s =
        phases_[i].Sample(wo, Vec2(std::max(0.0f, uLobe), u.y));
    if (!s) return std::nullopt;
    s->p = Eval(wo, s->wi);
    s->pdf = s->p;
    return s;
}

float SchlickMix::Pdf(const Vec3& wo, const Vec3& wi) const { return Eval(wo, wi); }

std::string SchlickMix::ToString() const {
    std::ostringstream os;
    os << "SchlickMix{";
    for (size_t i = 0; i < lobes_.size(); ++i)
        os << (i ? ", " : "") << "{k=" << lobes_[i].k << " w=" << lobes_[i].weight << "}";
    os << "}";
    return os.str();
}

}  // namespace mlt
