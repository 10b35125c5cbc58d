#include "mlt/path/measurement.h"

#include "mlt/core/error.h"

namespace mlt {

RGB EmissionFactor(const Vertex& lv, const Vertex& next) {
    if (!lv.light) return RGB(0);
    return lv.light->Emission(lv.ng, DirectionTo(lv, next));
}

RGB ScatterFactor(const Scene& scene, const Vertex& v, const Vertex& towardLight,
                  const Vertex& towardCamera) {
    Vec3 wo = DirectionTo(v, towardCamera), wi = DirectionTo(v, towardLight);
    if (v.delta) {
        std::optional<BsdfSample> bs = SingularLobe(v, wo, wi, TransportMode::Radiance);
        return bs ? bs->f : RGB(0);
    }
    if (v.type == VertexType::Medium) return scene.Media().ScatterEval(v.mp, wo, wi);
    if (v.type != VertexType::Surface || !v.bsdf) return RGB(0);
    return v.bsdf->Eval(v.frame.ToLocal(wo), v.frame.ToLocal(wi),
                        TransportMode::Radiance);
}

RGB ImportanceFactor(const Scene& scene, const Vertex& eye, const Vertex& prev) {
    return RGB(scene.GetCamera().We(DirectionTo(eye, prev)));
}

RGB EdgeFactor(const Vertex& a, const Vertex& b, const RGB& T) {
    Vec3 w = DirectionTo(a, b);
    float g = CosAt(a, w) * CosAt(b, w);
    if (!a.infinite && !b.infinite) g /= DistanceSquared(a.p, b.p);
    return T * g;
}

RGB MeasurementContribution(const Scene& scene, const std::vector<Vertex>& path,
                            const EdgeTransmittance& T) {
    MLT_CHECK(path.size() >= 2 && path.back().type == VertexType::Camera);
    const size_t k = path.size() - 1;
    RGB f = EmissionFactor(path[0], path[1]);
    for (size_t i = 0; i < k && !f.IsBlack(); ++i) {
        f *= EdgeFactor(path[i], path[i + 1], T(path[i], path[i + 1]));
        if (i > 0) f *= ScatterFactor(scene, path[i], path[i - 1], path[i + 1]);
    }
    return f * ImportanceFactor(scene, path[k], path[k - 1]);
}

}  // namespace mlt
