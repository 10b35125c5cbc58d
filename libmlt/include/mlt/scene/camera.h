#pragma once
/// Pinhole camera. Raster coordinates: x to the right, y down, in pixels, the image
/// covering [0, width] x [0, height]; `fov` is the vertical field of view.

#include <optional>
#include <ostream>

#include "mlt/core/frame.h"
#include "mlt/core/ray.h"

namespace mlt {

class Camera {
public:
    /// Preconditions (checked by the parser): eye != lookAt, up not parallel to the
    /// view direction, 0 < fov < 180, width and height > 0.
    Camera(const Vec3& eye, const Vec3& lookAt, const Vec3& up, float fovDegrees,
           int width, int height);

    /// Primary ray through the raster point `pRaster`; unit direction.
    Ray GenerateRay(Vec2 pRaster) const;
    /// Raster point seen along the unit world direction `w` from the eye; empty when it
    /// falls outside the image or behind the camera.
    std::optional<Vec2> RasterPosition(const Vec3& w) const;
    /// Solid-angle density of GenerateRay's direction for a uniformly chosen raster
    /// point: 1 / (A cos^3 theta), with A the image area on the plane at distance 1.
    float DirectionPdf(const Vec3& w) const;
    /// Importance emitted along the unit world direction `w` from the eye (Veach 1997,
    /// sec. 10.3; pbrt-v3 16.1.1): 1 / (A cos^4 theta) inside the image, 0 outside, so
    /// that integrating We cos theta against radiance over directions gives the image
    /// mean. Each pixel's value is (width * height) times that integral restricted to it.
    float We(const Vec3& w) const;
    /// A, the area of the image on the plane at distance 1 in front of the eye.
    float ImagePlaneArea() const { return 4 * tanHalfX_ * tanHalfY_; }

    const Vec3& Eye() const { return eye_; }
    const Vec3& Forward() const { return frame_.n; }
    int Width() const { return width_; }
    int Height() const { return height_; }

private:
    Vec3 eye_;
    Frame frame_;  // s = right, t = up, n = forward
    float tanHalfY_, tanHalfX_;
    int width_, height_;
    friend std::ostream& operator<<(std::ostream& os, const Camera& c);
};

}  // namespace mlt
