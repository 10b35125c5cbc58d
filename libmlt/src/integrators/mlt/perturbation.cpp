#include "mlt/integrators/mlt/perturbation.h"

#include <cmath>

#include "mlt/geometry/ray_caster.h"

namespace mlt {

double SamplePerturbationSize(double dmin, double dmax, float u) {
    return dmin * std::pow(dmax / dmin, double(u));
}

double PerturbationSizePdf(double D, double dmin, double dmax) {
    if (!(D >= dmin && D <= dmax)) return 0;
    return 1 / (D * std::log(dmax / dmin));
}

bool Reflects(const Vertex& v, const Vec3& wa, const Vec3& wb) {
    return Dot(v.ng, wa) * Dot(v.ng, wb) > 0;
}

namespace {

/// The singular lobe of `v` for the incoming unit direction wo: reflection (the first
/// lobe) or transmission (the last), as SingularLobePdf picks them.
std::optional<BsdfSample> SampleLobe(const Vertex& v, const Vec3& wo, bool reflect,
                                     TransportMode mode) {
    Vec3 woLocal = v.frame.ToLocal(wo);
    float uLobe = reflect ? 0.0f : kOneMinusEpsilon;
    std::optional<BsdfSample> bs = v.bsdf->Sample(woLocal, uLobe, Vec2(0.5f, 0.5f), mode);
    if (!bs || !bs->singular || !(bs->pdf > 0) || bs->f.IsBlack()) return std::nullopt;
    if ((bs->wi.z * woLocal.z > 0) != reflect) return std::nullopt;
    return bs;
}

/// One retrace step from `from` along w: the vertex, and the edge's transmittance.
std::optional<Vertex> RetraceVertex(const Sampler& s, const Vertex& from, const Vec3& w,
                                    const RetraceStep& step, RGB* T) {
    const Scene& scene = s.ctx.scene;
    ++s.rays;
    Ray ray = LengthSquared(from.ng) > 0 ? SpawnRay(from.p, from.ng, w) : Ray(from.p, w);
    std::optional<SurfaceInteraction> si = scene.Intersect(ray);
    Vertex v;
    if (step.pattern->type == VertexType::Medium) {
        if (si && Distance(from.p, si->p) <= step.distance) return std::nullopt;
        Vec3 p = from.p + w * step.distance;
        MediumPoint mp = s.ctx.media.At(p);
        if (mp.count == 0) return std::nullopt;  // left the medium
        v = MediumVertex(p, mp, RGB(1));
    } else {
        if (!si) return std::nullopt;
        v = SurfaceVertex(*si, RGB(1));
        v.delta = IsSingularSurface(v);
        if (v.delta != step.pattern->delta) return std::nullopt;
    }
    *T = s.ctx.media.Transmittance(from.p, v.p);
    if (T->IsBlack()) return std::nullopt;
    return v;
}

}  // namespace

std::optional<Retraced> Retrace(const Sampler& s, const Vertex& origin, Vec3 w,
                                const std::vector<RetraceStep>& steps,
                                TransportMode mode) {
    Retraced out;
    out.v.reserve(steps.size());
    for (size_t i = 0; i < steps.size(); ++i) {
        const Vertex& from = i == 0 ? origin : out.v.back();
        RGB T;
        std::optional<Vertex> v = RetraceVertex(s, from, w, steps[i], &T);
        if (!v) return std::nullopt;
        out.v.push_back(*v);
        out.T.push_back(T);
        if (!out.v.back().delta) continue;
        // The same lobe again: the next direction, and the vertex's lobe fields.
        Vertex& d = out.v.back();
        std::optional<BsdfSample> bs = SampleLobe(d, -w, steps[i].reflect, mode);
        if (!bs) return std::nullopt;
        d.fDelta = bs->f;
        d.deltaPdf = bs->pdf;
        w = Normalize(d.frame.ToWorld(bs->wi));
    }
    return out;
}

double GeometricDensity(const std::vector<Vertex>& v, int first, int last, int step) {
    double p = 1;
    for (int i = first;; i += step) {
        const Vertex& prev = v[size_t(i - step)];
        const Vertex& at = v[size_t(i)];
        double d2 = double(DistanceSquared(prev.p, at.p));
        p *= double(CosAt(at, DirectionTo(prev, at))) / d2;
        if (i == last) break;
    }
    return p;
}

double RefractionJacobians(const std::vector<Vertex>& v, int first, int last) {
    double J = 1;
    for (int i = first; i <= last; ++i) {
        const Vertex& at = v[size_t(i)];
        if (at.delta)
            J *= RefractionJacobian(at, DirectionTo(at, v[size_t(i - 1)]),
                                    DirectionTo(at, v[size_t(i + 1)]));
    }
    return J;
}

std::vector<RetraceStep> RetraceSteps(const MltPath& x, int first, int last, int step) {
    std::vector<RetraceStep> steps;
    for (int i = first;; i += step) {
        const Vertex& v = x.v[size_t(i)];
        RetraceStep st;
        st.pattern = &v;
        const Vertex& prev = x.v[size_t(i - step)];
        if (v.delta)
            st.reflect =
                Reflects(v, DirectionTo(v, prev), DirectionTo(v, x.v[size_t(i + step)]));
        if (v.type == VertexType::Medium) st.distance = Distance(prev.p, v.p);
        steps.push_back(st);
        if (i == last) break;
    }
    return steps;
}

}  // namespace mlt
