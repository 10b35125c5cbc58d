#include "mlt/lights/light_sampler.h"

namespace mlt {

LightSampler::LightSampler(const std::vector<std::unique_ptr<Light>>& lights) {
    if (lights.empty()) return;
    std::vector<double> w;
    w.reserve(lights.size());
    for (const auto& l : lights) w.push_back(std::max(0.0f, l->Power().Luminance()));
    dist_ = Distribution1D(w);
}

LightSampler::Choice LightSampler::Sample(float u) const {
    if (dist_.Empty()) return {};
    Choice c;
    c.index = dist_.Sample(u, &c.pmf);
    return c;
}

}  // namespace mlt
