#include "mlt/path/connect.h"

#include "mlt/core/math.h"
#include "mlt/geometry/ray_caster.h"
#include "mlt/path/measurement.h"
#include "mlt/path/media_segment.h"

namespace mlt {
namespace {

/// Visibility and transmittance between two vertices (b may be at infinity); zero when
/// occluded. The transmittance is the propagation model's estimate.
RGB ConnectionTransmittance(const WalkContext& ctx, const Vertex& a, const Vertex& b) {
    ++ctx.rays;
    if (b.infinite) {
        if (ctx.scene.Occluded(SpawnRay(a.p, a.ng, -b.wInf))) return RGB(0);
    } else if (!ctx.scene.Unoccluded(a.p, a.ng, b.p, b.ng)) {
        return RGB(0);
    }
    return ctx.media.Transmittance(a, b, ctx.rng);
}

/// The transmittance densities use on the connection edge.
RGB PdfT(const WalkContext& ctx, const Vertex& a, const Vertex& b, const RGB& estimate) {
    return ctx.media.DensityT(a, b, estimate);
}

}  // namespace

namespace {

/// The densities a connection changes (pbrt-v3 16.3.4), for qs = x_{s-1}, pt = x_s.
struct ConnectionChange {
    double qsE = 0;       // pE[s-1]: qs sampled from the camera side (s >= 1)
    double qsMinusE = 0;  // pE[s-2] (s >= 2)
    double ptL = 0;       // pL[s]: pt from the light side (for s = 0 its origin density)
    double ptMinusL = 0;  // pL[s+1] (t >= 2)
};

ConnectionChange ChangedDensities(const Scene& scene, const std::vector<Vertex>& light,
                                  int s, const Vertex* qs,
                                  const std::vector<Vertex>& camera, int t,
                                  const Vertex& pt, const RGB& Tc) {
    ConnectionChange c;
    const Vertex* ptMinus = t >= 2 ? &camera[size_t(t - 2)] : nullptr;
    if (s >= 1) {
        c.qsE = PdfTo(scene, pt, ptMinus, *qs, Tc, TransportMode::Radiance);
        if (s >= 2)
            c.qsMinusE = PdfTo(scene, *qs, &pt, light[size_t(s - 2)], qs->T,
                               TransportMode::Radiance);
    }
    if (s == 0) {
        c.ptL = LightOriginDensity(scene, pt);
        if (ptMinus) c.ptMinusL = LightDensityOfNext(scene, pt, *ptMinus, pt.T);
    } else {
        const Vertex* qsMinus = s >= 2 ? &light[size_t(s - 2)] : nullptr;
        c.ptL = PdfTo(scene, *qs, qsMinus, pt, Tc, TransportMode::Importance);
        if (ptMinus)
            c.ptMinusL = PdfTo(scene, pt, qs, *ptMinus, pt.T, TransportMode::Importance);
    }
    if (t == 1) c.ptL = 0;  // the pinhole cannot be hit
    if (t == 2) c.ptMinusL = 0;
    return c;
}

/// r^2 (possible + inner): one more strategy nested around the ones further out.
double Nest(double num, double den, bool possible, double inner) {
    if (num == 0) return 0;
    if (!(den > 0)) return kInfinity;
    double r = num / den;
    return r * r * ((possible ? 1 : 0) + inner);
}

/// The power-heuristic weight of strategy (s, t) from the changed densities and the
/// subpaths' partial sums (Vertex::misSum), in O(1). Equals MisWeight (path/mis.h).
double FastMisWeight(const std::vector<Vertex>& light, int s, const Vertex* qs,
                     const std::vector<Vertex>& camera, int t, const Vertex& pt,
                     const ConnectionChange& c) {
    // Light side: strategies s-1, s-2, then those the light subpath summed already.
    // x0 counts as non-singular (it emits); qs and pt are non-singular by now.
    auto singular = [&](int k) { return k > 0 && light[size_t(k)].delta; };
    double lightSum = 0, cameraSum = 0;
    if (s >= 1) {
        double inner = 0;
        if (s >= 2) {
            bool possible = !singular(s - 2) && (s == 2 || !singular(s - 3));
            double further = s >= 3 ? light[size_t(s - 3)].misSum : 0;
            inner = Nest(c.qsMinusE, light[size_t(s - 2)].pdfFwd, possible, further);
        }
        lightSum = Nest(c.qsE, qs->pdfFwd, s == 1 || !singular(s - 2), inner);
    }
    // Camera side: strategies s+1, s+2, then the camera subpath's sums.
    if (t >= 2) {
        const Vertex& ptMinus = camera[size_t(t - 2)];
        double inner = 0;
        if (t >= 3) {
            bool possible = !ptMinus.delta && !camera[size_t(t - 3)].delta;
            inner =
                Nest(c.ptMinusL, ptMinus.pdfFwd, possible, camera[size_t(t - 3)].misSum);
        }
        cameraSum = Nest(c.ptL, pt.pdfFwd, !ptMinus.delta, inner);
    }
    double sum = 1 + lightSum + cameraSum;
    return std::isfinite(sum) ? 1 / sum : 0;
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
    ConnectionChange c = ChangedDensities(scene, light, s, qs, camera, t, pt, Tc);
    if (s >= 1) d->pE[size_t(s - 1)] = c.qsE;
    if (s >= 2) d->pE[size_t(s - 2)] = c.qsMinusE;
    d->pL[size_t(s)] = c.ptL;
    if (t >= 2) d->pL[size_t(s + 1)] = c.ptMinusL;
    d->pL[size_t(n - 1)] = 0;  // the pinhole cannot be hit
    d->delta[0] = 0;           // x_0 emits; how the subpath went on from it is no matter
}

namespace {

/// The MIS weight of strategy (s, t) in O(1); the full path's densities too when `d`
/// is given (tests).
double Weigh(const Scene& scene, const std::vector<Vertex>& light, int s,
             const Vertex* qs, const std::vector<Vertex>& camera, int t, const Vertex& pt,
             const RGB& Tc, PathDensities* d) {
    if (d) ConnectionDensities(scene, light, s, qs, camera, t, pt, Tc, d);
    ConnectionChange c = ChangedDensities(scene, light, s, qs, camera, t, pt, Tc);
    return FastMisWeight(light, s, qs, camera, t, pt, c);
}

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
    c.weight = Weigh(ctx.scene, {}, 0, nullptr, camera, t, pt, RGB(1), d);
    if (pt.infinite) c.sampledLight = pt;
    return c;
}

/// The shares of free flight and equiangular sampling (MediaSegment::SharesAt) in
/// the medium vertex x on ray `from` of `rays` (the ray from the subpath's vertex
/// `from`), joined to y (of light `lightIndex`, or -1): all free flight's without
/// ctx.equiangular or where the ray has no equiangular technique.
MediaSegment::Shares RayShares(const WalkContext& ctx, const std::vector<WalkRay>* rays,
                               int from, const Vertex& x, int lightIndex, const Vec3& y) {
    if (!ctx.equiangular || !ctx.equiangular->Any() || !rays ||
        size_t(from) >= rays->size())
        return {};
    const WalkRay& wr = (*rays)[size_t(from)];
    if (!wr.equiangular) return {};
    const MediaSegment seg(ctx.scene, *ctx.equiangular, wr.ray, wr.ray.tMax);
    return seg.SharesAt(lightIndex, y, Dot(x.p - wr.ray.o, wr.ray.d));
}

/// Next-event estimation from x on camera ray `from` towards the light vertex.
MediaSegment::Shares NextEventShares(const WalkContext& ctx, int from, const Vertex& x,
                                     const Vertex& lightVertex) {
    return RayShares(ctx, ctx.cameraRays, from, x, lightVertex.lightIndex, lightVertex.p);
}

/// The connection of x on light ray `from` to the camera-side vertex pt
/// (ConnectEquiangularLight).
MediaSegment::Shares ConnectionShares(const WalkContext& ctx, int from, const Vertex& x,
                                      const Vertex& pt) {
    return RayShares(ctx, ctx.lightRays, from, x, -1, pt.p);
}

/// Light tracing's end (t = 1): the eye sees qs, the last light-side vertex (a light
/// vertex when s = 1): c's splat, L, Tconn and weight (without a technique's share).
/// False when nothing arrives.
bool JoinEye(const WalkContext& ctx, const std::vector<Vertex>& light, int s,
             const Vertex& qs, const std::vector<Vertex>& camera, Contribution* c,
             PathDensities* d) {
    const Vertex& eye = camera[0];
    std::optional<Vec2> raster =
        ctx.scene.GetCamera().RasterPosition(DirectionTo(eye, qs));
    if (!raster) return false;
    const RGB f = s == 1 ? EmissionFactor(qs, eye)
                         : ScatterFactor(ctx.scene, qs, light[size_t(s - 2)], eye);
    const RGB L =
        qs.beta * f * EdgeFactor(qs, eye, RGB(1)) * ImportanceFactor(ctx.scene, eye, qs);
    if (L.IsBlack()) return false;
    c->Tconn = ConnectionTransmittance(ctx, eye, qs);
    c->L = L * c->Tconn;
    if (c->L.IsBlack()) return false;
    c->weight =
        Weigh(ctx.scene, light, s, &qs, camera, 1, eye, PdfT(ctx, eye, qs, c->Tconn), d);
    c->splat = true;
    c->pRaster = *raster;
    return true;
}

/// The edge between qs (the last light-side vertex, a light vertex when s = 1) and pt
/// (the last camera-side vertex, after camera[t-2]): c's L, Tconn and weight (without a
/// technique's share). False when nothing arrives.
bool JoinCamera(const WalkContext& ctx, const std::vector<Vertex>& light, int s,
                const Vertex& qs, const std::vector<Vertex>& camera, int t,
                const Vertex& pt, Contribution* c, PathDensities* d) {
    const Vertex& ptMinus = camera[size_t(t - 2)];
    const RGB fq = s == 1 ? EmissionFactor(qs, pt)
                          : ScatterFactor(ctx.scene, qs, light[size_t(s - 2)], pt);
    const RGB fp = ScatterFactor(ctx.scene, pt, qs, ptMinus);
    const RGB L = qs.beta * fq * EdgeFactor(qs, pt, RGB(1)) * fp * pt.beta;
    if (L.IsBlack()) return false;
    c->Tconn = ConnectionTransmittance(ctx, pt, qs);
    c->L = L * c->Tconn;
    if (c->L.IsBlack()) return false;
    c->weight =
        Weigh(ctx.scene, light, s, &qs, camera, t, pt, PdfT(ctx, pt, qs, c->Tconn), d);
    return true;
}

/// t = 1: the eye sees qs (a light subpath vertex, or a light sampled from the eye).
std::optional<Contribution> ConnectEye(const WalkContext& ctx,
                                       const std::vector<Vertex>& light, int s,
                                       const std::vector<Vertex>& camera,
                                       PathDensities* d) {
    const Vertex& eye = camera[0];
    Contribution c;
    if (s == 1) {
        std::optional<SampledLight> sl = SampleLightVertex(ctx, eye, 0);
        if (!sl) return std::nullopt;
        c.sampledLight = sl->vertex;
    }
    const Vertex& qs = s == 1 ? *c.sampledLight : light[size_t(s - 1)];
    if (qs.delta || !JoinEye(ctx, light, s, qs, camera, &c, d)) return std::nullopt;
    if (s >= 2 && qs.type == VertexType::Medium)
        c.weight *= ConnectionShares(ctx, s - 2, qs, eye).freeFlight;
    return c;
}

/// s >= 1, t >= 2: an edge between qs and pt (qs sampled afresh when s = 1).
std::optional<Contribution> ConnectInner(const WalkContext& ctx,
                                         const std::vector<Vertex>& light, int s,
                                         const std::vector<Vertex>& camera, int t,
                                         PathDensities* d) {
    const Vertex& pt = camera[size_t(t - 1)];
    if (pt.delta || pt.infinite) return std::nullopt;
    Contribution c;
    if (s == 1) {
        std::optional<SampledLight> sl = SampleLightVertex(ctx, pt, t - 1);
        if (!sl) return std::nullopt;
        c.sampledLight = sl->vertex;
    }
    const Vertex& qs = s == 1 ? *c.sampledLight : light[size_t(s - 1)];
    if (qs.delta || !JoinCamera(ctx, light, s, qs, camera, t, pt, &c, d))
        return std::nullopt;
    if (s == 1 && pt.type == VertexType::Medium)
        c.weight *= NextEventShares(ctx, t - 2, pt, qs).freeFlight;
    if (s >= 2 && qs.type == VertexType::Medium)
        c.weight *= ConnectionShares(ctx, s - 2, qs, pt).freeFlight;
    return c;
}

/// The camera-side vertex at distance t of `ray`, with the walk's throughput to it
/// (T / pdf, pdf the equiangular density) and its density as a free flight would have
/// sampled it (bdpt's p for s = 1); `T` receives the edge's transmittance estimate.
/// Empty where no medium is.
std::optional<Vertex> EquiangularVertex(const WalkContext& ctx,
                                        const std::vector<Vertex>& path,
                                        TransportMode mode, const WalkRay& ray, float t,
                                        double pdf, RGB* T) {
    const Vertex& from = path[size_t(ray.from)];
    const Vec3 p = ray.ray(t);
    Vertex x = MediumVertex(p, ctx.media.PointAt(p), RGB(0));
    if (x.mp.count == 0) return std::nullopt;
    *T = ctx.media.Transmittance(from, x, ctx.rng);
    if (T->IsBlack()) return std::nullopt;
    x.beta = ray.beta * *T / float(pdf);
    x.T = ctx.media.DensityT(from, x, *T);
    const Vertex* back = ray.from >= 1 ? &path[size_t(ray.from - 1)] : nullptr;
    x.pdfFwd = ForwardDensity(ctx.scene, mode, back, from, x);
    return x;
}

}  // namespace

std::optional<Contribution> ConnectEquiangular(const WalkContext& ctx,
                                               const std::vector<Vertex>& camera,
                                               const WalkRay& ray, PathDensities* d) {
    if (!ctx.equiangular || !ctx.equiangular->Any() || !ray.equiangular)
        return std::nullopt;
    const int t = ray.from + 2, bounce = t - 1;
    const PixelSampler& sm = ctx.sampler;
    const LightSampler::Choice choice = ctx.scene.GetLightSampler().Sample(
        sm, SampleDim(bounce, SampleUse::EquiangularChoice));
    const Vec2 u = sm.Get2D(SampleDim(bounce, SampleUse::EquiangularPoint));
    const float uc = sm.Get1D(SampleDim(bounce, SampleUse::EquiangularSub)),
                ut = sm.Get1D(SampleDim(bounce, SampleUse::EquiangularDistance));
    if (choice.index < 0 || choice.pmf == 0 || !ctx.equiangular->IsTarget(choice.index))
        return std::nullopt;
    const Light& light = ctx.equiangular->LightAt(choice.index);
    const std::optional<Vec3> y = light.SamplePoint(u, uc);
    if (!y) return std::nullopt;
    const MediaSegment seg(ctx.scene, *ctx.equiangular, ray.ray, ray.ray.tMax);
    const std::optional<Equiangular> es = seg.Towards(choice.index, *y);
    const std::optional<float> dist = es ? es->Sample(ut) : std::nullopt;
    if (!dist) return std::nullopt;
    const Vec3 p = ray.ray(*dist);
    std::optional<LightLiSample> ls = light.SampleLi(p, u, uc);  // reaches y
    std::optional<SampledLight> sl =
        ls ? LightVertexOf(ctx.scene, choice.index, *ls) : std::nullopt;
    if (!sl) return std::nullopt;
    Contribution c;
    c.sampledLight = sl->vertex;
    RGB T0;
    c.cameraVertex = EquiangularVertex(ctx, camera, TransportMode::Radiance, ray, *dist,
                                       es->Pdf(*dist), &T0);
    if (!c.cameraVertex) return std::nullopt;
    if (!JoinCamera(ctx, {}, 1, *c.sampledLight, camera, t, *c.cameraVertex, &c, d))
        return std::nullopt;
    c.weight *= seg.SharesAt(choice.index, *y, *dist).equiangular;
    return c;
}

std::optional<Contribution> ConnectEquiangularLight(const WalkContext& ctx,
                                                    const std::vector<Vertex>& light,
                                                    const WalkRay& ray,
                                                    const std::vector<Vertex>& camera,
                                                    int t, PathDensities* d) {
    if (!ctx.equiangular || !ctx.equiangular->Any() || !ray.equiangular || t < 1)
        return std::nullopt;
    const Vertex& pt = camera[size_t(t - 1)];
    if (pt.delta || pt.infinite) return std::nullopt;
    const int s = ray.from + 2;
    const MediaSegment seg(ctx.scene, *ctx.equiangular, ray.ray, ray.ray.tMax);
    const std::optional<Equiangular> es = seg.Towards(-1, pt.p);
    const std::optional<float> dist = es ? es->Sample(ctx.rng.Uniform()) : std::nullopt;
    if (!dist) return std::nullopt;
    Contribution c;
    RGB T0;
    c.lightVertex = EquiangularVertex(ctx, light, TransportMode::Importance, ray, *dist,
                                      es->Pdf(*dist), &T0);
    if (!c.lightVertex) return std::nullopt;
    const Vertex& qs = *c.lightVertex;
    if (!(t == 1 ? JoinEye(ctx, light, s, qs, camera, &c, d)
                 : JoinCamera(ctx, light, s, qs, camera, t, pt, &c, d)))
        return std::nullopt;
    c.weight *= seg.SharesAt(-1, pt.p, *dist).equiangular;
    return c;
}

std::optional<Contribution> Connect(const WalkContext& ctx,
                                    const std::vector<Vertex>& light, int s,
                                    const std::vector<Vertex>& camera, int t,
                                    int infiniteLight, PathDensities* densities) {
    PathDensities* d = densities;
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
    for (int i = 0; i < s; ++i) {
        if (i == s - 1 && c.lightVertex)
            path.push_back(*c.lightVertex);
        else
            path.push_back(s == 1 && c.sampledLight ? *c.sampledLight : light[size_t(i)]);
    }
    for (int j = t - 1; j >= 0; --j) {
        if (j == t - 1 && c.cameraVertex)
            path.push_back(*c.cameraVertex);
        else
            path.push_back(s == 0 && j == t - 1 && c.sampledLight ? *c.sampledLight
                                                                  : camera[size_t(j)]);
    }
    return path;
}

}  // namespace mlt
