// The only file that includes Embree. One device and one scene per RayCaster; each
// mesh is a triangle geometry, each sphere an analytic sphere-point geometry.
#include "mlt/geometry/ray_caster.h"

#include <embree3/rtcore.h>

#include <mutex>
#include <stdexcept>
#include <string>

namespace mlt {

namespace {

/// Offset off a surface, relative to the largest coordinate of the point (see
/// OffsetDistance).
constexpr float kOffsetScale = 0x1p-18f;
/// Magnitude floor, so that a point at the origin still moves by a normal float.
constexpr float kMinMagnitude = 0x1p-40f;
/// A shadow ray stops this fraction of its length short of the far end.
constexpr float kShadowEpsilon = 1e-4f;

/// The last message of Embree's error callback.
struct ErrorLog {
    std::mutex mutex;
    std::string last;
};

void RecordError(void* userPtr, RTCError, const char* message) {
    auto* log = static_cast<ErrorLog*>(userPtr);
    std::lock_guard<std::mutex> lock(log->mutex);
    log->last = message ? message : "(no message)";
}

struct DeviceDeleter {
    void operator()(RTCDeviceTy* d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
    void operator()(RTCSceneTy* s) const { rtcReleaseScene(s); }
};

}  // namespace

struct RayCaster::Impl {
    ErrorLog errors;  // before the device, which reports into it until released
    std::unique_ptr<RTCDeviceTy, DeviceDeleter> device;
    std::unique_ptr<RTCSceneTy, SceneDeleter> scene;
    std::vector<uint32_t> shapeOfGeometry;  ///< Embree geomID -> shapeId

    Impl() : device(rtcNewDevice(nullptr)) {
        if (!device)
            throw std::runtime_error("Embree: cannot create a device (error " +
                                     std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
        rtcSetDeviceErrorFunction(device.get(), RecordError, &errors);
        scene.reset(rtcNewScene(device.get()));
        ThrowIfError("creating the scene");
        rtcSetSceneFlags(scene.get(), RTC_SCENE_FLAG_ROBUST);
    }

    /// Throws std::runtime_error with the message recorded by the error callback.
    void ThrowIfError(const char* what) {
        RTCError code = rtcGetDeviceError(device.get());
        if (code == RTC_ERROR_NONE) return;
        std::lock_guard<std::mutex> lock(errors.mutex);
        throw std::runtime_error("Embree error " + std::to_string(int(code)) + " while " +
                                 what + ": " + errors.last);
    }
    void Attach(RTCGeometry geometry, uint32_t shapeId) {
        rtcCommitGeometry(geometry);
        unsigned geomId = rtcAttachGeometry(scene.get(), geometry);
        rtcReleaseGeometry(geometry);
        ThrowIfError("attaching a geometry");
        if (shapeOfGeometry.size() <= geomId) shapeOfGeometry.resize(geomId + 1);
        shapeOfGeometry[geomId] = shapeId;
    }
    void AddMesh(const Shape& shape, uint32_t shapeId);
    void AddSphere(const Sphere& sphere, uint32_t shapeId);
};

namespace {

/// An Embree ray with every field initialised; t in (0, ray.tMax).
RTCRayHit MakeRayHit(const Ray& ray) {
    RTCRayHit rh;
    rh.ray.org_x = ray.o.x;
    rh.ray.org_y = ray.o.y;
    rh.ray.org_z = ray.o.z;
    rh.ray.tnear = 0;
    rh.ray.dir_x = ray.d.x;
    rh.ray.dir_y = ray.d.y;
    rh.ray.dir_z = ray.d.z;
    rh.ray.time = 0;
    rh.ray.tfar = ray.tMax;
    rh.ray.mask = ~0u;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.Ng_x = rh.hit.Ng_y = rh.hit.Ng_z = 0;
    rh.hit.u = rh.hit.v = 0;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

/// The hit point recomputed from the primitive, more precise than o + t d: the
/// barycentric interpolation of the triangle's vertices (Embree's u, v weigh v1, v2),
/// or the projection of o + t d onto the sphere. Computed in double, rounded once.
Vec3 RefineHit(const Shape& shape, uint32_t prim, float u, float v, const Ray& ray, float t) {
    if (shape.IsSphere()) {
        const Sphere& s = shape.GetSphere();
        double dx = double(ray.o.x) + double(t) * ray.d.x - s.center.x;
        double dy = double(ray.o.y) + double(t) * ray.d.y - s.center.y;
        double dz = double(ray.o.z) + double(t) * ray.d.z - s.center.z;
        double k = double(s.radius) / std::sqrt(dx * dx + dy * dy + dz * dz);
        return {float(s.center.x + k * dx), float(s.center.y + k * dy),
                float(s.center.z + k * dz)};
    }
    return shape.PointOnTriangle(prim, u, v);
}

/// Distance by which a point leaves a surface: 2^-18 of its largest coordinate. The
/// point itself is only known to ~2^-24 of that (float rounding, and the rounding of
/// the vertices that define the surface), and Embree's single-precision plane test
/// errs by a few times 2^-24 of the coordinates; 2^-18 leaves a margin of 16 or more
/// over both while staying under 4 ppm of the scene's distance from the origin.
float OffsetDistance(const Vec3& p) {
    return kOffsetScale * std::max(MaxComponent(Abs(p)), kMinMagnitude);
}

/// `p` moved off its surface (normal `ng`) to the side that `towards` points to.
Vec3 OffsetOrigin(const Vec3& p, const Vec3& ng, const Vec3& towards) {
    if (ng == Vec3(0)) return p;  // a medium vertex: there is no surface to leave
    float delta = OffsetDistance(p);
    return p + ng * (Dot(ng, towards) < 0 ? -delta : delta);
}

/// Whether a ray from `o` along `d` (world space) crosses the plane of triangle `prim`,
/// decided in double from the vertices: false when it starts on the plane or on the
/// side that it moves away from, so that it cannot hit the triangle.
bool CrossesPlane(const TriangleMesh& m, uint32_t prim, const double o[3], const double d[3]) {
    double v[3][3];
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) v[k][j] = m.positions[m.indices[3 * prim + k]][j];
    double e1[3], e2[3], q[3];
    for (int j = 0; j < 3; ++j) {
        e1[j] = v[1][j] - v[0][j];
        e2[j] = v[2][j] - v[0][j];
        q[j] = o[j] - v[0][j];
    }
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
    double side = q[0] * n[0] + q[1] * n[1] + q[2] * n[2];
    double towards = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
    return (side > 0 && towards < 0) || (side < 0 && towards > 0);
}

/// Embree filter for triangle meshes (intersection and occlusion): rejects the hits
/// that CrossesPlane rules out. Embree's single-precision plane test errs by a few
/// ulps of the vertices' distance from the ray origin, which near the origin can exceed
/// an offset relative to |p|; this makes a ray leaving a planar triangle (or a coplanar
/// neighbour) unable to hit it again, whatever the offset.
void RejectImpossibleTriangleHits(const RTCFilterFunctionNArguments* args) {
    const TriangleMesh& mesh = static_cast<const Shape*>(args->geometryUserPtr)->Mesh();
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] == 0) continue;
        double o[3] = {RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i),
                       RTCRayN_org_z(args->ray, args->N, i)};
        double d[3] = {RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                       RTCRayN_dir_z(args->ray, args->N, i)};
        if (!CrossesPlane(mesh, RTCHitN_primID(args->hit, args->N, i), o, d)) args->valid[i] = 0;
    }
}

}  // namespace

void RayCaster::Impl::AddMesh(const Shape& shape, uint32_t shapeId) {
    const TriangleMesh& mesh = shape.Mesh();
    RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryUserData(g, const_cast<Shape*>(&shape));
    rtcSetGeometryIntersectFilterFunction(g, RejectImpossibleTriangleHits);
    rtcSetGeometryOccludedFilterFunction(g, RejectImpossibleTriangleHits);
    // New (Embree-owned) buffers are padded by Embree for its 16-byte loads.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
        mesh.positions.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
        mesh.TriangleCount()));
    ThrowIfError("allocating a triangle mesh");
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.positions[i][k];
    for (size_t i = 0; i < mesh.indices.size(); ++i) idx[i] = mesh.indices[i];
    Attach(g, shapeId);
}

void RayCaster::Impl::AddSphere(const Sphere& sphere, uint32_t shapeId) {
    RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
    ThrowIfError("allocating a sphere");
    v[0] = sphere.center.x;
    v[1] = sphere.center.y;
    v[2] = sphere.center.z;
    v[3] = sphere.radius;
    Attach(g, shapeId);
}

RayCaster::RayCaster(const std::vector<const Shape*>& shapes)
    : impl_(std::make_unique<Impl>()), shapes_(shapes) {
    for (uint32_t id = 0; id < shapes_.size(); ++id) {
        const Shape& s = *shapes_[id];
        bounds_.Expand(s.Bounds());
        if (s.IsSphere())
            impl_->AddSphere(s.GetSphere(), id);
        else if (s.Mesh().TriangleCount() > 0)
            impl_->AddMesh(s, id);
    }
    rtcCommitScene(impl_->scene.get());
    impl_->ThrowIfError("building the scene");
}

RayCaster::~RayCaster() = default;

std::optional<SurfaceHit> RayCaster::Intersect(const Ray& ray) const {
    RTCRayHit rh = MakeRayHit(ray);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(impl_->scene.get(), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    SurfaceHit hit;
    hit.t = rh.ray.tfar;
    hit.shapeId = impl_->shapeOfGeometry[rh.hit.geomID];
    hit.primId = rh.hit.primID;
    const Shape& shape = *shapes_[hit.shapeId];
    hit.p = RefineHit(shape, hit.primId, rh.hit.u, rh.hit.v, ray, hit.t);
    hit.ng = shape.Normal(hit.primId, hit.p);
    return hit;
}

bool RayCaster::Occluded(const Ray& ray) const {
    RTCRayHit rh = MakeRayHit(ray);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcOccluded1(impl_->scene.get(), &context, &rh.ray);
    return rh.ray.tfar == -kInfinity;
}

Ray SpawnRay(const Vec3& p, const Vec3& ng, const Vec3& d) {
    return Ray(OffsetOrigin(p, ng, d), d);
}

Ray SpawnRayTo(const Vec3& p0, const Vec3& n0, const Vec3& p1, const Vec3& n1) {
    Vec3 o = OffsetOrigin(p0, n0, p1 - p0);
    // Towards `o`, not p0: when both points lie in one plane, p0 - p1 is tangent and
    // its side is a matter of rounding, while `o` is already on the chosen side.
    Vec3 end = OffsetOrigin(p1, n1, o - p1);
    return Ray(o, end - o, 1 - kShadowEpsilon);
}

}  // namespace mlt
