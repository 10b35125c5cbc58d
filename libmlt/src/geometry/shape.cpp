#include "mlt/geometry/shape.h"

#include <array>
#include <cmath>

#include "mlt/core/error.h"
#include "mlt/core/math.h"
#include "mlt/core/sampling.h"

namespace mlt {

namespace {

struct Vec3d {
    double x, y, z;
};

Vec3d ToDouble(const Vec3& v) { return {v.x, v.y, v.z}; }

Vec3d Cross(const Vec3d& a, const Vec3d& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// (v1 - v0) x (v2 - v0) of triangle `tri` in double: its length is twice the area.
Vec3d TriangleCross(const TriangleMesh& mesh, size_t tri) {
    Vec3d v0 = ToDouble(mesh.positions[mesh.indices[3 * tri]]);
    Vec3d v1 = ToDouble(mesh.positions[mesh.indices[3 * tri + 1]]);
    Vec3d v2 = ToDouble(mesh.positions[mesh.indices[3 * tri + 2]]);
    return Cross({v1.x - v0.x, v1.y - v0.y, v1.z - v0.z},
                 {v2.x - v0.x, v2.y - v0.y, v2.z - v0.z});
}

double Length(const Vec3d& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

/// Keeps the triangles of non-zero, finite area; checks that indices are in range.
TriangleMesh DropDegenerate(TriangleMesh mesh) {
    MLT_CHECK(mesh.indices.size() % 3 == 0);
    for (uint32_t i : mesh.indices) MLT_CHECK(i < mesh.positions.size());
    size_t kept = 0;
    for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
        double twiceArea = Length(TriangleCross(mesh, t));
        if (!(twiceArea > 0) || !std::isfinite(twiceArea)) continue;
        for (int k = 0; k < 3; ++k) mesh.indices[3 * kept + k] = mesh.indices[3 * t + k];
        ++kept;
    }
    mesh.indices.resize(3 * kept);
    return mesh;
}

}  // namespace

Shape::Shape(TriangleMesh mesh) : data_(DropDegenerate(std::move(mesh))) {
    const TriangleMesh& m = Mesh();
    std::vector<double> areas(m.TriangleCount());
    triangles_.reserve(m.TriangleCount());
    double total = 0;
    for (size_t t = 0; t < areas.size(); ++t) {
        areas[t] = 0.5 * Length(TriangleCross(m, t));
        total += areas[t];
        triangles_.push_back(MakeTriangleInfo(m, t));
    }
    if (!areas.empty()) triangleAreas_ = Distribution1D(areas);
    area_ = float(total);
}

Shape::Shape(Sphere sphere) : data_(sphere) {
    MLT_CHECK(sphere.radius > 0 && std::isfinite(sphere.radius));
    area_ = 4 * kPi * sphere.radius * sphere.radius;
}

AABB Shape::Bounds() const {
    AABB b;
    if (IsSphere()) {
        const Sphere& s = GetSphere();
        return AABB(s.center - Vec3(s.radius), s.center + Vec3(s.radius));
    }
    for (uint32_t i : Mesh().indices) b.Expand(Mesh().positions[i]);
    return b;
}

AreaSample Shape::SampleArea(Vec2 u, float uPrim) const {
    MLT_CHECK(area_ > 0);
    if (IsSphere()) {
        const Sphere& s = GetSphere();
        // In double, with w renormalised, so that points near the world origin are
        // on the sphere to their own precision rather than to that of the centre.
        Vec3 w = SampleUniformSphere(u);
        Vec3d wd = ToDouble(w);
        double k = double(s.radius) / Length(wd);
        Vec3 p(float(s.center.x + k * wd.x), float(s.center.y + k * wd.y),
               float(s.center.z + k * wd.z));
        w = Normalize(w);
        return {p, s.flipNormals ? -w : w, 1 / area_};
    }
    uint32_t tri = uint32_t(triangleAreas_.Sample(uPrim));
    Vec2 b = SampleUniformTriangle(u);  // weights of v0 and v1
    Vec3 p = PointOnTriangle(tri, b.y, std::max(0.0f, 1 - b.x - b.y));
    return {p, Normal(tri, p), 1 / area_};
}

Vec3 Shape::Normal(uint32_t prim, const Vec3& p) const {
    if (IsSphere()) {
        const Sphere& s = GetSphere();
        Vec3 n = Normalize(p - s.center);
        return s.flipNormals ? -n : n;
    }
    MLT_DCHECK(prim < triangles_.size());
    return TriangleNormal(prim);
}

Shape::TriangleInfo Shape::MakeTriangleInfo(const TriangleMesh& m, size_t tri) {
    Vec3d v[3];
    double vmax = 0;
    for (int k = 0; k < 3; ++k) {
        const Vec3& p = m.positions[m.indices[3 * tri + k]];
        v[k] = ToDouble(p);
        vmax = std::max(vmax, double(MaxComponent(Abs(p))));
    }
    Vec3d c = TriangleCross(m, tri);
    double twiceArea = Length(c);
    TriangleInfo info;
    info.n = Vec3(float(c.x / twiceArea), float(c.y / twiceArea), float(c.z / twiceArea));
    // Weight b_k is the distance to the opposite edge e_k over the height 2A / |e_k|.
    // Keep every distance >= 4 ulps of the coordinates: 2 for rounding the point, 2
    // for rounding the ray origin offset from it.
    double margin = 0x1p-21 * vmax;
    for (int k = 0; k < 3; ++k) {
        const Vec3d& a = v[(k + 1) % 3];
        const Vec3d& b = v[(k + 2) % 3];
        info.minB[k] =
            margin * Length(Vec3d{b.x - a.x, b.y - a.y, b.z - a.z}) / twiceArea;
    }
    // Else the triangle is too small for an inset: barycentrics are kept as they are.
    info.inset = info.minB[0] + info.minB[1] + info.minB[2] < 0.5;
    return info;
}

Vec3 Shape::PointOnTriangle(uint32_t prim, float b1, float b2) const {
    const TriangleMesh& m = Mesh();
    MLT_DCHECK(prim < triangles_.size());
    const TriangleInfo& info = triangles_[prim];
    // Clamped, for barycentrics that rounding has taken slightly outside. (Scalars, not
    // an array: packed reloads of scalar stores would stall store forwarding.)
    double w0 = std::max(0.0, 1.0 - double(b1) - double(b2));
    double w1 = std::max(0.0, double(b1)), w2 = std::max(0.0, double(b2));
    double sum = w0 + w1 + w2;
    if (sum != 1) {  // x / 1 == x: the usual case needs no division
        w0 /= sum;
        w1 /= sum;
        w2 /= sum;
    }
    if (info.inset) {  // moved inside by the precomputed least weights
        double keep = 1 - (info.minB[0] + info.minB[1] + info.minB[2]);
        w0 = info.minB[0] + keep * w0;
        w1 = info.minB[1] + keep * w1;
        w2 = info.minB[2] + keep * w2;
    }
    const uint32_t* tri = &m.indices[3 * size_t(prim)];
    Vec3d v0 = ToDouble(m.positions[tri[0]]), v1 = ToDouble(m.positions[tri[1]]),
          v2 = ToDouble(m.positions[tri[2]]);
    return Vec3(float(w0 * v0.x + w1 * v1.x + w2 * v2.x),
                float(w0 * v0.y + w1 * v1.y + w2 * v2.y),
                float(w0 * v0.z + w1 * v1.z + w2 * v2.z));
}

std::ostream& operator<<(std::ostream& os, const Shape& s) {
    if (s.IsSphere()) {
        const Sphere& sp = s.GetSphere();
        return os << "Shape{sphere center=" << sp.center << " radius=" << sp.radius
                  << " flipNormals=" << sp.flipNormals << " area=" << s.Area() << "}";
    }
    return os << "Shape{mesh triangles=" << s.Mesh().TriangleCount()
              << " vertices=" << s.Mesh().positions.size() << " area=" << s.Area()
              << " bounds=" << s.Bounds() << "}";
}

TriangleMesh MakeQuad(const Vec3& center, const Vec3& normal, const Vec3& u, float sizeU,
                      float sizeV) {
    Vec3 n = Normalize(normal);
    Vec3 du = Normalize(u - n * Dot(u, n)) * (0.5f * sizeU);
    Vec3 dv = Normalize(Cross(n, du)) * (0.5f * sizeV);
    TriangleMesh mesh;
    // Counter-clockwise seen from the side `n` points to: (du x dv) is along n.
    mesh.positions = {center - du - dv, center + du - dv, center + du + dv,
                      center - du + dv};
    mesh.indices = {0, 1, 2, 0, 2, 3};
    return mesh;
}

TriangleMesh MakeBox(const Vec3& lo, const Vec3& hi, bool flipNormals) {
    Vec3 a = Min(lo, hi), b = Max(lo, hi);
    TriangleMesh mesh;
    for (int i = 0; i < 8; ++i)  // corner i has bit k set when coordinate k is `b`
        mesh.positions.emplace_back(i & 1 ? b.x : a.x, i & 2 ? b.y : a.y,
                                    i & 4 ? b.z : a.z);
    for (int axis = 0; axis < 3; ++axis) {
        int ax1 = (axis + 1) % 3, ax2 = (axis + 2) % 3;
        for (int side = 0; side < 2; ++side) {
            // Corners (0,0), (1,0), (1,1), (0,1) in (ax1, ax2) turn counter-clockwise
            // about +axis, since e_ax1 x e_ax2 = e_axis; reverse them for -axis.
            std::array<uint32_t, 4> c;
            const int steps[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (int k = 0; k < 4; ++k)
                c[k] = uint32_t((side << axis) | (steps[k][0] << ax1) |
                                (steps[k][1] << ax2));
            if ((side == 0) != flipNormals) std::swap(c[1], c[3]);
            mesh.indices.insert(mesh.indices.end(), {c[0], c[1], c[2], c[0], c[2], c[3]});
        }
    }
    return mesh;
}

}  // namespace mlt
