#include "mlt/integrators/mlt/path_state.h"

#include <cmath>

#include "mlt/core/error.h"
#include "mlt/core/fault.h"
#include "mlt/geometry/ray_caster.h"
#include "mlt/path/measurement.h"

namespace mlt {

float MltContext::PixelAngle() const {
    const Camera& c = scene.GetCamera();
    // The image spans 2 tan(fov / 2) on the plane at distance 1, over Height() pixels.
    float tanHalfY =
        std::sqrt(c.ImagePlaneArea() * float(c.Height()) / float(c.Width())) / 2;
    return 2 * tanHalfY / float(c.Height());
}

std::ostream& operator<<(std::ostream& os, const MltPath& x) {
    os << "MltPath{" << x.Vertices() << " vertices, f/lum=" << x.color
       << " lum=" << x.luminance << " raster=" << x.pRaster << "\n";
    for (size_t i = 0; i < x.v.size(); ++i) {
        os << "  [" << i << "] " << x.v[i];
        if (i < x.T.size()) os << " T->next=" << x.T[i];
        os << "\n";
    }
    return os << "}";
}

namespace {
thread_local uint64_t tNonFinite = 0;
}  // namespace

uint64_t NonFiniteContributions() { return tNonFinite; }

namespace {

/// f(x) as path/measurement.h's MeasurementContribution makes it (the same factors, in
/// the same order), multiplied in double: the product of a long path's factors (a sun's
/// radiance, 1/d^2 of short edges in a medium) can leave the float range although every
/// factor and the ratios the chain uses are finite.
void ContributionInDouble(const Scene& scene, const MltPath& x, double f[3]) {
    const std::vector<Vertex>& v = x.v;
    const size_t k = v.size() - 1;
    RGB e = EmissionFactor(v[0], v[1]);
    for (int c = 0; c < 3; ++c) f[c] = e[c];
    auto times = [f](const RGB& g) {
        for (int c = 0; c < 3; ++c) f[c] *= double(g[c]);
    };
    const bool dropT = FaultActive(Fault::MltTransmittance);  // test-only, read once
    for (size_t i = 0; i < k && (f[0] > 0 || f[1] > 0 || f[2] > 0); ++i) {
        times(EdgeFactor(v[i], v[i + 1], dropT ? RGB(1) : x.T[i]));
        if (i > 0) times(ScatterFactor(scene, v[i], v[i - 1], v[i + 1]));
    }
    times(ImportanceFactor(scene, v[k], v[k - 1]));
}

}  // namespace

void EvaluatePath(const Scene& scene, MltPath* x, uint64_t* bad) {
    x->color = RGB(0);
    x->luminance = 0;
    MLT_CHECK(x->v.size() >= 2 && x->T.size() + 1 == x->v.size());
    const Vertex& eye = x->Eye();
    const Vertex& last = x->v[x->v.size() - 2];
    std::optional<Vec2> raster = scene.GetCamera().RasterPosition(DirectionTo(eye, last));
    if (!raster) return;
    x->pRaster = *raster;
    // A zero-length edge (a vertex repeated) is no path: f = 0, not a NaN.
    for (size_t i = 0; i + 1 < x->v.size(); ++i)
        if (!x->v[i].infinite && !x->v[i + 1].infinite && x->v[i].p == x->v[i + 1].p)
            return;
    double f[3];
    ContributionInDouble(scene, *x, f);
    const double lum = 0.2126 * f[0] + 0.7152 * f[1] + 0.0722 * f[2];
    if (!std::isfinite(lum) || f[0] < 0 || f[1] < 0 || f[2] < 0) {
        if (bad) ++*bad;
        ++tNonFinite;
        return;
    }
    if (!(lum > 1e-300)) return;
    x->luminance = lum;
    x->color = RGB(float(f[0] / lum), float(f[1] / lum), float(f[2] / lum));
}

namespace {

/// Density of `to`, sampled at `at` (reached from `from`) by a walk in `mode`, through
/// an edge of transmittance T: singular lobes by their probability, light-side ones
/// through a refraction times J (path/vertex.h: SingularLobeDensity).
double WalkDensity(const Scene& scene, const Vertex& at, const Vertex& from,
                   const Vertex& to, const RGB& T, TransportMode mode) {
    if (at.delta) {
        double lobe =
            SingularLobeDensity(at, DirectionTo(at, from), DirectionTo(at, to), mode);
        return ConvertDensity(lobe, at, to, T);
    }
    return PdfTo(scene, at, &from, to, T, mode);
}

}  // namespace

PathDensities FullPathDensities(const Scene& scene, const MltPath& x) {
    const int n = x.Vertices();
    const std::vector<Vertex>& v = x.v;
    PathDensities d;
    d.Resize(n);
    for (int i = 1; i + 1 < n; ++i) d.delta[size_t(i)] = v[size_t(i)].delta;
    // Light side: x_0 from the light sampler, x_1 by emission, then scattering.
    d.pL[0] = LightOriginDensity(scene, v[0]);
    if (n >= 2) d.pL[1] = LightDensityOfNext(scene, v[0], v[1], x.T[0]);
    for (int i = 2; i < n - 1; ++i)
        d.pL[size_t(i)] =
            WalkDensity(scene, v[size_t(i - 1)], v[size_t(i - 2)], v[size_t(i)],
                        x.T[size_t(i - 1)], TransportMode::Importance);
    d.pL[size_t(n - 1)] = 0;  // the pinhole cannot be hit
    // Eye side: the pinhole, a camera ray for a uniform raster point, then scattering.
    d.pE[size_t(n - 1)] = 1;
    if (n >= 2)
        d.pE[size_t(n - 2)] = PdfTo(scene, v[size_t(n - 1)], nullptr, v[size_t(n - 2)],
                                    x.T[size_t(n - 2)], TransportMode::Radiance);
    for (int i = n - 3; i >= 0; --i)
        d.pE[size_t(i)] =
            WalkDensity(scene, v[size_t(i + 1)], v[size_t(i + 2)], v[size_t(i)],
                        x.T[size_t(i)], TransportMode::Radiance);
    return d;
}

bool SameVertex(const Vertex& a, const Vertex& b) {
    if (a.infinite || b.infinite)
        return a.infinite == b.infinite && a.wInf == b.wInf &&
               a.lightIndex == b.lightIndex;
    return a.p == b.p && a.IsOnSurface() == b.IsOnSurface() &&
           (a.type == VertexType::Camera) == (b.type == VertexType::Camera);
}

RGB VisibleEdgeT(const Sampler& s, const Vertex& a, const Vertex& b) {
    const Scene& scene = s.ctx.scene;
    ++s.rays;
    if (a.infinite || b.infinite) {
        const Vertex& finite = a.infinite ? b : a;
        const Vertex& far = a.infinite ? a : b;
        if (scene.Occluded(SpawnRay(finite.p, finite.ng, -far.wInf))) return RGB(0);
    } else if (!scene.Unoccluded(a.p, a.ng, b.p, b.ng)) {
        return RGB(0);
    }
    return EdgeT(s.ctx.media, a, b);
}

bool IsSingularSurface(const Vertex& v) {
    return v.type == VertexType::Surface && v.bsdf && v.bsdf->IsSingular();
}

double UniformDouble(Rng& rng) {
    uint64_t hi = rng.NextU32(), lo = rng.NextU32();
    return double((hi << 21) ^ lo) * 0x1p-53;
}

}  // namespace mlt
