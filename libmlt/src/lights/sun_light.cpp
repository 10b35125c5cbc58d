#include "mlt/lights/sun_light.h"

#include <sstream>

#include "mlt/core/frame.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

SunLight::SunLight(const Vec3& direction, const RGB& irradiance, float angularRadiusDeg)
    : toSun_(-Normalize(direction)), E_(irradiance) {
    cosThetaMax_ = angularRadiusDeg > 0 ? std::cos(Radians(angularRadiusDeg)) : 1.0f;
    // A disk of constant radiance L seen within theta_max gives, on a plane facing it,
    // E = integral of L cos over the cone = L pi sin^2 theta_max.
    float sin2 = 1 - cosThetaMax_ * cosThetaMax_;
    L_ = IsDelta() ? RGB(0) : E_ / (kPi * sin2);
}

void SunLight::Preprocess(const AABB& b) {
    disk_.center = b.Center();
    disk_.radius = std::max(1e-6f, Length(b.Extent()) * 0.5f);
}

std::optional<LightLiSample> SunLight::SampleLi(const Vec3& ref, Vec2 u, float) const {
    Vec3 wi = toSun_;
    float pdf = 1;
    RGB L = E_;
    if (!IsDelta()) {
        wi = Frame::FromZ(toSun_).ToWorld(SampleUniformCone(u, cosThetaMax_));
        pdf = UniformConePdf(cosThetaMax_);
        L = L_;
    }
    Vec3 pFar = ref + wi * (2 * disk_.radius + Length(ref - disk_.center));
    return LightLiSample{L, wi, pFar, Vec3(0), kInfinity, pdf};
}

float SunLight::PdfLi(const Vec3&, const Vec3& wi, const Vec3&, const Vec3&) const {
    if (IsDelta() || Dot(wi, toSun_) < cosThetaMax_) return 0;
    return UniformConePdf(cosThetaMax_);
}

RGB SunLight::Le(const Vec3& dir) const {
    if (IsDelta() || Dot(dir, toSun_) < cosThetaMax_) return RGB(0);
    return L_;
}

// A direction in the cone (the same density as SampleLi), then a point on the disk
// perpendicular to it.
std::optional<LightLeSample> SunLight::SampleLe(Vec2 uPos, Vec2 uDir, float) const {
    Vec3 d = -toSun_;
    float pdfDir = 1;
    if (!IsDelta()) {
        d = -Normalize(
            Frame::FromZ(toSun_).ToWorld(SampleUniformCone(uDir, cosThetaMax_)));
        pdfDir = UniformConePdf(cosThetaMax_);
    }
    return LightLeSample{Ray(disk_.Origin(d, uPos), d), IsDelta() ? E_ : L_, d,
                         disk_.Pdf(), pdfDir};
}

LightLePdf SunLight::PdfLe(const Ray& ray, const Vec3&) const {
    LightLePdf pdf;
    pdf.pdfDir =
        IsDelta()
            ? 1.0f
            : (Dot(-ray.d, toSun_) >= cosThetaMax_ ? UniformConePdf(cosThetaMax_) : 0.0f);
    pdf.pdfPos = disk_.Reaches(ray.o, ray.d) ? disk_.Pdf() : 0.0f;
    return pdf;
}

// Power into the scene's bounding sphere: its cross-section pi r^2 times the radiance
// integrated over the cone of directions (E itself for the delta sun). Differs from
// E pi r^2 by 2 / (1 + cos theta_max): each direction sees its own disk.
RGB SunLight::Power() const {
    float area = kPi * disk_.radius * disk_.radius;
    if (IsDelta()) return E_ * area;
    return L_ * (area * 2 * kPi * (1 - cosThetaMax_));
}

std::string SunLight::ToString() const {
    std::ostringstream os;
    os << "SunLight{toSun=" << toSun_ << " E=" << E_ << " cosThetaMax=" << cosThetaMax_
       << "}";
    return os.str();
}

}  // namespace mlt
