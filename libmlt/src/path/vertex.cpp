#include "mlt/path/vertex.h"

#include "mlt/core/fault.h"
#include "mlt/core/math.h"

namespace mlt {

std::ostream& operator<<(std::ostream& os, const Vertex& v) {
    static const char* kNames[] = {"camera", "light", "surface", "medium"};
    os << "Vertex{" << kNames[int(v.type)] << " p=" << v.p << " ng=" << v.ng;
    if (v.infinite) os << " infinite wInf=" << v.wInf;
    if (v.delta) os << " delta fDelta=" << v.fDelta << " deltaPdf=" << v.deltaPdf;
    if (v.lightIndex >= 0) os << " light=" << v.lightIndex;
    return os << " beta=" << v.beta << " T=" << v.T << " pdfFwd=" << v.pdfFwd
              << " pdfRev=" << v.pdfRev << "}";
}

Vertex SurfaceVertex(const SurfaceInteraction& si, const RGB& beta) {
    Vertex v;
    v.type = VertexType::Surface;
    v.p = si.p;
    v.ng = si.ng;
    v.frame = si.frame;
    v.bsdf = si.bsdf;
    v.light = si.light;
    v.lightIndex = si.lightIndex;
    v.beta = beta;
    return v;
}

Vertex MediumVertex(const Vec3& p, const MediumPoint& mp, const RGB& beta) {
    Vertex v;
    v.type = VertexType::Medium;
    v.p = p;
    v.mp = mp;
    v.beta = beta;
    return v;
}

Vertex CameraVertex(const Camera& camera) {
    Vertex v;
    v.type = VertexType::Camera;
    v.p = camera.Eye();
    v.frame = Frame::FromZ(camera.Forward());
    v.beta = RGB(1);
    v.pdfFwd = 1;
    return v;
}

Vec3 DirectionTo(const Vertex& a, const Vertex& b) {
    if (b.infinite) return -b.wInf;
    if (a.infinite) return a.wInf;
    return Normalize(b.p - a.p);
}

float CosAt(const Vertex& v, const Vec3& w) {
    if (v.type == VertexType::Camera) return std::abs(Dot(v.frame.n, w));
    if (v.infinite || LengthSquared(v.ng) == 0) return 1;
    return AbsDot(v.ng, w);
}

double PropagationDensity(const Vertex& to, const RGB& T) {
    if (to.type == VertexType::Medium) return double((to.mp.sigma_t * T).Average());
    return double(T.Average());
}

double ConvertDensity(double pdfDir, const Vertex& from, const Vertex& to, const RGB& T) {
    if (to.IsDeltaLight()) return 0;
    if (to.infinite) return pdfDir * PropagationDensity(to, T);
    Vec3 d = to.p - from.p;
    double dist2 = double(LengthSquared(d));
    if (dist2 == 0) return 0;
    Vec3 w = d / std::sqrt(float(dist2));
    return pdfDir * double(CosAt(to, w)) / dist2 * PropagationDensity(to, T);
}

namespace {

/// Solid-angle density of a BSDF or phase function at v, from wo to wi (unit, world).
double ScatterPdf(const Scene& scene, const Vertex& v, const Vec3& wo, const Vec3& wi,
                  TransportMode mode) {
    if (v.type == VertexType::Medium) return scene.Media().ScatterPdf(v.mp, wo, wi);
    return v.bsdf->Pdf(v.frame.ToLocal(wo), v.frame.ToLocal(wi), mode);
}

}  // namespace

std::optional<BsdfSample> SingularLobe(const Vertex& v, const Vec3& wo, const Vec3& wi,
                                       TransportMode mode) {
    Vec3 woLocal = v.frame.ToLocal(wo), wiLocal = v.frame.ToLocal(wi);
    // uLobe = 0 takes the first lobe (reflection), the largest uLobe the last one.
    for (float uLobe : {0.0f, kOneMinusEpsilon}) {
        std::optional<BsdfSample> bs =
            v.bsdf->Sample(woLocal, uLobe, Vec2(0.5f, 0.5f), mode);
        if (bs && bs->wi.z * wiLocal.z > 0) return bs;
    }
    return std::nullopt;
}

float SingularLobePdf(const Vertex& v, const Vec3& wo, const Vec3& wi,
                      TransportMode mode) {
    std::optional<BsdfSample> bs = SingularLobe(v, wo, wi, mode);
    return bs ? bs->pdf : 0.0f;
}

double RefractionJacobian(const Vertex& v, const Vec3& towardLight,
                          const Vec3& towardCamera) {
    std::optional<BsdfSample> r =
        SingularLobe(v, towardCamera, towardLight, TransportMode::Radiance);
    if (!r || !r->transmission) return 1;  // reflection: the same measure both ways
    if (FaultActive(Fault::WrongRefractionJacobian)) return 1;
    // The same lobe in importance mode lacks only radiance's 1 / eta^2 = (eta_E/eta_L)^2.
    std::optional<BsdfSample> i =
        SingularLobe(v, towardCamera, towardLight, TransportMode::Importance);
    if (!i || !(i->f.Average() > 0)) return 0;
    const double eta2 = double(r->f.Average()) / double(i->f.Average());
    const Vec3 wE = v.frame.ToLocal(towardCamera), wL = v.frame.ToLocal(towardLight);
    return eta2 * std::abs(double(wE.z)) / std::abs(double(wL.z));
}

double SingularLobeDensity(const Vertex& v, const Vec3& wo, const Vec3& wi,
                           TransportMode mode) {
    double p = SingularLobePdf(v, wo, wi, mode);
    if (mode == TransportMode::Importance && p > 0) p *= RefractionJacobian(v, wo, wi);
    return p;
}

double PdfTo(const Scene& scene, const Vertex& v, const Vertex* prev, const Vertex& next,
             const RGB& T, TransportMode mode) {
    if (v.type == VertexType::Camera) {
        Vec3 w = DirectionTo(v, next);
        return ConvertDensity(scene.GetCamera().DirectionPdf(w), v, next, T);
    }
    if (v.type == VertexType::Light || !prev)
        return LightDensityOfNext(scene, v, next, T);
    double pdfDir =
        ScatterPdf(scene, v, DirectionTo(v, *prev), DirectionTo(v, next), mode);
    return ConvertDensity(pdfDir, v, next, T);
}

double LightOriginDensity(const Scene& scene, const Vertex& lv) {
    if (lv.lightIndex < 0) return 0;
    const Light& light = *scene.Lights()[lv.lightIndex];
    double pmf = scene.GetLightSampler().Pmf(lv.lightIndex);
    if (lv.infinite) return pmf * light.PdfLe(Ray(lv.p, lv.wInf), lv.wInf).pdfDir;
    // The origin density does not depend on the direction; any unit vector will do.
    Vec3 w = LengthSquared(lv.ng) > 0 ? lv.ng : Vec3(0, 0, 1);
    return pmf * light.PdfLe(Ray(lv.p, w), lv.ng).pdfPos;
}

double LightDensityOfNext(const Scene& scene, const Vertex& lv, const Vertex& next,
                          const RGB& T) {
    if (lv.lightIndex < 0) return 0;
    const Light& light = *scene.Lights()[lv.lightIndex];
    if (lv.infinite) {
        // A disk point then straight on: no distance factor (pbrt-v3 16.3).
        double pdfPos = light.PdfLe(Ray(next.p, lv.wInf), lv.wInf).pdfPos;
        return pdfPos * CosAt(next, lv.wInf) * PropagationDensity(next, T);
    }
    Vec3 w = DirectionTo(lv, next);
    return ConvertDensity(light.PdfLe(Ray(lv.p, w), lv.ng).pdfDir, lv, next, T);
}

}  // namespace mlt
