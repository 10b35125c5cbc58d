#include "mlt/integrators/mlt/propagation_perturbation.h"

#include <cmath>

#include "mlt/integrators/mlt/perturbation.h"

namespace mlt {

bool PropagationPerturbation::Applies(const MltPath& x) {
    const int n = x.Vertices();
    return n >= 3 && x.v[size_t(n - 2)].type == VertexType::Medium &&
           !x.v[size_t(n - 3)].infinite;
}

double PropagationPerturbation::Scale(const MltContext& ctx, const MltPath& x) {
    return double(ctx.PixelAngle()) *
           Distance(x.v[size_t(x.Vertices() - 2)].p, x.Eye().p);
}

std::optional<MltPath> PropagationPerturbation::Propose(const Sampler& s,
                                                        const MltPath& x) const {
    if (!Applies(x)) return std::nullopt;
    const int k = x.Vertices() - 1;
    const Vertex& from = x.v[size_t(k - 2)];
    const Vertex& old = x.v[size_t(k - 1)];
    const Vertex& eye = x.Eye();
    const Vec3 u = Normalize(old.p - from.p);
    const double r = Distance(old.p, from.p), scale = Scale(s.ctx, x);
    double D = SamplePerturbationSize(scale * s.ctx.settings.dmin,
                                      scale * s.ctx.settings.dmax, s.rng.Uniform());
    const double rNew = s.rng.Uniform() < 0.5f ? r - D : r + D;
    if (!(rNew > 0)) return std::nullopt;
    const Vec3 p = from.p + u * float(rNew);
    MediumPoint mp = s.ctx.media.At(p);
    if (mp.count == 0) return std::nullopt;  // left the medium
    const Scene& scene = s.ctx.scene;
    // Moving beyond x_k-1 extends the edge from x_k-2: check the extension.
    if (rNew > r) {
        ++s.rays;
        if (!scene.Unoccluded(old.p, old.ng, p, Vec3(0))) return std::nullopt;
    }
    ++s.rays;
    if (!scene.Unoccluded(p, Vec3(0), eye.p, eye.ng)) return std::nullopt;
    MltPath y = x;
    y.v[size_t(k - 1)] = MediumVertex(p, mp, RGB(1));
    y.T[size_t(k - 2)] = s.ctx.media.Transmittance(from.p, p);
    y.T[size_t(k - 1)] = s.ctx.media.Transmittance(p, eye.p);
    return y;
}

double PropagationPerturbation::Transition(const MltContext& ctx, const MltPath& x,
                                           const MltPath& y) const {
    const int n = x.Vertices(), k = n - 1;
    if (!Applies(x) || !Applies(y) || y.Vertices() != n) return 0;
    for (int i = 0; i < n; ++i)
        if (i != k - 1 && !SameVertex(x.v[size_t(i)], y.v[size_t(i)])) return 0;
    const Vec3& from = x.v[size_t(k - 2)].p;
    const Vec3 dx = x.v[size_t(k - 1)].p - from, dy = y.v[size_t(k - 1)].p - from;
    const double rx = Length(dx), ry = Length(dy);
    // y_k-1 must lie on the ray from x_k-2 through x_k-1, up to the rounding of float
    // positions (relative to the coordinates' size, so that dense media and scenes far
    // from the origin keep the move).
    const float slack = 1e-5f * (MaxComponent(Abs(from)) + float(ry)) + 1e-30f;
    if (!(Dot(dx, dy) > 0) || Length(dx * float(ry / rx) - dy) > slack) return 0;
    const double scale = Scale(ctx, x);
    const double q =
        0.5 * PerturbationSizePdf(std::abs(ry - rx), scale * ctx.settings.dmin,
                                  scale * ctx.settings.dmax);
    return q / (ry * ry);
}

}  // namespace mlt
