#include "mlt/path/propagation.h"

#include "mlt/core/math.h"

namespace mlt {

// ---- MarcherPropagation ------------------------------------------------------------

MarcherPropagation::MarcherPropagation(const MediaSet& media) : media_(media) {
    if (!media.Empty() && media.Settings().method == MarchMethod::Delta)
        cells_.emplace(media, media.Settings().stepVoxels);
}

Flight MarcherPropagation::SampleFreeFlight(const Vertex& from, const Ray& ray,
                                            const SurfaceInteraction* hit,
                                            Rng& rng) const {
    Flight f;
    if (media_.Empty()) return f;
    if (from.infinite) {
        f.prefix = media_.Transmittance(Ray(from.p, -ray.d), kInfinity, rng);
        if (f.prefix.IsBlack()) {
            f.weight = f.T = RGB(0);
            return f;
        }
    }
    FreeFlight ff = media_.SampleFreeFlight(ray, hit ? hit->t : kInfinity, rng);
    f.scattered = ff.scattered;
    f.p = ray(ff.t);
    f.point = ff.point;
    f.weight = ff.weight;
    f.T = f.prefix * ff.T;
    return f;
}

RGB MarcherPropagation::Transmittance(const Vertex& a, const Vertex& b, Rng& rng) const {
    if (media_.Empty()) return RGB(1);
    if (b.infinite) return media_.Transmittance(Ray(a.p, -b.wInf), kInfinity, rng);
    Vec3 d = b.p - a.p;
    float dist = Length(d);
    return media_.Transmittance(Ray(a.p, d / dist), dist, rng);
}

RGB MarcherPropagation::DensityT(const Vertex& a, const Vertex& b,
                                 const RGB& estimate) const {
    return cells_ ? EdgeT(*cells_, a, b) : estimate;
}

// ---- CellPropagation ---------------------------------------------------------------

Flight CellPropagation::SampleFreeFlight(const Vertex& from, const Ray& ray,
                                         const SurfaceInteraction* hit, Rng& rng) const {
    Flight f;
    if (media_.Empty()) return f;
    // From the vertex itself (not the offset origin), so that T is the model's
    // T(from, next) as EdgeT gives it.
    const Vec3& w = ray.d;
    const float tHit = hit ? Distance(from.p, hit->p) : kInfinity;
    const float uChannel = rng.Uniform(), uDistance = rng.Uniform();
    const RGB prefix =
        from.infinite ? media_.OpticalDepth(Ray(from.p, -w), kInfinity) : RGB(0);
    CellFlight cf =
        media_.SampleFreeFlight(Ray(from.p, w), tHit, uChannel, uDistance, prefix);
    f.T = cf.T;
    if (!(cf.pdf > 0)) {
        f.weight = RGB(0);
        return f;
    }
    f.scattered = cf.scattered;
    f.p = from.p + w * cf.t;
    f.point = cf.mp;
    f.weight = cf.T / float(cf.pdf);
    return f;
}

RGB CellPropagation::Transmittance(const Vertex& a, const Vertex& b, Rng&) const {
    return EdgeT(media_, a, b);
}

RGB EdgeT(const CellMedia& media, const Vertex& a, const Vertex& b) {
    if (b.infinite) return media.TransmittanceToInfinity(a.p, -b.wInf);
    if (a.infinite) return media.TransmittanceToInfinity(b.p, -a.wInf);
    return media.Transmittance(a.p, b.p);
}

}  // namespace mlt
