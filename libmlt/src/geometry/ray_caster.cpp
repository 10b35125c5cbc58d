// The only file that includes Embree. One device and one scene per RayCaster; each
// mesh is a triangle geometry, each sphere an analytic sphere-point geometry.
//
// Robustness has three parts:
// 1. SpawnRay moves the origin off its surface by 2^-18 of the point's largest
//    coordinate (OffsetDistance).
// 2. Hit points are recomputed from the primitive in double and rounded once; triangle
//    points are kept a few ulps inside their triangle (Shape::PointOnTriangle).
// 3. Filters decide in double whether each hit Embree reports is real: the segment
//    [o, o + tMax d] must cross the triangle's plane, or reach the sphere root that
//    Embree found. Embree's single-precision tests err by a few ulps of the
//    primitive's coordinates, which near the world origin can exceed any offset
//    relative to |p|; the filters remove those self-hits at every scale.
#include "mlt/geometry/ray_caster.h"

#include <embree3/rtcore.h>

#include <cmath>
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
/// A shadow ray stops this fraction of its length short of the far end: 128 times the
/// rounding of d = p1' - p0', so that the far end's own surface is never reached.
constexpr float kShadowEpsilon = 0x1p-16f;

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

/// Embree's context extended with the query's tMax, which the filters need (Embree
/// overwrites the ray's tfar with the candidate's distance before calling them).
struct QueryContext {
    RTCIntersectContext embree;  // first: Embree hands its address back to the filters
    float tMax;
};

struct Vec3d {
    double x, y, z;
};
Vec3d ToDouble(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3d Sub(const Vec3d& a, const Vec3d& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double Dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3d Cross(const Vec3d& a, const Vec3d& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Ray `i` of a filter's packet, in double, and the query's tMax.
struct FilterRay {
    Vec3d o, d;
    double tHit, tMax;
};

FilterRay GetFilterRay(const RTCFilterFunctionNArguments* args, unsigned i) {
    unsigned n = args->N;
    RTCRayN* r = args->ray;
    return {{RTCRayN_org_x(r, n, i), RTCRayN_org_y(r, n, i), RTCRayN_org_z(r, n, i)},
            {RTCRayN_dir_x(r, n, i), RTCRayN_dir_y(r, n, i), RTCRayN_dir_z(r, n, i)},
            RTCRayN_tfar(r, n, i),
            reinterpret_cast<const QueryContext*>(args->context)->tMax};
}

/// The plane of a triangle in double, from its float vertices: n . x = offset, with
/// n = (v1 - v0) x (v2 - v0) unnormalised.
struct TrianglePlane {
    Vec3d n;
    double offset;
};

/// What the triangle filter reads for one mesh: its planes, precomputed.
struct MeshFilterData {
    std::vector<TrianglePlane> planes;
    explicit MeshFilterData(const TriangleMesh& m) : planes(m.TriangleCount()) {
        for (size_t t = 0; t < planes.size(); ++t) {
            Vec3d v0 = ToDouble(m.positions[m.indices[3 * t]]);
            Vec3d v1 = ToDouble(m.positions[m.indices[3 * t + 1]]);
            Vec3d v2 = ToDouble(m.positions[m.indices[3 * t + 2]]);
            Vec3d n = Cross(Sub(v1, v0), Sub(v2, v0));
            planes[t] = {n, Dot(n, v0)};
        }
    }
};

/// Whether the segment crosses the plane, decided in double: the origin strictly on
/// one side, the crossing before tMax.
bool CrossesPlane(const TrianglePlane& plane, const FilterRay& ray) {
    double side = Dot(ray.o, plane.n) - plane.offset, towards = Dot(ray.d, plane.n);
    if (side == 0 || towards == 0 || (side > 0) == (towards > 0)) return false;
    return -side / towards < ray.tMax;
}

/// Whether the root of the sphere nearest to Embree's candidate distance lies in
/// (0, tMax), with the roots computed in double (Press et al., Numerical Recipes
/// 5.6: the two roots without cancellation).
bool ReachesSphereRoot(const Sphere& s, const FilterRay& ray) {
    Vec3d oc = Sub(ray.o, ToDouble(s.center));
    double a = Dot(ray.d, ray.d), b = Dot(oc, ray.d);
    double c = Dot(oc, oc) - double(s.radius) * s.radius;
    double disc = b * b - a * c;
    if (disc < 0 || a == 0) return false;
    double q = -(b + std::copysign(std::sqrt(disc), b));
    double t0 = q / a, t1 = q != 0 ? c / q : t0;
    double t = std::abs(t0 - ray.tHit) < std::abs(t1 - ray.tHit) ? t0 : t1;
    return t > 0 && t < ray.tMax;
}

/// Embree filter for meshes (intersection and occlusion); see CrossesPlane.
void FilterTriangleHits(const RTCFilterFunctionNArguments* args) {
    const auto& planes =
        static_cast<const MeshFilterData*>(args->geometryUserPtr)->planes;
    for (unsigned i = 0; i < args->N; ++i)
        if (args->valid[i] != 0 &&
            !CrossesPlane(planes[RTCHitN_primID(args->hit, args->N, i)],
                          GetFilterRay(args, i)))
            args->valid[i] = 0;
}

/// Embree filter for spheres (intersection and occlusion); see ReachesSphereRoot.
void FilterSphereHits(const RTCFilterFunctionNArguments* args) {
    const Sphere& sphere = static_cast<const Shape*>(args->geometryUserPtr)->GetSphere();
    for (unsigned i = 0; i < args->N; ++i)
        if (args->valid[i] != 0 && !ReachesSphereRoot(sphere, GetFilterRay(args, i)))
            args->valid[i] = 0;
}

}  // namespace

struct RayCaster::Impl {
    ErrorLog errors;  // before the device, which reports into it until released
    std::unique_ptr<RTCDeviceTy, DeviceDeleter> device;
    std::unique_ptr<RTCSceneTy, SceneDeleter> scene;
    std::vector<uint32_t> shapeOfGeometry;  ///< Embree geomID -> shapeId
    std::vector<std::unique_ptr<MeshFilterData>> meshFilterData;

    Impl() : device(rtcNewDevice(nullptr)) {
        if (!device)
            throw std::runtime_error("Embree: cannot create a device (error " +
                                     std::to_string(int(rtcGetDeviceError(nullptr))) +
                                     ")");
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
    void AddMesh(const Shape& shape, uint32_t shapeId);
    void AddSphere(const Shape& shape, uint32_t shapeId);
    void Attach(RTCGeometry geometry, void* filterData, RTCFilterFunctionN filter,
                uint32_t shapeId);
};

void RayCaster::Impl::Attach(RTCGeometry geometry, void* filterData,
                             RTCFilterFunctionN filter, uint32_t shapeId) {
    rtcSetGeometryUserData(geometry, filterData);
    rtcSetGeometryIntersectFilterFunction(geometry, filter);
    rtcSetGeometryOccludedFilterFunction(geometry, filter);
    rtcCommitGeometry(geometry);
    unsigned geomId = rtcAttachGeometry(scene.get(), geometry);
    rtcReleaseGeometry(geometry);
    ThrowIfError("attaching a geometry");
    if (shapeOfGeometry.size() <= geomId) shapeOfGeometry.resize(geomId + 1);
    shapeOfGeometry[geomId] = shapeId;
}

void RayCaster::Impl::AddMesh(const Shape& shape, uint32_t shapeId) {
    const TriangleMesh& mesh = shape.Mesh();
    RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    // New (Embree-owned) buffers are padded by Embree for its 16-byte loads.
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.positions.size()));
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.TriangleCount()));
    ThrowIfError("allocating a triangle mesh");
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.positions[i][k];
    for (size_t i = 0; i < mesh.indices.size(); ++i) idx[i] = mesh.indices[i];
    meshFilterData.push_back(std::make_unique<MeshFilterData>(mesh));
    Attach(g, meshFilterData.back().get(), FilterTriangleHits, shapeId);
}

void RayCaster::Impl::AddSphere(const Shape& shape, uint32_t shapeId) {
    const Sphere& sphere = shape.GetSphere();
    RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
    ThrowIfError("allocating a sphere");
    v[0] = sphere.center.x;
    v[1] = sphere.center.y;
    v[2] = sphere.center.z;
    v[3] = sphere.radius;
    Attach(g, const_cast<Shape*>(&shape), FilterSphereHits, shapeId);
}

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

QueryContext MakeContext(const Ray& ray) {
    QueryContext context;
    rtcInitIntersectContext(&context.embree);
    context.tMax = ray.tMax;
    return context;
}

/// The hit point recomputed from the primitive, more precise than o + t d: the
/// barycentric interpolation of the triangle's vertices (Embree's u, v weigh v1, v2),
/// or the projection of o + t d onto the sphere. Computed in double, rounded once.
Vec3 RefineHit(const Shape& shape, uint32_t prim, float u, float v, const Ray& ray,
               float t) {
    if (!shape.IsSphere()) return shape.PointOnTriangle(prim, u, v);
    const Sphere& s = shape.GetSphere();
    Vec3d c = ToDouble(s.center);
    Vec3d w = Sub({ray.o.x + double(t) * ray.d.x, ray.o.y + double(t) * ray.d.y,
                   ray.o.z + double(t) * ray.d.z},
                  c);
    double k = double(s.radius) / std::sqrt(Dot(w, w));
    return {float(c.x + k * w.x), float(c.y + k * w.y), float(c.z + k * w.z)};
}

/// Distance by which a point leaves a surface: 2^-18 of its largest coordinate. The
/// point is only known to ~2^-24 of that (float rounding of it and of the vertices),
/// and the neighbours of a flat triangle are coplanar with it only to that order, so a
/// ray grazing a wall must pass a few times 2^-24 |p| above it. Measured with
/// test/stat/ray_robustness_test: 2^-20 passes, 2^-22 lets 7 in 1e5 shadow rays
/// between points of one rotated wall hit its other triangle (without the filters,
/// 2^-22 also fails on spheres). 2^-18 keeps a factor of 4 over the last passing value
/// and stays under 4 ppm of the distance from the origin.
float OffsetDistance(const Vec3& p) {
    return kOffsetScale * std::max(MaxComponent(Abs(p)), kMinMagnitude);
}

/// `p` moved off its surface (normal `ng`) to the side that `towards` points to.
Vec3 OffsetOrigin(const Vec3& p, const Vec3& ng, const Vec3& towards) {
    if (ng == Vec3(0)) return p;  // a medium vertex: there is no surface to leave
    float delta = OffsetDistance(p);
    return p + ng * (Dot(ng, towards) < 0 ? -delta : delta);
}

}  // namespace

RayCaster::RayCaster(const std::vector<const Shape*>& shapes)
    : impl_(std::make_unique<Impl>()), shapes_(shapes) {
    for (uint32_t id = 0; id < shapes_.size(); ++id) {
        const Shape& s = *shapes_[id];
        bounds_.Expand(s.Bounds());
        if (s.IsSphere())
            impl_->AddSphere(s, id);
        else if (s.Mesh().TriangleCount() > 0)
            impl_->AddMesh(s, id);
    }
    rtcCommitScene(impl_->scene.get());
    impl_->ThrowIfError("building the scene");
}

RayCaster::~RayCaster() = default;

std::optional<SurfaceHit> RayCaster::Intersect(const Ray& ray) const {
    RTCRayHit rh = MakeRayHit(ray);
    QueryContext context = MakeContext(ray);
    rtcIntersect1(impl_->scene.get(), &context.embree, &rh);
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
    QueryContext context = MakeContext(ray);
    rtcOccluded1(impl_->scene.get(), &context.embree, &rh.ray);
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
