// Stage 2: SceneDesc -> Scene. Creates materials, shapes (meshes in world space),
// lights, and the ray caster; reports what the parser could not check.
#include <cmath>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/lights/lights.h"
#include "mlt/materials/materials.h"
#include "mlt/media/media.h"
#include "mlt/scene/obj_loader.h"
#include "mlt/scene/scene.h"

namespace mlt {

class SceneBuilder {
public:
    explicit SceneBuilder(const SceneDesc& desc) : desc_(desc) {}
    std::unique_ptr<const Scene> Build(std::shared_ptr<const Surfaces> reuse);

private:
    BsdfPtr MakeMaterial(const MaterialDesc& m) const;
    Shape MakeShape(const ShapeDesc& s) const;
    std::unique_ptr<Light> MakeLight(const LightDesc& l) const;
    PhasePtr MakePhase(const PhaseDesc& p) const;
    MediumPtr MakeMedium(const MediumDesc& m) const;
    MediaSet MakeMedia() const;
    std::shared_ptr<const Surfaces> MakeSurfaces() const;

    const SceneDesc& desc_;
};

BsdfPtr SceneBuilder::MakeMaterial(const MaterialDesc& m) const {
    if (m.type == "lambert") return std::make_shared<Lambert>(m.albedo);
    if (m.type == "ward")
        return std::make_shared<Ward>(m.diffuse, m.specular, m.roughness);
    if (m.type == "mirror") return std::make_shared<Mirror>(m.reflectance);
    if (m.type == "dielectric") return std::make_shared<Dielectric>(m.ior, m.reflectance);
    throw InputError(m.loc.file, m.loc.path + "/type",
                     "unknown material type '" + m.type + "'");
}

namespace {

/// Applies `t` to a mesh built in object space, keeping its normals outward.
TriangleMesh TransformMesh(TriangleMesh mesh, const Transform& t) {
    if (t.IsIdentity()) return mesh;
    for (Vec3& p : mesh.positions) p = t.ApplyPoint(p);
    if (t.SwapsHandedness())
        for (size_t i = 0; i < mesh.indices.size(); i += 3)
            std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
    return mesh;
}

/// The in-plane axis of a quad: explicit `u`, or the first of the world axes other
/// than the normal's dominant one (scene-format.md).
Vec3 QuadAxis(const ShapeDesc& s) {
    Vec3 n = Normalize(s.normal);
    if (s.u) return Normalize(*s.u - n * Dot(*s.u, n));
    int dominant = MaxDimension(Abs(n));
    Vec3 u = dominant == 0 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    return Normalize(u - n * Dot(u, n));
}

}  // namespace

namespace {

/// Fails unless the world box `b` of shape `s` is within kMaxWorldCoordinate (OBJ
/// meshes are checked per vertex, with its line, by LoadObj).
void CheckExtent(const AABB& b, const ShapeDesc& s) {
    for (int a = 0; a < 3; ++a) {
        const float lo = std::abs(b.lo[a]), hi = std::abs(b.hi[a]);
        if (lo <= kMaxWorldCoordinate && hi <= kMaxWorldCoordinate) continue;  // not NaN
        const float x = lo <= kMaxWorldCoordinate ? hi : lo;
        std::ostringstream os;
        os << "the shape reaches "
           << "xyz"[a] << " = " << x << " in world space; coordinates must be within +-"
           << kMaxWorldCoordinate;
        throw InputError(s.loc.file, s.loc.path, os.str());
    }
}

/// A mesh shape, its positions checked before any area is computed from them.
Shape CheckedMesh(TriangleMesh mesh, const ShapeDesc& s) {
    AABB b;
    for (const Vec3& p : mesh.positions) b.Expand(p);
    CheckExtent(b, s);
    return Shape(std::move(mesh));
}

}  // namespace

Shape SceneBuilder::MakeShape(const ShapeDesc& s) const {
    if (s.type == "obj") {
        try {
            return Shape(LoadObj(s.file, s.transform));
        } catch (const InputError& e) {
            // Name the scene entry too, not only the mesh file.
            throw InputError(s.fileLoc.file, s.fileLoc.path, e.what());
        }
    }
    if (s.type == "quad") {
        Vec3 n = Normalize(s.normal), u = QuadAxis(s);
        return CheckedMesh(
            TransformMesh(MakeQuad(s.center, n, u, s.size.x, s.size.y), s.transform), s);
    }
    if (s.type == "box")
        return CheckedMesh(
            TransformMesh(MakeBox(s.min, s.max, s.flipNormals), s.transform), s);
    if (s.type == "sphere") {
        const Transform& t = s.transform;
        Vec3 ax = t.ApplyVector({1, 0, 0}), ay = t.ApplyVector({0, 1, 0}),
             az = t.ApplyVector({0, 0, 1});
        float sx = Length(ax), sy = Length(ay), sz = Length(az);
        float smax = std::max(sx, std::max(sy, sz)),
              smin = std::min(sx, std::min(sy, sz));
        if (smax - smin > 1e-5f * smax || std::abs(Dot(ax, ay)) > 1e-5f * sx * sy)
            throw InputError(s.loc.file, s.loc.path + "/transform",
                             "a sphere's transform must scale uniformly (use an obj mesh "
                             "for an ellipsoid)");
        Sphere sp{t.ApplyPoint(s.center), s.radius * sx, s.flipNormals};
        CheckExtent(AABB(sp.center - Vec3(sp.radius), sp.center + Vec3(sp.radius)), s);
        return Shape(sp);
    }
    throw InputError(s.loc.file, s.loc.path + "/type",
                     "unknown shape type '" + s.type + "'");
}

std::unique_ptr<Light> SceneBuilder::MakeLight(const LightDesc& l) const {
    if (l.type == "point") return std::make_unique<PointLight>(l.position, l.intensity);
    if (l.type == "spot")
        return std::make_unique<SpotLight>(l.position, l.direction, l.intensity,
                                           l.coneAngle, l.falloffAngle);
    if (l.type == "sun")
        return std::make_unique<SunLight>(l.direction, l.irradiance, l.angularRadius);
    if (l.type == "environment") return std::make_unique<EnvironmentLight>(l.radiance);
    throw InputError(l.loc.file, l.loc.path + "/type",
                     "unknown light type '" + l.type + "'");
}

PhasePtr SceneBuilder::MakePhase(const PhaseDesc& p) const {
    if (p.type == "isotropic") return std::make_shared<IsotropicPhase>();
    if (p.type == "hg") return std::make_shared<HenyeyGreenstein>(p.g);
    if (p.type == "schlick") return std::make_shared<SchlickPhase>(p.k);
    if (p.type == "schlick_mix") {
        std::vector<SchlickLobe> lobes;
        for (const PhaseDesc::Lobe& l : p.lobes) lobes.push_back({l.k, l.weight});
        return std::make_shared<SchlickMix>(lobes);
    }
    throw InputError(p.loc.file, p.loc.path + "/type",
                     "unknown phase function '" + p.type + "'");
}

MediumPtr SceneBuilder::MakeMedium(const MediumDesc& m) const {
    PhasePtr phase = MakePhase(m.phase);
    std::optional<AABB> box;
    if (m.bounds) box = AABB(m.bounds->first, m.bounds->second);
    if (const auto* h = std::get_if<HomogeneousMediumDesc>(&m.kind))
        return std::make_shared<HomogeneousMedium>(h->sigma_a, h->sigma_s, h->emission,
                                                   phase, box, m.transform);
    const VdbMediumDesc& d = *m.Vdb();
    VdbMediumParams v;
    v.file = d.file;
    v.density = {d.density.name, d.density.key};
    v.densityScale = d.densityScale;
    v.sigmaAMul = d.sigma_a;
    v.sigmaSMul = d.sigma_s;
    v.flame = {d.flame.name, d.flame.key};
    v.emissionScale = d.emissionScale;
    v.emissionColor = d.emission;
    v.temperature = {d.temperature.name, d.temperature.key};
    v.temperatureScale = d.temperatureScale;
    v.temperatureOffset = d.temperatureOffset;
    v.blackbodyIntensity = d.blackbodyIntensity;
    v.color = {d.color.name, d.color.key};
    v.sceneTransform = m.transform;
    v.clipBounds = box;
    v.levelSetToFog = d.levelSetToFog;
    v.phase = phase;
    v.sceneFile = m.loc.file;
    v.jsonPath = m.loc.path;
    return VdbMedium::Load(v);
}

MediaSet SceneBuilder::MakeMedia() const {
    if (desc_.media.empty()) return MediaSet();
    std::vector<MediumPtr> media;
    for (const MediumDesc& m : desc_.media) media.push_back(MakeMedium(m));
    // A point can hold at most MediumPoint::kMaxMedia scattering media at once.
    for (size_t i = 0; i < media.size(); ++i) {
        size_t overlapping = 0;
        for (const MediumPtr& other : media) {
            AABB a = media[i]->Bounds(), b = other->Bounds();
            overlapping += a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y &&
                           b.lo.y <= a.hi.y && a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
        }
        if (overlapping > size_t(MediumPoint::kMaxMedia) || media.size() > 32)
            throw InputError(desc_.media[i].loc.file, desc_.media[i].loc.path,
                             "more than 8 media overlap here (at most 8, and 32 in all)");
    }
    MarchSettings ms;
    const MarcherDesc& md = desc_.render.marcher;
    if (!ParseMarchMethod(md.method, &ms.method))
        throw InputError(md.loc.file, md.loc.path + "/method",
                         "unknown marcher '" + md.method + "'");
    ms.stepVoxels = md.step;
    ms.stepGrowth = md.stepGrowth;
    ms.eye = desc_.camera.eye;
    return MediaSet(std::move(media), ms);
}

/// The shapes, in full before the ray caster so that their addresses are stable for
/// lights and Embree.
std::shared_ptr<const Surfaces> SceneBuilder::MakeSurfaces() const {
    auto surfaces = std::make_shared<Surfaces>();
    surfaces->hash = desc_.surfaceHash;
    surfaces->shapes.reserve(desc_.shapes.size());
    for (const ShapeDesc& s : desc_.shapes) {
        surfaces->shapes.push_back(MakeShape(s));
        if (surfaces->shapes.back().Area() <= 0)
            throw InputError(s.loc.file, s.loc.path, "shape has zero area");
    }
    std::vector<const Shape*> shapePtrs;
    for (const Shape& s : surfaces->shapes) shapePtrs.push_back(&s);
    surfaces->caster = std::make_unique<RayCaster>(shapePtrs);
    return surfaces;
}

std::unique_ptr<const Scene> SceneBuilder::Build(std::shared_ptr<const Surfaces> reuse) {
    std::unique_ptr<Scene> scene(new Scene());
    scene->desc_ = desc_;
    const CameraDesc& c = desc_.camera;
    scene->camera_ = std::make_unique<Camera>(c.eye, c.lookAt, c.up, c.fovDegrees,
                                              desc_.film.width, desc_.film.height);
    std::map<std::string, BsdfPtr> materials;
    for (const auto& [name, m] : desc_.materials) materials[name] = MakeMaterial(m);

    const bool shared = reuse && !desc_.surfaceHash.empty() &&
                        reuse->hash == desc_.surfaceHash &&
                        reuse->shapes.size() == desc_.shapes.size();
    scene->surfaces_ = shared ? std::move(reuse) : MakeSurfaces();
    const std::vector<Shape>& shapes = scene->surfaces_->shapes;
    for (size_t i = 0; i < desc_.shapes.size(); ++i) {
        const ShapeDesc& s = desc_.shapes[i];
        auto it = materials.find(s.material);
        if (it == materials.end())
            throw InputError(s.materialLoc.file, s.materialLoc.path,
                             "no material named '" + s.material + "'");
        scene->shapeBsdfs_.push_back(it->second);
        int index = -1;
        if (!s.emission.IsBlack()) {
            index = int(scene->lights_.size());
            scene->lights_.push_back(
                std::make_unique<AreaLight>(&shapes[i], s.emission, s.twoSided));
        }
        scene->shapeLights_.push_back(index);
    }
    for (const LightDesc& l : desc_.lights) scene->lights_.push_back(MakeLight(l));

    scene->bounds_ = scene->surfaces_->caster->Bounds();
    AABB lightBounds = scene->bounds_;
    lightBounds.Expand(c.eye);
    for (size_t i = 0; i < scene->lights_.size(); ++i) {
        scene->lights_[i]->Preprocess(lightBounds);
        if (scene->lights_[i]->IsInfinite()) scene->infiniteLights_.push_back(int(i));
    }
    scene->lightSampler_ = LightSampler(scene->lights_);
    scene->media_ = MakeMedia();
    return scene;
}

std::unique_ptr<const Scene> Scene::Build(const SceneDesc& desc,
                                          std::shared_ptr<const Surfaces> reuse) {
    return SceneBuilder(desc).Build(std::move(reuse));
}

}  // namespace mlt
