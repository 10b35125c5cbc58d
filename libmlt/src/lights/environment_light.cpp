#include "mlt/lights/environment_light.h"

#include <sstream>

#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

void EnvironmentLight::Preprocess(const AABB& b) {
    disk_.center = b.Center();
    disk_.radius = std::max(1e-6f, Length(b.Extent()) * 0.5f);
}

std::optional<LightLiSample> EnvironmentLight::SampleLi(const Vec3& ref, Vec2 u,
                                                        float) const {
    Vec3 wi = SampleUniformSphere(u);
    return LightLiSample{L_,      wi,        ref + wi * (4 * disk_.radius),
                         Vec3(0), kInfinity, UniformSpherePdf()};
}

float EnvironmentLight::PdfLi(const Vec3&, const Vec3&, const Vec3&, const Vec3&) const {
    return UniformSpherePdf();
}

std::optional<LightLeSample> EnvironmentLight::SampleLe(Vec2 uPos, Vec2 uDir,
                                                        float) const {
    Vec3 d = -SampleUniformSphere(uDir);
    return LightLeSample{Ray(disk_.Origin(d, uPos), d), L_, d, disk_.Pdf(),
                         UniformSpherePdf()};
}

LightLePdf EnvironmentLight::PdfLe(const Ray& ray, const Vec3&) const {
    return LightLePdf{disk_.Reaches(ray.o, ray.d) ? disk_.Pdf() : 0.0f,
                      UniformSpherePdf()};
}

// Power through the scene's bounding disk from every direction: 4 pi * pi r^2 * L.
RGB EnvironmentLight::Power() const {
    return L_ * (4 * kPi * kPi * disk_.radius * disk_.radius);
}

std::string EnvironmentLight::ToString() const {
    std::ostringstream os;
    os << "EnvironmentLight{L=" << L_ << "}";
    return os.str();
}

}  // namespace mlt
