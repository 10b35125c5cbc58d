#pragma once
/// Chooses a light in proportion to its power (luminance of Light::Power()).

#include <memory>
#include <vector>

#include "mlt/core/distribution.h"
#include "mlt/core/sampler.h"
#include "mlt/lights/light.h"

namespace mlt {

class LightSampler {
public:
    LightSampler() = default;
    explicit LightSampler(const std::vector<std::unique_ptr<Light>>& lights);

    struct Choice {
        int index = -1;
        float pmf = 0;
    };
    /// A light index and its probability; index -1 when the scene has no light.
    Choice Sample(float u) const;
    /// The light for dimension `dim` of `sampler`, whose number is drawn only when there
    /// is a choice: a scene with one light spends no dimension on it (a Sobol number
    /// costs a few dozen cycles, core/sampler.h).
    Choice Sample(const PixelSampler& sampler, uint32_t dim) const {
        return Sample(dist_.Size() > 1 ? sampler.Get1D(dim) : 0.5f);
    }
    float Pmf(int index) const { return dist_.Empty() ? 0 : dist_.Pmf(index); }

private:
    Distribution1D dist_;
};

}  // namespace mlt
