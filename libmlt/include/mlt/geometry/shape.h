#pragma once
/// Shape data in world space, independent of the ray caster: triangle meshes (from
/// OBJ files, quads and boxes) and analytic spheres. A shape can be sampled by area,
/// which area lights use. Immutable after construction; thread-safe to read. A mesh
/// keeps, per triangle, its unit normal and the inset of PointOnTriangle (48 bytes),
/// so that hits and area samples cost no square root and usually no division.

#include <cstdint>
#include <ostream>
#include <variant>
#include <vector>

#include "mlt/core/aabb.h"
#include "mlt/core/distribution.h"
#include "mlt/core/math.h"
#include "mlt/core/vec.h"

namespace mlt {

struct TriangleMesh {
    std::vector<Vec3> positions;  ///< world space
    std::vector<uint32_t>
        indices;  ///< 3 per triangle, counter-clockwise = front (normal)
    size_t TriangleCount() const { return indices.size() / 3; }
};

struct Sphere {
    Vec3 center;
    float radius = 1;
    bool flipNormals = false;  ///< normals point inwards (a camera inside a sphere)
};

/// A point on a shape, sampled by area.
struct AreaSample {
    Vec3 p;
    Vec3 n;         ///< unit geometric normal (outward as the shape defines it)
    float pdfArea;  ///< density with respect to area, 1 / total area
};

inline std::ostream& operator<<(std::ostream& os, const AreaSample& a) {
    return os << "AreaSample{p=" << a.p << " n=" << a.n << " pdfArea=" << a.pdfArea
              << "}";
}

class Shape {
public:
    explicit Shape(TriangleMesh mesh);  ///< drops degenerate (zero-area) triangles
    explicit Shape(Sphere sphere);

    bool IsSphere() const { return std::holds_alternative<Sphere>(data_); }
    const TriangleMesh& Mesh() const { return std::get<TriangleMesh>(data_); }
    const Sphere& GetSphere() const { return std::get<Sphere>(data_); }
    float Area() const { return area_; }
    AABB Bounds() const;
    /// Uniform point on the surface (density 1 / Area()): `uPrim` picks a triangle in
    /// proportion to its area (unused for spheres), `u` the point within it.
    /// Precondition: Area() > 0 (MLT_CHECK).
    AreaSample SampleArea(Vec2 u, float uPrim) const;
    /// Unit geometric normal of triangle `prim` (ignored for spheres) at `p`: for a
    /// mesh, (v1 - v0) x (v2 - v0) normalised in double, precomputed.
    Vec3 Normal(uint32_t prim, const Vec3& p) const;
    /// Normal(prim, p) of a mesh, inline. Precondition: a mesh, prim in range.
    const Vec3& TriangleNormal(uint32_t prim) const { return triangles_[prim].n; }
    /// The point (1 - b1 - b2) v0 + b1 v1 + b2 v2 of triangle `prim` of a mesh,
    /// computed in double and moved inside the triangle by a few ulps of its vertices'
    /// coordinates, so that rounding to float never takes it past an edge (onto or
    /// beyond a neighbouring wall). Precondition: a mesh; b1, b2 >= 0 and
    /// b1 + b2 <= 1 up to rounding (they are clamped).
    Vec3 PointOnTriangle(uint32_t prim, float b1, float b2) const;

private:
    /// What PointOnTriangle and Normal need of one triangle, computed once.
    struct TriangleInfo {
        Vec3 n;          ///< unit geometric normal
        double minB[3];  ///< least barycentric weight of each vertex (the inset)
        bool inset;      ///< whether minB applies (false: triangle too small for it)
    };
    static TriangleInfo MakeTriangleInfo(const TriangleMesh& m, size_t tri);

    std::variant<TriangleMesh, Sphere> data_;
    std::vector<TriangleInfo> triangles_;  ///< per triangle of a mesh; empty for spheres
    Distribution1D triangleAreas_;
    float area_ = 0;
};

std::ostream& operator<<(std::ostream& os, const Shape& s);

/// Builders for the scene file's primitive shapes (before any transform).
/// A sizeU x sizeV rectangle centred at `center` in the plane of unit `normal`: sides
/// along `u` (made orthogonal to `normal`) and `normal` x `u`. Two counter-clockwise
/// triangles whose geometric normal is `normal`.
TriangleMesh MakeQuad(const Vec3& center, const Vec3& normal, const Vec3& u, float sizeU,
                      float sizeV);
/// Box of 12 triangles with outward normals (inward when `flipNormals`).
TriangleMesh MakeBox(const Vec3& lo, const Vec3& hi, bool flipNormals);

}  // namespace mlt
