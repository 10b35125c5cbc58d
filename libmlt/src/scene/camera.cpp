#include "mlt/scene/camera.h"

#include "mlt/core/math.h"

namespace mlt {

Camera::Camera(const Vec3& eye, const Vec3& lookAt, const Vec3& up, float fovDegrees,
               int width, int height)
    : eye_(eye), width_(width), height_(height) {
    Vec3 forward = Normalize(lookAt - eye);
    Vec3 right = Normalize(Cross(forward, up));
    Vec3 trueUp = Cross(right, forward);
    frame_.s = right;
    frame_.t = trueUp;
    frame_.n = forward;
    tanHalfY_ = std::tan(Radians(fovDegrees) / 2);
    tanHalfX_ = tanHalfY_ * float(width) / float(height);
}

Ray Camera::GenerateRay(Vec2 pRaster) const {
    float x = (2 * pRaster.x / width_ - 1) * tanHalfX_;
    float y = (1 - 2 * pRaster.y / height_) * tanHalfY_;
    Vec3 d = Normalize(frame_.ToWorld(Vec3(x, y, 1)));
    return Ray(eye_, d);
}

std::optional<Vec2> Camera::RasterPosition(const Vec3& w) const {
    Vec3 l = frame_.ToLocal(w);
    if (l.z <= 0) return std::nullopt;
    float x = l.x / l.z, y = l.y / l.z;
    Vec2 p((x / tanHalfX_ + 1) * 0.5f * width_, (1 - y / tanHalfY_) * 0.5f * height_);
    if (!(p.x >= 0 && p.x < width_ && p.y >= 0 && p.y < height_)) return std::nullopt;
    return p;
}

float Camera::DirectionPdf(const Vec3& w) const {
    float cosTheta = Dot(w, frame_.n);
    if (cosTheta <= 0 || !RasterPosition(w)) return 0;
    return 1.0f / (ImagePlaneArea() * cosTheta * cosTheta * cosTheta);
}

float Camera::We(const Vec3& w) const {
    float cosTheta = Dot(w, frame_.n);
    if (cosTheta <= 0 || !RasterPosition(w)) return 0;
    return 1.0f / (ImagePlaneArea() * Sqr(Sqr(cosTheta)));
}

std::ostream& operator<<(std::ostream& os, const Camera& c) {
    return os << "Camera{eye=" << c.eye_ << " frame=" << c.frame_ << " " << c.width_
              << "x" << c.height_ << "}";
}

}  // namespace mlt
