#include "mlt/path/connect.h"

#include "mlt/core/math.h"
#include "mlt/geometry/ray_caster.h"
#include "mlt/path/measurement.h"

namespace mlt {
namespace {

/// Visibility and transmittance between two vertices (b may be at infinity); zero when
/// occluded. The transmittance is the scene marcher's estimate.
RGB ConnectionTransmittance(const WalkContext& ctx, const Vertex& a, const Vertex& b) {
    ++ctx.rays;
    if (b.infinite) {
        Vec3 w = -b.wInf;
        if (ctx.scene.Occluded(SpawnRay(a.p, a.ng, w))) return RGB(0);
        if (!ctx.scene.HasMedia()) return RGB(1);
        return ctx.scene.Media().Transmittance(Ray(a.p, w), kInfinity, ctx.rng);
    }
    if (!ctx.scene.Unoccluded(a.p, a.ng, b.p, b.ng)) return RGB(0);
    if (!ctx.scene.HasMedia()) return RGB(1);
    Vec3 d = b.p - a.p;
    float dist = Length(d);
    return ctx.scene.Media().Transmittance(Ray(a.p, d / dist), dist, ctx.rng);
}

/// The transmittance densities use on the connection edge.
RGB PdfT(const WalkContext& ctx, const Vertex& a, const Vertex& b, const RGB& estimate) {
    if (b.infinite) return ctx.pdfT.ToInfinity(a.p, -b.wInf, estimate);
    return ctx.pdfT.Edge(a.p, b.p, estimate);
}

}  // namespace

void ConnectionDensities(const Scene& scene, const std::vector<Vertex>& light, int s,
                         const Vertex* qs, const std::vector<Vertex>& camera, int t,
                         const Vertex& pt, const RGB& Tc, PathDensities* d) {
    const int n = s + t;
    d->Resize(n);
    for (int i = 0; i < s; ++i) {
        const Vertex& v = (i == s - 1) ? *qs : light[size_t(i)];
        d->pL[size_t(i)] = v.pdfFwd;
        d->pE[size_t(i)] = v.pdfRev;
        d->delta[size_t(i)] = v.delta;
    }
    for (int j = 0; j < t; ++j) {
        const Vertex& v = (j == t - 1) ? pt : camera[size_t(j)];
        d->pE[size_t(n - 1 - j)] = v.pdfFwd;
        d->pL[size_t(n - 1 - j)] = v.pdfRev;
        d->delta[size_t(n - 1 - j)] = v.delta;
    }
    const Vertex* ptMinus = t >= 2 ? &camera[size_t(t - 2)] : nullptr;
    if (s >= 1) {
        d->pE[size_t(s - 1)] =
            PdfTo(scene, pt, ptMinus, *qs, Tc, TransportMode::Radiance);
        if (s >= 2)
            d->pE[size_t(s - 2)] = PdfTo(scene, *qs, &pt, light[size_t(s - 2)], qs->T,
                                         TransportMode::Radiance);
    }
    if (s == 0) {
        d->pL[0] = LightOriginDensity(scene, pt);
        if (ptMinus) d->pL[1] = LightDensityOfNext(scene, pt, *ptMinus, pt.T);
    } else {
        const Vertex* qsMinus = s >= 2 ? &light[size_t(s - 2)] : nullptr;
        d->pL[size_t(s)] = PdfTo(scene, *qs, qsMinus, pt, Tc, TransportMode::Importance);
        if (ptMinus)
            d->pL[size_t(s + 1)] =
                PdfTo(scene, pt, qs, *ptMinus, pt.T, TransportMode::Importance);
    }
    d->pL[size_t(n - 1)] = 0;  // the pinhole cannot be hit
    d->delta[0] = 0;           // x_0 emits; how the subpath went on from it is no matter
}

namespace {

/// s = 0: the camera subpath's last vertex emits.
std::optional<Contribution> ConnectEmitter(const WalkContext& ctx,
                                           const std::vector<Vertex>& camera, int t,
                                           int infiniteLight, PathDensities* d) {
    Vertex pt = camera[size_t(t - 1)];
    if (pt.infinite) {
        if (infiniteLight < 0) return std::nullopt;
        pt.light = ctx.scene.Lights()[size_t(infiniteLight)].get();
        pt.lightIndex = infiniteLight;
        if (pt.light->IsDelta()) return std::nullopt;
    }
    if (!pt.light) return std::nullopt;
    Contribution c;
    c.L = pt.beta * EmissionFactor(pt, camera[size_t(t - 2)]);
    if (c.L.IsBlack()) return std::nullopt;
    ConnectionDensities(ctx.scene, {}, 0, nullptr, camera, t, pt, RGB(1), d);
    c.weight = MisWeight(*d, 0);
    if (pt.infinite) c.sampledLight = pt;
    return c;
}

/// t = 1: the eye sees qs (a light subpath vertex, or a light sampled from the eye).
std::optional<Contribution> ConnectEye(const WalkContext& ctx,
                                       const std::vector<Vertex>& light, int s,
                                       const std::vector<Vertex>& camera,
                                       PathDensities* d) {
    const Vertex& eye = camera[0];
    Contribution c;
    if (s == 1) {
        std::optional<SampledLight> sl = SampleLightVertex(ctx, eye);
        if (!sl) return std::nullopt;
        c.sampledLight = sl->vertex;
    }
    const Vertex& qs = s == 1 ? *c.sampledLight : light[size_t(s - 1)];
    if (qs.delta) return std::nullopt;
    std::optional<Vec2> raster =
        ctx.scene.GetCamera().RasterPosition(DirectionTo(eye, qs));
    if (!raster) return std::nullopt;
    RGB f = s == 1 ? EmissionFactor(qs, eye)
                   : ScatterFactor(ctx.scene, qs, light[size_t(s - 2)], eye);
    RGB L =
        qs.beta * f * EdgeFactor(qs, eye, RGB(1)) * ImportanceFactor(ctx.scene, eye, qs);
    if (L.IsBlack()) return std::nullopt;
    c.Tconn = ConnectionTransmittance(ctx, eye, qs);
    c.L = L * c.Tconn;
    if (c.L.IsBlack()) return std::nullopt;
    ConnectionDensities(ctx.scene, light, s, &qs, camera, 1, eye,
                        PdfT(ctx, eye, qs, c.Tconn), d);
    c.weight = MisWeight(*d, s);
    c.splat = true;
    c.pRaster = *raster;
    return c;
}

/// s >= 1, t >= 2: an edge between qs and pt (qs sampled afresh when s = 1).
std::optional<Contribution> ConnectInner(const WalkContext& ctx,
                                         const std::vector<Vertex>& light, int s,
                                         const std::vector<Vertex>& camera, int t,
                                         PathDensities* d) {
    const Vertex& pt = camera[size_t(t - 1)];
    const Vertex& ptMinus = camera[size_t(t - 2)];
    if (pt.delta || pt.infinite) return std::nullopt;
    Contribution c;
    if (s == 1) {
        std::optional<SampledLight> sl = SampleLightVertex(ctx, pt);
        if (!sl) return std::nullopt;
        c.sampledLight = sl->vertex;
    }
    const Vertex& qs = s == 1 ? *c.sampledLight : light[size_t(s - 1)];
    if (qs.delta) return std::nullopt;
    RGB fq = s == 1 ? EmissionFactor(qs, pt)
                    : ScatterFactor(ctx.scene, qs, light[size_t(s - 2)], pt);
    RGB fp = ScatterFactor(ctx.scene, pt, qs, ptMinus);
    RGB L = qs.beta * fq * EdgeFactor(qs, pt, RGB(1)) * fp * pt.beta;
    if (L.IsBlack()) return std::nullopt;
    c.Tconn = ConnectionTransmittance(ctx, pt, qs);
    c.L = L * c.Tconn;
    if (c.L.IsBlack()) return std::nullopt;
    ConnectionDensities(ctx.scene, light, s, &qs, camera, t, pt,
                        PdfT(ctx, pt, qs, c.Tconn), d);
    c.weight = MisWeight(*d, s);
    return c;
}

}  // namespace

std::optional<Contribution> Connect(const WalkContext& ctx,
                                    const std::vector<Vertex>& light, int s,
                                    const std::vector<Vertex>& camera, int t,
                                    int infiniteLight, PathDensities* densities) {
    thread_local PathDensities scratch;
    PathDensities* d = densities ? densities : &scratch;
    if (t < 1 || s < 0 || t > int(camera.size()) || s > int(light.size()))
        return std::nullopt;
    if (s == 0)
        return t >= 2 ? ConnectEmitter(ctx, camera, t, infiniteLight, d) : std::nullopt;
    if (s >= 2 && light[size_t(s - 1)].infinite) return std::nullopt;
    if (t == 1) return ConnectEye(ctx, light, s, camera, d);
    return ConnectInner(ctx, light, s, camera, t, d);
}

std::vector<Vertex> FullPath(const std::vector<Vertex>& light, int s,
                             const std::vector<Vertex>& camera, int t,
                             const Contribution& c) {
    std::vector<Vertex> path;
    for (int i = 0; i < s; ++i)
        path.push_back(s == 1 && c.sampledLight ? *c.sampledLight : light[size_t(i)]);
    for (int j = t - 1; j >= 0; --j)
        path.push_back(s == 0 && j == t - 1 && c.sampledLight ? *c.sampledLight
                                                              : camera[size_t(j)]);
    return path;
}

}  // namespace mlt
