// BDPT's path densities against an independent brute-force product of the sampling
// densities, on random paths of a scene with two overlapping chromatic homogeneous
// media, a mirror, a glass sphere, a glossy floor and every light type:
// - the density of every strategy (s, t) of every path that BDPT samples (within 1e-3
//   relative: float densities of up to 2 x 7 factors, |cos| / d^2 near grazing angles
//   amplifying their ulps; the worst seen over six seed sets was 2.1e-4, so the 1e-4
//   bound held only for the committed seed); the brute force multiplies, vertex by
//   vertex, the light pmf, the emission, camera, BSDF and phase densities, |cos| / d^2
//   and the closed-form propagation densities avg(sigma_t T) and avg(T);
// - BDPT's MIS weight equals the power heuristic of the brute-force densities, and
//   its O(1) evaluation (subpath partial sums) equals the plain loop of path/mis.h;
// - the MIS weights BDPT computes for one path, split in turn at each of its
//   strategies, sum to 1;
// - f(x) / p_{s,t}(x) (path/measurement.h with brute-force densities) equals BDPT's
//   unweighted contribution.
// Identities on sampled paths (no false-alarm rate); seeds through test::Seed.
#include <gtest/gtest.h>

#include <iostream>
#include <map>

#include "mlt/core/math.h"
#include "mlt/lights/lights.h"
#include "mlt/materials/dielectric.h"
#include "mlt/path/connect.h"
#include "mlt/path/measurement.h"
#include "mlt/scene/scene_parser.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

const char* kScene = R"({
  "camera": { "eye": [0.3, 1.0, 3.5], "look_at": [0, 0.7, 0], "up": [0, 1, 0], "fov": 50 },
  "film": { "width": 64, "height": 48 },
  "render": { "integrator": "bdpt", "spp": 1, "max_depth": 5, "seed": 1 },
  "materials": {
    "wall": { "type": "lambert", "albedo": 0.7 },
    "floor": { "type": "ward", "diffuse": 0.4, "specular": 0.3, "roughness": 0.2 },
    "mirror": { "type": "mirror", "reflectance": 0.9 },
    "glass": { "type": "dielectric", "ior": 1.5 }
  },
  "shapes": [
    { "type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0], "size": [6, 6], "material": "floor" },
    { "type": "quad", "center": [0, 1.5, -2], "normal": [0, 0, 1], "size": [6, 3], "material": "wall" },
    { "type": "quad", "center": [-2, 1.5, 0], "normal": [1, 0, 0], "size": [3, 6], "material": "wall" },
    { "type": "quad", "center": [1.6, 0.8, -0.3], "normal": [-1, 0, 0.2], "size": [1.2, 1.4],
      "material": "mirror" },
    { "type": "sphere", "center": [0.4, 0.45, 0.2], "radius": 0.35, "material": "glass" },
    { "type": "sphere", "center": [-0.7, 0.35, -0.4], "radius": 0.35, "material": "wall" },
    { "type": "quad", "center": [0, 2.5, 0], "normal": [0, -1, 0], "size": [0.6, 0.6],
      "material": "wall", "emission": 40 }
  ],
  "lights": [
    { "type": "point", "position": [-0.8, 1.5, 0.5], "intensity": 2 },
    { "type": "spot", "position": [0.5, 1.7, 0.8], "direction": [-0.2, -1, -0.3],
      "intensity": 6, "cone_angle": 40, "falloff_angle": 25 },
    { "type": "sun", "direction": [0.3, -1, -0.4], "irradiance": 1.5, "angular_radius": 4 },
    { "type": "sun", "direction": [-0.5, -1, 0.2], "irradiance": 0.8 },
    { "type": "environment", "radiance": 0.2 }
  ],
  "media": [
    { "type": "homogeneous", "sigma_a": [0.05, 0.1, 0.15], "sigma_s": [0.5, 0.4, 0.3],
      "phase": { "type": "hg", "g": 0.4 },
      "bounds": { "min": [-1.5, 0, -1.5], "max": [1.5, 1.8, 1.5] } },
    { "type": "homogeneous", "sigma_a": 0.1, "sigma_s": 0.8, "phase": { "type": "isotropic" },
      "bounds": { "min": [-0.5, 0.3, -0.5], "max": [0.8, 1.2, 0.6] } }
  ]
})";

struct MediumBox {
    AABB box;
    RGB sigma_t;
};
const std::vector<MediumBox> kMedia = {
    {AABB({-1.5f, 0, -1.5f}, {1.5f, 1.8f, 1.5f}), RGB(0.55f, 0.5f, 0.45f)},
    {AABB({-0.5f, 0.3f, -0.5f}, {0.8f, 1.2f, 0.6f}), RGB(0.9f)}};

/// The densities of a light-to-camera path from first principles.
class BruteForce {
public:
    BruteForce(const Scene& scene, std::vector<MediumBox> media)
        : scene_(scene), media_(std::move(media)) {}

    /// Closed-form transmittance of the edge (to infinity when b is at infinity).
    RGB Tr(const Vertex& a, const Vertex& b) const {
        Vec3 o = a.infinite ? b.p : a.p;
        const Vertex& other = a.infinite ? a : b;
        Vec3 d = other.infinite ? -other.wInf : other.p - o;
        float tMax = other.infinite ? kInfinity : 1.0f;
        RGB tau(0);
        for (const MediumBox& m : media_) {
            float t0, t1;
            if (m.box.Intersect(Ray(o, d, tMax), &t0, &t1)) {
                float len = (t1 - t0) * Length(d);
                for (int c = 0; c < 3; ++c) tau[c] += m.sigma_t[c] * len;
            }
        }
        return RGB(std::exp(-tau.r), std::exp(-tau.g), std::exp(-tau.b));
    }
    double LightSide(const std::vector<Vertex>& x, int i) const {
        const int n = int(x.size());
        if (i == n - 1) return 0;  // the pinhole
        if (i == 0) return OriginDensity(x[0]);
        if (i == 1) return EmissionDensity(x[0], x[1]);
        double pdfDir = DirPdf(x[i - 1], x[i - 2], x[i], TransportMode::Importance);
        return ToMeasure(pdfDir, x[i - 1], x[i]);
    }
    double CameraSide(const std::vector<Vertex>& x, int i) const {
        const int n = int(x.size());
        if (i == n - 1) return 1;
        if (i == n - 2) {
            Vec3 w = Dir(x[n - 1], x[i]);
            return ToMeasure(scene_.GetCamera().DirectionPdf(w), x[n - 1], x[i]);
        }
        double pdfDir = DirPdf(x[i + 1], x[i + 2], x[i], TransportMode::Radiance);
        return ToMeasure(pdfDir, x[i + 1], x[i]);
    }
    double Strategy(const std::vector<Vertex>& x, int s) const {
        double p = 1;
        for (int i = 0; i < int(x.size()); ++i)
            p *= i < s ? LightSide(x, i) : CameraSide(x, i);
        return p;
    }
    bool Singular(const std::vector<Vertex>& x, int i) const {
        return i > 0 && x[i].type == VertexType::Surface && x[i].bsdf->IsSingular();
    }
    bool Possible(const std::vector<Vertex>& x, int s) const {
        return !Singular(x, s) && (s == 0 || !Singular(x, s - 1));
    }

private:
    static Vec3 Dir(const Vertex& a, const Vertex& b) {
        if (b.infinite) return -b.wInf;
        if (a.infinite) return a.wInf;
        return Normalize(b.p - a.p);
    }
    static bool OnSurface(const Vertex& v) {
        return !v.infinite && v.type != VertexType::Medium && LengthSquared(v.ng) > 0;
    }
    static bool DeltaLight(const Vertex& v) {
        return v.type == VertexType::Light && v.light && v.light->IsDelta();
    }
    double SigmaTAvg(const Vertex& v, const RGB& T) const {
        RGB s(0);
        for (const MediumBox& m : media_)
            if (m.box.Contains(v.p)) s += m.sigma_t;
        return double((s * T).Average());
    }
    /// Solid-angle density at `from` to the measure of `to`, times propagation.
    double ToMeasure(double pdfDir, const Vertex& from, const Vertex& to) const {
        if (DeltaLight(to)) return 0;
        RGB T = Tr(from, to);
        if (to.infinite) return pdfDir * T.Average();
        Vec3 w = Dir(from, to);
        double geom =
            (OnSurface(to) ? AbsDot(to.ng, w) : 1.0) / DistanceSquared(from.p, to.p);
        double prop =
            to.type == VertexType::Medium ? SigmaTAvg(to, T) : double(T.Average());
        return pdfDir * geom * prop;
    }
    double OriginDensity(const Vertex& x0) const {
        double pmf = scene_.GetLightSampler().Pmf(x0.lightIndex);
        if (auto* area = dynamic_cast<const AreaLight*>(x0.light))
            return pmf / area->GetShape().Area();
        if (!x0.infinite) return pmf;  // point and spot: a delta position
        return pmf * x0.light->PdfLe(Ray(Vec3(0), x0.wInf), x0.wInf).pdfDir;
    }
    double EmissionDensity(const Vertex& x0, const Vertex& x1) const {
        if (x0.infinite) {
            RGB T = Tr(x0, x1);
            double pdfPos = x0.light->PdfLe(Ray(x1.p, x0.wInf), x0.wInf).pdfPos;
            double cosine = OnSurface(x1) ? AbsDot(x1.ng, x0.wInf) : 1.0;
            double prop =
                x1.type == VertexType::Medium ? SigmaTAvg(x1, T) : double(T.Average());
            return pdfPos * cosine * prop;
        }
        Vec3 w = Dir(x0, x1);
        return ToMeasure(x0.light->PdfLe(Ray(x0.p, w), x0.ng).pdfDir, x0, x1);
    }
    /// Density of scattering at v from the direction of `from` into that of `to`.
    double DirPdf(const Vertex& v, const Vertex& from, const Vertex& to,
                  TransportMode mode) const {
        Vec3 wo = Dir(v, from), wi = Dir(v, to);
        if (v.type == VertexType::Medium) return scene_.Media().ScatterPdf(v.mp, wo, wi);
        Frame f = Frame::FromZ(v.ng);
        Vec3 woL = f.ToLocal(wo), wiL = f.ToLocal(wi);
        if (!v.bsdf->IsSingular()) return v.bsdf->Pdf(woL, wiL, mode);
        // A singular lobe: its probability, found by sampling each lobe.
        for (float uLobe : {0.0f, kOneMinusEpsilon}) {
            auto bs = v.bsdf->Sample(woL, uLobe, Vec2(0.5f, 0.5f), mode);
            if (bs && bs->wi.z * wiL.z > 0)
                return bs->pdf * LightSideJacobian(v, woL, wiL, mode);
        }
        return 0;
    }
    /// A light-side refraction samples w_E = wi from w_L = wo: its delta in w_E is
    /// J = (eta_E / eta_L)^2 |cos_E| / |cos_L| deltas in w_L, the measure of f.
    static double LightSideJacobian(const Vertex& v, const Vec3& woL, const Vec3& wiL,
                                    TransportMode mode) {
        auto* glass = dynamic_cast<const Dielectric*>(v.bsdf);
        if (!glass || mode != TransportMode::Importance || woL.z * wiL.z >= 0) return 1;
        double etaE = wiL.z > 0 ? 1 : glass->Ior(), etaL = woL.z > 0 ? 1 : glass->Ior();
        return Sqr(etaE / etaL) * std::abs(wiL.z) / std::abs(woL.z);
    }
    const Scene& scene_;
    std::vector<MediumBox> media_;
};

std::string LightName(const Vertex& x0) {
    if (dynamic_cast<const AreaLight*>(x0.light)) return "area";
    if (dynamic_cast<const PointLight*>(x0.light)) return "point";
    if (dynamic_cast<const SpotLight*>(x0.light)) return "spot";
    if (dynamic_cast<const EnvironmentLight*>(x0.light)) return "environment";
    return x0.light->IsDelta() ? "sun (delta)" : "sun (disk)";
}

/// Subpaths that BDPT would have sampled for strategy s of path x, with densities and
/// transmittances from the brute force, and the weight BDPT gives that strategy.
double ResplitWeight(const Scene& scene, const BruteForce& bf,
                     const std::vector<Vertex>& x, int s) {
    const int n = int(x.size()), t = n - s;
    std::vector<Vertex> light(x.begin(), x.begin() + s), camera;
    for (int i = 0; i < s; ++i) {
        light[i].pdfFwd = bf.LightSide(x, i);
        light[i].pdfRev = bf.CameraSide(x, i);
        light[i].T = i > 0 ? bf.Tr(x[i - 1], x[i]) : RGB(1);
        light[i].delta = bf.Singular(x, i);
    }
    for (int i = n - 1; i >= s; --i) {
        Vertex v = x[i];
        v.pdfFwd = bf.CameraSide(x, i);
        v.pdfRev = bf.LightSide(x, i);
        v.T = i < n - 1 ? bf.Tr(x[i + 1], x[i]) : RGB(1);
        v.delta = bf.Singular(x, i);
        camera.push_back(v);
    }
    const Vertex* qs = s > 0 ? &light.back() : nullptr;
    RGB Tc = s > 0 ? bf.Tr(*qs, camera.back()) : RGB(1);
    PathDensities d;
    ConnectionDensities(scene, light, s, qs, camera, t, camera.back(), Tc, &d);
    return MisWeight(d, s);
}

struct Stats {
    double maxPdfError = 0, maxWeightError = 0, maxSumError = 0, maxFError = 0;
    double maxFastError = 0;
    std::map<std::string, int> counts;
    bool printed = false;
};

constexpr double kDensityTolerance = 1e-3;

void CheckPath(const Scene& scene, const BruteForce& bf, const std::vector<Vertex>& x,
               int s, const Contribution& c, const PathDensities& d, Stats* st) {
    const int n = int(x.size());
    std::vector<double> bdpt = StrategyDensities(d, s);
    std::vector<double> brute(size_t(n), 0.0);
    double sum2 = 0;
    for (int sp = 0; sp < n; ++sp) {
        if (!bf.Possible(x, sp)) continue;
        brute[sp] = bf.Strategy(x, sp);
        sum2 += brute[sp] * brute[sp];
        double scale = std::max(std::abs(bdpt[sp]), brute[sp]);
        double err = scale > 0 ? std::abs(bdpt[sp] - brute[sp]) / scale : 0;
        st->maxPdfError = std::max(st->maxPdfError, err);
        EXPECT_LE(err, kDensityTolerance)
            << "strategy " << sp << " of (s=" << s << ", t=" << n - s << "): bdpt "
            << bdpt[sp] << " brute " << brute[sp];
    }
    if (st->maxPdfError > kDensityTolerance && !st->printed) {
        st->printed = true;
        for (int i = 0; i < n; ++i)
            std::cout << "x" << i << " " << x[i] << "\n   pL " << d.pL[i] << " vs "
                      << bf.LightSide(x, i) << "   pE " << d.pE[i] << " vs "
                      << bf.CameraSide(x, i) << "\n";
    }
    // BDPT's O(1) weight (subpath partial sums) against the plain O(n) loop.
    double wLoop = MisWeight(d, s);
    st->maxFastError = std::max(st->maxFastError, std::abs(c.weight - wLoop));
    EXPECT_NEAR(c.weight, wLoop, 1e-9 + 1e-9 * wLoop)
        << "(s=" << s << ", t=" << n - s << ")";
    double wBrute = brute[s] * brute[s] / sum2;
    st->maxWeightError = std::max(st->maxWeightError, std::abs(c.weight - wBrute));
    EXPECT_NEAR(c.weight, wBrute, 1e-4) << "(s=" << s << ", t=" << n - s << ")";
    double sumW = 0;
    for (int sp = 0; sp < n; ++sp)
        if (bf.Possible(x, sp) && brute[sp] > 0) sumW += ResplitWeight(scene, bf, x, sp);
    st->maxSumError = std::max(st->maxSumError, std::abs(sumW - 1));
    EXPECT_NEAR(sumW, 1, 1e-4) << "(s=" << s << ", t=" << n - s << ")";
    // f(x) / p: only for paths short enough that Russian roulette never acted. The
    // throughputs use the directions of the offset rays, the densities the vertices:
    // they part by up to a few 1e-3 on edges a millimetre long, and by 2% on shorter
    // ones (other seeds): paths with an edge under a centimetre are left out, and the
    // bound is 3e-2 (1.15% seen on one of 13 seed sets; a wrong factor is O(1)).
    double shortest = HUGE_VAL;
    for (int i = 0; i + 1 < n; ++i)
        if (!x[size_t(i)].infinite && !x[size_t(i + 1)].infinite)
            shortest =
                std::min(shortest, double(Distance(x[size_t(i)].p, x[size_t(i + 1)].p)));
    if (s <= 5 && n - s <= 5 && brute[s] > 0 && shortest > 0.01) {
        RGB f = MeasurementContribution(
            scene, x, [&](const Vertex& a, const Vertex& b) { return bf.Tr(a, b); });
        double ratio = f.g / brute[s], got = c.L.g;
        double err = std::abs(ratio - got) / std::max(std::abs(got), 1e-30);
        st->maxFError = std::max(st->maxFError, err);
        EXPECT_LE(err, 3e-2) << "f/p " << ratio << " vs " << got << " (s=" << s << ")";
    }
}

void Count(const std::vector<Vertex>& x, int s, Stats* st) {
    const int n = int(x.size());
    st->counts["light: " + LightName(x[0])]++;
    st->counts[s == 0 ? "s = 0" : s == 1 ? "s = 1" : n - s == 1 ? "t = 1" : "inner"]++;
    bool medium = false, singular = false;
    for (const Vertex& v : x) {
        medium = medium || v.type == VertexType::Medium;
        singular = singular || (v.type == VertexType::Surface && v.bsdf->IsSingular());
    }
    if (medium) st->counts["medium vertices"]++;
    if (singular) st->counts["singular vertices"]++;
}

/// Samples subpaths in the scene, checks every strategy of every pair.
Stats CheckScene(const char* json, std::vector<MediumBox> media, int samples) {
    SceneDesc desc = ParseSceneString(json, "bdpt_pdf_test.json", ".");
    std::unique_ptr<const Scene> scene = Scene::Build(desc);
    const MarcherPropagation pdfT(scene->Media());
    BruteForce bf(*scene, std::move(media));
    Stats st;
    std::vector<Vertex> camera, light;
    const int maxDepth = scene->Render().maxDepth;
    const Camera& cam = scene->GetCamera();
    for (int sample = 0; sample < samples; ++sample) {
        Rng rng(HashSeed(test::Seed(17), uint64_t(sample)));
        uint64_t rays = 0;
        WalkContext ctx{*scene, pdfT, rng, rays};
        Vec2 raster(rng.Uniform() * cam.Width(), rng.Uniform() * cam.Height());
        CameraSubpath(ctx, raster, maxDepth + 2, &camera);
        LightSubpath(ctx, maxDepth + 1, &light);
        for (int t = 1; t <= int(camera.size()); ++t)
            for (int s = 0; s <= int(light.size()); ++s) {
                if (s + t - 2 < 0 || s + t - 2 > maxDepth) continue;
                std::vector<int> which = {-1};
                if (s == 0 && camera[t - 1].infinite) which = scene->InfiniteLights();
                for (int inf : which) {
                    PathDensities d;
                    auto c = Connect(ctx, light, s, camera, t, inf, &d);
                    if (!c || c->L.IsBlack() || c->weight == 0) continue;
                    std::vector<Vertex> x = FullPath(light, s, camera, t, *c);
                    CheckPath(*scene, bf, x, s, *c, d, &st);
                    Count(x, s, &st);
                }
            }
        if (::testing::Test::HasFailure()) break;
    }
    return st;
}

void Print(const Stats& st) {
    std::cout << "[bdpt pdf] max relative density error " << st.maxPdfError
              << ", max weight error " << st.maxWeightError
              << ", max |sum of weights - 1| " << st.maxSumError
              << ", max relative f/p error " << st.maxFError
              << ", max |O(1) weight - loop weight| " << st.maxFastError << "\n";
    for (auto& [k, v] : st.counts) std::cout << "[bdpt pdf]   " << k << ": " << v << "\n";
}

TEST(BdptPdf, StrategyDensitiesMatchBruteForceAndWeightsSumToOne) {
    Stats st = CheckScene(kScene, kMedia, 4000);
    Print(st);
    for (const char* k :
         {"light: area", "light: point", "light: spot", "light: environment",
          "light: sun (delta)", "light: sun (disk)", "s = 0", "s = 1", "t = 1", "inner",
          "medium vertices", "singular vertices"})
        EXPECT_GE(st.counts[k], 20) << k;
}

// Long paths in a dense medium: the medium furnace of medium_furnace_test.cpp.
TEST(BdptPdf, LongPathsInADenseMedium) {
    const char* json = R"({
      "camera": { "eye": [0.1, 0.2, -0.1], "look_at": [1, 0.3, 0.5], "up": [0, 1, 0], "fov": 70 },
      "film": { "width": 24, "height": 24 },
      "render": { "integrator": "bdpt", "spp": 1, "max_depth": 14, "seed": 3 },
      "materials": { "black": { "type": "lambert", "albedo": 0 } },
      "shapes": [ { "type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "flip_normals": true,
                    "material": "black", "emission": 0.75 } ],
      "media": [ { "type": "homogeneous", "sigma_s": 2, "phase": { "type": "hg", "g": -0.3 } } ]
    })";
    Stats st = CheckScene(json, {{AABB(Vec3(-1e30f), Vec3(1e30f)), RGB(2)}}, 1000);
    Print(st);
    EXPECT_GE(st.counts["inner"], 1000);
}

}  // namespace
}  // namespace mlt
