// The only file that includes Embree. One device and one scene per RayCaster; each
// mesh is a triangle geometry, each sphere an analytic sphere-point geometry, unless
// the scene has few spheres (RayCasterOptions::maxDirectSpheres): those are
// intersected here, in double, and only the triangles go to Embree.
//
// Robustness has three parts:
// 1. SpawnRay moves the origin off its surface by 2^-18 of the point's largest
//    coordinate (OffsetDistance).
// 2. Hit points are recomputed from the primitive in double and rounded once; triangle
//    points are kept a few ulps inside their triangle (Shape::PointOnTriangle).
// 3. A hit is real only if, in double, the segment [o, o + tMax d] crosses the
//    triangle's plane, or reaches the sphere root (IsRealHit; direct spheres are
//    intersected in double in the first place). Embree's single-precision tests err
//    by a few ulps of the primitive's coordinates, which near the world origin can
//    exceed any offset relative to |p|; this check removes those self-hits at every
//    scale.
//
// Part 3 is a context filter (RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION), set per query,
// so that Intersect checks one hit per query rather than every candidate: Embree
// finds the closest candidate without filter, and only when IsRealHit rejects it is
// the query repeated with the filter on every candidate (rare: none in 2e5 path
// tracer rays in the Cornell box). Occluded keeps the filter on: a shadow ray with no
// candidate never calls it, a blocked one usually calls it once, where a repeated
// query would cost a whole traversal for the 17% of shadow rays that are blocked.
// With a null context filter Embree runs as fast as without the flag (measured: same
// instruction count).
//
// Not RTC_SCENE_FLAG_ROBUST: test/stat/ray_robustness_test passes without it, also at
// 10x its rays and with other seeds, where the counts are the same with and without
// the flag (1 leak in 10^6 rays in some rooms either way: a direction sampled tangent
// to the wall, which SpawnRay offsets to the wrong side). The flag cost ~40% more
// instructions per ray.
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

/// Embree's context extended with the query's tMax, which IsRealHit needs (Embree
/// overwrites the ray's tfar with the candidate's distance before calling a filter).
struct QueryContext {
    RTCIntersectContext embree;  // first: Embree hands its address back to the filter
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

/// A query's ray in double, Embree's candidate distance and the query's tMax.
struct CheckRay {
    Vec3d o, d;
    double tHit, tMax;
};

/// The plane of a triangle in double, from its float vertices: n . x = offset, with
/// n = (v1 - v0) x (v2 - v0) unnormalised.
struct TrianglePlane {
    Vec3d n;
    double offset;
};

/// A sphere in double: centre and squared radius.
struct SphereD {
    Vec3d center;
    double radius2;
};

/// What the hit checks need of one shape, precomputed: the planes of a mesh's
/// triangles, or the sphere in double. The user data of its Embree geometry.
struct GeometryData {
    const Shape* shape;
    uint32_t shapeId;
    std::vector<TrianglePlane> planes;
    SphereD sphere{};
    GeometryData(const Shape& s, uint32_t id) : shape(&s), shapeId(id) {
        if (s.IsSphere()) {
            double r = s.GetSphere().radius;
            sphere = {ToDouble(s.GetSphere().center), r * r};
            return;
        }
        const TriangleMesh& m = s.Mesh();
        planes.resize(m.TriangleCount());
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
bool CrossesPlane(const TrianglePlane& plane, const CheckRay& ray) {
    double side = Dot(ray.o, plane.n) - plane.offset, towards = Dot(ray.d, plane.n);
    if (side == 0 || towards == 0 || (side > 0) == (towards > 0)) return false;
    return -side / towards < ray.tMax;
}

/// The roots t0 <= t1 of |o + t d - c|^2 = r^2 in double (Press et al., Numerical
/// Recipes 5.6: both without cancellation); false if the ray misses.
bool SphereRoots(const SphereD& s, const CheckRay& ray, double* t0, double* t1) {
    Vec3d oc = Sub(ray.o, s.center);
    double a = Dot(ray.d, ray.d), b = Dot(oc, ray.d), c = Dot(oc, oc) - s.radius2;
    double disc = b * b - a * c;
    if (disc < 0 || a == 0) return false;
    double q = -(b + std::copysign(std::sqrt(disc), b));
    *t0 = q / a;
    *t1 = q != 0 ? c / q : *t0;
    if (*t0 > *t1) std::swap(*t0, *t1);
    return true;
}

/// Whether the root of the sphere nearest to Embree's candidate distance lies in
/// (0, tMax).
bool ReachesSphereRoot(const SphereD& s, const CheckRay& ray) {
    double t0, t1;
    if (!SphereRoots(s, ray, &t0, &t1)) return false;
    double t = std::abs(t0 - ray.tHit) < std::abs(t1 - ray.tHit) ? t0 : t1;
    return t > 0 && t < ray.tMax;
}

/// The least root of the sphere in (0, tMax), or +infinity.
double FirstSphereRoot(const SphereD& s, const CheckRay& ray) {
    double t0, t1;
    if (!SphereRoots(s, ray, &t0, &t1)) return kInfinity;
    if (t0 > 0 && t0 < ray.tMax) return t0;
    if (t1 > 0 && t1 < ray.tMax) return t1;
    return kInfinity;
}

/// Whether Embree's hit of primitive `prim` of geometry `g` at ray.tHit is real (see
/// the file comment, part 3).
bool IsRealHit(const GeometryData& g, unsigned prim, const CheckRay& ray) {
    return g.shape->IsSphere() ? ReachesSphereRoot(g.sphere, ray)
                               : CrossesPlane(g.planes[prim], ray);
}

/// Embree context filter: drops the candidates that are not real hits. On every
/// Occluded query, and on an Intersect query repeated after its hit was rejected.
void FilterHits(const RTCFilterFunctionNArguments* args) {
    const auto& g = *static_cast<const GeometryData*>(args->geometryUserPtr);
    const unsigned n = args->N;
    RTCRayN* r = args->ray;
    const double tMax = reinterpret_cast<const QueryContext*>(args->context)->tMax;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] == 0) continue;
        CheckRay ray{
            {RTCRayN_org_x(r, n, i), RTCRayN_org_y(r, n, i), RTCRayN_org_z(r, n, i)},
            {RTCRayN_dir_x(r, n, i), RTCRayN_dir_y(r, n, i), RTCRayN_dir_z(r, n, i)},
            RTCRayN_tfar(r, n, i),
            tMax};
        if (!IsRealHit(g, RTCHitN_primID(args->hit, n, i), ray)) args->valid[i] = 0;
    }
}

}  // namespace

struct RayCaster::Impl {
    ErrorLog errors;  // before the device, which reports into it until released
    std::unique_ptr<RTCDeviceTy, DeviceDeleter> device;
    std::unique_ptr<RTCSceneTy, SceneDeleter> scene;
    std::vector<const GeometryData*> geometries;  ///< by Embree geomID
    std::vector<std::unique_ptr<GeometryData>> geometryData;
    std::vector<const GeometryData*> directSpheres;  ///< intersected here, not by Embree
    bool embreeEmpty = true;  ///< no geometry attached: skip the Embree call

    Impl() : device(rtcNewDevice(nullptr)) {
        if (!device)
            throw std::runtime_error("Embree: cannot create a device (error " +
                                     std::to_string(int(rtcGetDeviceError(nullptr))) +
                                     ")");
        rtcSetDeviceErrorFunction(device.get(), RecordError, &errors);
        scene.reset(rtcNewScene(device.get()));
        ThrowIfError("creating the scene");
        rtcSetSceneFlags(scene.get(), RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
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
    void Attach(RTCGeometry geometry, const Shape& shape, uint32_t shapeId);
};

void RayCaster::Impl::Attach(RTCGeometry geometry, const Shape& shape, uint32_t shapeId) {
    geometryData.push_back(std::make_unique<GeometryData>(shape, shapeId));
    rtcSetGeometryUserData(geometry, geometryData.back().get());
    rtcCommitGeometry(geometry);
    unsigned geomId = rtcAttachGeometry(scene.get(), geometry);
    rtcReleaseGeometry(geometry);
    ThrowIfError("attaching a geometry");
    if (geometries.size() <= geomId) geometries.resize(geomId + 1, nullptr);
    geometries[geomId] = geometryData.back().get();
    embreeEmpty = false;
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
    Attach(g, shape, shapeId);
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
    Attach(g, shape, shapeId);
}

namespace {

/// An Embree ray with every field initialised; t in (0, ray.tMax).
RTCRay MakeRay(const Ray& ray) {
    RTCRay r;
    r.org_x = ray.o.x;
    r.org_y = ray.o.y;
    r.org_z = ray.o.z;
    r.tnear = 0;
    r.dir_x = ray.d.x;
    r.dir_y = ray.d.y;
    r.dir_z = ray.d.z;
    r.time = 0;
    r.tfar = ray.tMax;
    r.mask = ~0u;
    r.id = 0;
    r.flags = 0;
    return r;
}

/// MakeRay with the hit fields initialised too.
RTCRayHit MakeRayHit(const Ray& ray) {
    RTCRayHit rh;
    rh.ray = MakeRay(ray);
    rh.hit.Ng_x = rh.hit.Ng_y = rh.hit.Ng_z = 0;
    rh.hit.u = rh.hit.v = 0;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

/// A context without filter (the first query), or with FilterHits (the repeat).
QueryContext MakeContext(const Ray& ray, bool filter) {
    QueryContext context;
    rtcInitIntersectContext(&context.embree);
    context.embree.filter = filter ? FilterHits : nullptr;
    context.tMax = ray.tMax;
    return context;
}

CheckRay ToCheckRay(const Ray& ray, float tHit) {
    return {ToDouble(ray.o), ToDouble(ray.d), tHit, ray.tMax};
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

/// `p` moved off its surface (normal `ng`) by `delta`, to the side that `towards`
/// points to.
Vec3 OffsetOrigin(const Vec3& p, const Vec3& ng, const Vec3& towards, float delta) {
    if (ng == Vec3(0)) return p;  // a medium vertex: there is no surface to leave
    return p + ng * (Dot(ng, towards) < 0 ? -delta : delta);
}

}  // namespace

RayCaster::RayCaster(const std::vector<const Shape*>& shapes,
                     const RayCasterOptions& options)
    : impl_(std::make_unique<Impl>()), shapes_(shapes) {
    size_t sphereCount = 0;
    for (const Shape* s : shapes_) sphereCount += s->IsSphere();
    const bool directSpheres = sphereCount <= options.maxDirectSpheres;
    for (uint32_t id = 0; id < shapes_.size(); ++id) {
        const Shape& s = *shapes_[id];
        bounds_.Expand(s.Bounds());
        if (s.IsSphere() && directSpheres) {
            impl_->geometryData.push_back(std::make_unique<GeometryData>(s, id));
            impl_->directSpheres.push_back(impl_->geometryData.back().get());
        } else if (s.IsSphere()) {
            impl_->AddSphere(s, id);
        } else if (s.Mesh().TriangleCount() > 0) {
            impl_->AddMesh(s, id);
        }
    }
    rtcCommitScene(impl_->scene.get());
    impl_->ThrowIfError("building the scene");
}

RayCaster::~RayCaster() = default;

namespace {

/// The closest direct sphere hit in (0, ray.tMax): its distance (+infinity if none)
/// and geometry.
struct DirectHit {
    double t = kInfinity;
    const GeometryData* geometry = nullptr;
};

DirectHit IntersectDirectSpheres(const std::vector<const GeometryData*>& spheres,
                                 const CheckRay& ray) {
    DirectHit best;
    for (const GeometryData* g : spheres) {
        double t = FirstSphereRoot(g->sphere, ray);
        if (t < best.t) best = {t, g};
    }
    return best;
}

/// The closest real Embree hit with t in (0, tFar): Embree's closest candidate, or, if
/// IsRealHit rejects that, the query again with the filter (file comment, part 3).
/// geomID is RTC_INVALID_GEOMETRY_ID when there is none.
RTCRayHit IntersectEmbree(RTCScene scene,
                          const std::vector<const GeometryData*>& geometries,
                          const Ray& ray, float tFar, CheckRay check) {
    Ray shortened(ray.o, ray.d, tFar);
    RTCRayHit rh = MakeRayHit(shortened);
    QueryContext context = MakeContext(ray, false);
    rtcIntersect1(scene, &context.embree, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return rh;
    check.tHit = rh.ray.tfar;
    if (IsRealHit(*geometries[rh.hit.geomID], rh.hit.primID, check)) return rh;
    rh = MakeRayHit(shortened);  // rare: check every candidate
    context = MakeContext(ray, true);
    rtcIntersect1(scene, &context.embree, &rh);
    return rh;
}

}  // namespace

std::optional<SurfaceHit> RayCaster::Intersect(const Ray& ray) const {
    const CheckRay check = ToCheckRay(ray, 0);
    DirectHit sphere = IntersectDirectSpheres(impl_->directSpheres, check);
    // Embree only up to the sphere: a triangle further away cannot be the closest.
    float tFar = sphere.geometry ? std::min(ray.tMax, float(sphere.t)) : ray.tMax;
    const GeometryData* g = sphere.geometry;
    float t = float(sphere.t), u = 0, v = 0;
    uint32_t prim = 0;
    if (!impl_->embreeEmpty) {
        RTCRayHit rh =
            IntersectEmbree(impl_->scene.get(), impl_->geometries, ray, tFar, check);
        if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
            g = impl_->geometries[rh.hit.geomID];
            t = rh.ray.tfar;
            prim = rh.hit.primID;
            u = rh.hit.u;
            v = rh.hit.v;
        }
    }
    if (!g) return std::nullopt;
    Vec3 p = RefineHit(*g->shape, prim, u, v, ray, t);
    Vec3 ng =
        g->shape->IsSphere() ? g->shape->Normal(prim, p) : g->shape->TriangleNormal(prim);
    // Built from locals, not filled field by field through a named SurfaceHit whose
    // address escapes: that one would be copied out with wide loads of narrow stores,
    // a store-forwarding stall on every ray.
    return SurfaceHit{p, ng, t, g->shapeId, prim};
}

bool RayCaster::Occluded(const Ray& ray) const {
    if (!impl_->directSpheres.empty()) {
        const CheckRay check = ToCheckRay(ray, 0);
        for (const GeometryData* g : impl_->directSpheres)
            if (FirstSphereRoot(g->sphere, check) < kInfinity) return true;
    }
    if (impl_->embreeEmpty) return false;
    RTCRay r = MakeRay(ray);
    QueryContext context = MakeContext(ray, true);
    rtcOccluded1(impl_->scene.get(), &context.embree, &r);
    return r.tfar == -kInfinity;
}

Ray SpawnRay(const Vec3& p, const Vec3& ng, const Vec3& d) {
    return Ray(OffsetOrigin(p, ng, d, OffsetDistance(p)), d);
}

Ray SpawnRayTo(const Vec3& p0, const Vec3& n0, const Vec3& p1, const Vec3& n1) {
    Vec3 o = OffsetOrigin(p0, n0, p1 - p0, OffsetDistance(p0));
    // The far end by the offset of the larger end: o + d misses p1' by the rounding of
    // d = p1' - o, ~2^-24 of the larger coordinates, which for p1 near the origin and
    // p0 far from it exceeds 2^-18 |p1|; a grazing ray then enters p1's surface before
    // tMax (measured: 1 shadow ray in 10^6 past a sphere through the origin). And
    // towards `o`, not p0: when both points lie in one plane, p0 - p1 is tangent and
    // its side is a matter of rounding, while `o` is already on the chosen side.
    Vec3 end =
        OffsetOrigin(p1, n1, o - p1, std::max(OffsetDistance(p1), OffsetDistance(o)));
    return Ray(o, end - o, 1 - kShadowEpsilon);
}

}  // namespace mlt
