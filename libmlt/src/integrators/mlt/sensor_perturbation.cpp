#include "mlt/integrators/mlt/sensor_perturbation.h"

#include <cmath>

#include "mlt/core/fault.h"
#include "mlt/integrators/mlt/perturbation.h"

namespace mlt {

int SensorPerturbation::ReconnectionVertex(const MltPath& x) {
    const int k = x.Vertices() - 1;
    if (k < 2) return -1;
    int j = k - 1;
    while (j > 0 && x.v[size_t(j)].delta) --j;
    if (j == 0) {
        const Vertex& light = x.v[0];
        return light.light && light.IsOnSurface() && !light.IsDeltaLight() ? 0 : -1;
    }
    return x.v[size_t(j - 1)].delta ? -1 : j;
}

namespace {

/// y from x and the retraced section x_k-1 .. x_j (in trace order, from the eye).
std::optional<MltPath> Assemble(const Sampler& s, const MltPath& x, int j,
                                const Retraced& r) {
    const int k = x.Vertices() - 1;
    MltPath y;
    y.v.assign(x.v.begin(), x.v.begin() + j);
    y.T.assign(x.T.begin(), x.T.begin() + std::max(0, j - 1));
    const Vertex& yj = r.v.back();
    if (j == 0) {
        if (!yj.light || yj.IsDeltaLight()) return std::nullopt;
    } else {
        RGB T = VisibleEdgeT(s, x.v[size_t(j - 1)], yj);
        if (T.IsBlack()) return std::nullopt;
        y.T.push_back(T);
    }
    for (size_t i = r.v.size(); i-- > 0;) y.v.push_back(r.v[i]);
    for (size_t i = r.T.size(); i-- > 0;) y.T.push_back(r.T[i]);
    y.v.push_back(x.v[size_t(k)]);
    y.v[0].delta = false;
    return y;
}

}  // namespace

std::optional<MltPath> SensorPerturbation::Propose(const Sampler& s,
                                                   const MltPath& x) const {
    const int j = ReconnectionVertex(x);
    if (j < 0) return std::nullopt;
    const int k = x.Vertices() - 1;
    const MltSettings& st = s.ctx.settings;
    const Camera& camera = s.ctx.scene.GetCamera();
    double D = SamplePerturbationSize(st.dmin, st.dmax, s.rng.Uniform());
    double phi = 2 * M_PI * double(s.rng.Uniform());
    Vec2 raster(float(x.pRaster.x + D * std::cos(phi)),
                float(x.pRaster.y + D * std::sin(phi)));
    if (!(raster.x >= 0 && raster.x < camera.Width() && raster.y >= 0 &&
          raster.y < camera.Height()))
        return std::nullopt;
    Vec3 w = camera.GenerateRay(raster).d;
    std::optional<Retraced> r =
        Retrace(s, x.Eye(), w, RetraceSteps(x, k - 1, j, -1), TransportMode::Radiance);
    if (!r) return std::nullopt;
    return Assemble(s, x, j, *r);
}

double SensorPerturbation::Transition(const MltContext& ctx, const MltPath& x,
                                      const MltPath& y) const {
    const int n = x.Vertices(), k = n - 1, j = ReconnectionVertex(x);
    if (j < 0 || y.Vertices() != n || ReconnectionVertex(y) != j) return 0;
    for (int i = 0; i < j; ++i)
        if (!SameVertex(x.v[size_t(i)], y.v[size_t(i)])) return 0;
    const Camera& camera = ctx.scene.GetCamera();
    const double dx = double(y.pRaster.x) - x.pRaster.x,
                 dy = double(y.pRaster.y) - x.pRaster.y;
    const double D = std::sqrt(dx * dx + dy * dy);
    const double q =
        PerturbationSizePdf(D, ctx.settings.dmin, ctx.settings.dmax) / (2 * M_PI * D);
    if (!(q > 0)) return 0;
    double pixelsPerSteradian =
        double(camera.Width()) * camera.Height() *
        camera.DirectionPdf(DirectionTo(y.Eye(), y.v[size_t(k - 1)]));
    if (FaultActive(Fault::SensorJacobian)) pixelsPerSteradian = 1;
    return q * pixelsPerSteradian * GeometricDensity(y.v, k - 1, j, -1);
}

}  // namespace mlt
