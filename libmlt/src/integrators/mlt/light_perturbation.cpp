#include "mlt/integrators/mlt/light_perturbation.h"

#include <cmath>

#include "mlt/integrators/mlt/perturbation.h"

namespace mlt {

int LightPerturbation::PerturbedVertex(const MltPath& x) {
    const int k = x.Vertices() - 1;
    if (k < 2 || x.v[size_t(k - 1)].delta) return -1;
    int j = k - 2;
    while (j > 0 && x.v[size_t(j)].delta) --j;
    // A light at infinity is a direction: no point to rotate the ray about.
    return x.v[size_t(j)].infinite ? -1 : j;
}

namespace {

/// The angle range: [dmin, dmax] pixels at the image centre.
void AngleRange(const MltContext& ctx, double* lo, double* hi) {
    const double pixel = ctx.PixelAngle();
    *lo = ctx.settings.dmin * pixel;
    *hi = std::min(0.5 * M_PI, double(ctx.settings.dmax) * pixel);
}

/// w rotated by theta about a random azimuth phi.
Vec3 Rotate(const Vec3& w, double theta, double phi) {
    Frame f = Frame::FromZ(w);
    Vec3 local(float(std::sin(theta) * std::cos(phi)),
               float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
    return Normalize(f.ToWorld(local));
}

/// The angle between two unit vectors, accurate for small angles.
double Angle(const Vec3& a, const Vec3& b) {
    return std::atan2(double(Length(Cross(a, b))), double(Dot(a, b)));
}

}  // namespace

std::optional<MltPath> LightPerturbation::Propose(const Sampler& s,
                                                  const MltPath& x) const {
    const int j = PerturbedVertex(x);
    if (j < 0) return std::nullopt;
    const int k = x.Vertices() - 1;
    double lo, hi;
    AngleRange(s.ctx, &lo, &hi);
    double theta = SamplePerturbationSize(lo, hi, s.rng.Uniform());
    double phi = 2 * M_PI * double(s.rng.Uniform());
    const Vertex& xj = x.v[size_t(j)];
    Vec3 w = Rotate(DirectionTo(xj, x.v[size_t(j + 1)]), theta, phi);
    std::optional<Retraced> r =
        Retrace(s, xj, w, RetraceSteps(x, j + 1, k - 1, +1), TransportMode::Importance);
    if (!r) return std::nullopt;
    MltPath y;
    y.v.assign(x.v.begin(), x.v.begin() + (j + 1));
    y.T.assign(x.T.begin(), x.T.begin() + j);
    y.v.insert(y.v.end(), r->v.begin(), r->v.end());
    y.T.insert(y.T.end(), r->T.begin(), r->T.end());
    const Vertex& last = y.v.back();
    const Vertex& eye = x.Eye();
    ++s.rays;
    if (!s.ctx.scene.Unoccluded(last.p, last.ng, eye.p, eye.ng)) return std::nullopt;
    y.T.push_back(s.ctx.media.Transmittance(last.p, eye.p));
    y.v.push_back(eye);
    return y;
}

double LightPerturbation::Transition(const MltContext& ctx, const MltPath& x,
                                     const MltPath& y) const {
    const int n = x.Vertices(), k = n - 1, j = PerturbedVertex(x);
    if (j < 0 || y.Vertices() != n || PerturbedVertex(y) != j) return 0;
    for (int i = 0; i <= j; ++i)
        if (!SameVertex(x.v[size_t(i)], y.v[size_t(i)])) return 0;
    if (!SameVertex(x.Eye(), y.Eye())) return 0;
    const Vertex& xj = x.v[size_t(j)];
    double theta =
        Angle(DirectionTo(xj, x.v[size_t(j + 1)]), DirectionTo(xj, y.v[size_t(j + 1)]));
    double lo, hi;
    AngleRange(ctx, &lo, &hi);
    double p = PerturbationSizePdf(theta, lo, hi) / (2 * M_PI * std::sin(theta));
    if (!(p > 0)) return 0;
    return p * GeometricDensity(y.v, j + 1, k - 1, +1) *
           RefractionJacobians(y.v, j + 1, k - 2);
}

}  // namespace mlt
