#pragma once
/// Stage 2 of 3: the immutable, render-ready scene built from a SceneDesc. Integrators
/// see only this. Thread-safe to read from any number of threads.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mlt/core/frame.h"
#include "mlt/geometry/ray_caster.h"
#include "mlt/geometry/shape.h"
#include "mlt/lights/light.h"
#include "mlt/lights/light_sampler.h"
#include "mlt/materials/bsdf.h"
#include "mlt/media/media_set.h"
#include "mlt/scene/camera.h"
#include "mlt/scene/scene_desc.h"

namespace mlt {

/// A surface point found by a ray, with what shading it needs.
struct SurfaceInteraction {
    Vec3 p;       ///< world position
    Vec3 ng;      ///< unit geometric normal, as the shape defines it
    Frame frame;  ///< shading frame, z = ng
    float t = 0;  ///< ray parameter
    const Bsdf* bsdf = nullptr;
    const Light* light = nullptr;  ///< the area light of an emissive shape, or null
    int lightIndex = -1;
    uint32_t shapeId = 0;
};

/// The shapes (meshes in world space) and their ray caster (the Embree scene): what the
/// frames of a sequence share when only their media change (SceneDesc::surfaceHash).
struct Surfaces {
    std::string hash;           ///< the SceneDesc::surfaceHash they were built from
    std::vector<Shape> shapes;  // fixed before the ray caster is built
    std::unique_ptr<RayCaster> caster;
};

class Scene {
public:
    /// Builds the scene (stage 2). Throws InputError, with the file and JSON path of the
    /// entity at fault, for what the parser could not check (an OBJ file, ...). With
    /// `reuse` built from an equal surfaceHash, its shapes and ray caster are shared
    /// rather than built again (frame sequences).
    static std::unique_ptr<const Scene> Build(const SceneDesc& desc,
                                              std::shared_ptr<const Surfaces> reuse = {});

    std::optional<SurfaceInteraction> Intersect(const Ray& ray) const;
    /// V(x <-> y) between two points; normals as for SpawnRayTo (zero in a medium).
    bool Unoccluded(const Vec3& p0, const Vec3& n0, const Vec3& p1, const Vec3& n1) const;
    bool Occluded(const Ray& ray) const { return surfaces_->caster->Occluded(ray); }

    const Camera& GetCamera() const { return *camera_; }
    const RenderDesc& Render() const { return desc_.render; }
    const FilmDesc& Film() const { return desc_.film; }
    const std::string& File() const { return desc_.file; }
    const std::vector<std::unique_ptr<Light>>& Lights() const { return lights_; }
    /// Indices (into Lights()) of the lights reached by rays that escape the scene.
    const std::vector<int>& InfiniteLights() const { return infiniteLights_; }
    const LightSampler& GetLightSampler() const { return lightSampler_; }
    const std::vector<Shape>& Shapes() const { return surfaces_->shapes; }
    /// The shapes and ray caster, to share with the next frame's Build.
    const std::shared_ptr<const Surfaces>& SharedSurfaces() const { return surfaces_; }
    /// The BSDF of each shape (several shapes may share one).
    const std::vector<BsdfPtr>& ShapeBsdfs() const { return shapeBsdfs_; }
    AABB Bounds() const { return bounds_; }
    /// The participating media; empty when the scene has none (and then costs nothing).
    const MediaSet& Media() const { return media_; }
    bool HasMedia() const { return !media_.Empty(); }

private:
    Scene() = default;
    SceneDesc desc_;
    std::unique_ptr<Camera> camera_;
    std::shared_ptr<const Surfaces> surfaces_;
    std::vector<BsdfPtr> shapeBsdfs_;
    std::vector<int> shapeLights_;  // light index per shape, -1 if none
    std::vector<std::unique_ptr<Light>> lights_;
    std::vector<int> infiniteLights_;
    LightSampler lightSampler_;
    AABB bounds_;
    MediaSet media_;
    friend class SceneBuilder;
};

}  // namespace mlt
