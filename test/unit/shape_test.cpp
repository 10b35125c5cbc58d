#include "mlt/geometry/shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mlt/core/rng.h"
#include "support/chi2.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

Vec3 TriangleNormal(const TriangleMesh& m, size_t t) {
    Vec3 v0 = m.positions[m.indices[3 * t]], v1 = m.positions[m.indices[3 * t + 1]],
         v2 = m.positions[m.indices[3 * t + 2]];
    return Normalize(Cross(v1 - v0, v2 - v0));
}

Vec3 TriangleCentroid(const TriangleMesh& m, size_t t) {
    return (m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] +
            m.positions[m.indices[3 * t + 2]]) /
           3.0f;
}

TEST(Shape, QuadAreaNormalAndExtents) {
    Vec3 n = Normalize(Vec3(1, 2, -0.5f)), u(1, 0, 0);  // u not orthogonal to n
    Vec3 c(3, -1, 2);
    TriangleMesh m = MakeQuad(c, n, u, 2, 3);
    ASSERT_EQ(m.TriangleCount(), 2u);
    Shape s(m);
    EXPECT_NEAR(s.Area(), 6, 1e-5);
    for (uint32_t t = 0; t < 2; ++t) {
        EXPECT_NEAR(Distance(TriangleNormal(m, t), n), 0, 1e-6);
        EXPECT_NEAR(Distance(s.Normal(t, TriangleCentroid(m, t)), n), 0, 1e-6);
    }
    Vec3 uo = Normalize(u - n * Dot(u, n)), vo = Cross(n, uo);
    for (const Vec3& p : m.positions) {
        EXPECT_NEAR(std::abs(Dot(p - c, uo)), 1.0f, 1e-5) << p;
        EXPECT_NEAR(std::abs(Dot(p - c, vo)), 1.5f, 1e-5) << p;
        EXPECT_NEAR(Dot(p - c, n), 0, 1e-5) << p;
    }
}

TEST(Shape, BoxAreaAndOutwardOrInwardNormals) {
    Vec3 lo(-1, 0, 2), hi(1, 3, 2.5f);
    for (bool flip : {false, true}) {
        TriangleMesh m = MakeBox(lo, hi, flip);
        ASSERT_EQ(m.TriangleCount(), 12u);
        Shape s(m);
        EXPECT_NEAR(s.Area(), 2 * (2 * 3 + 3 * 0.5 + 2 * 0.5), 1e-5);
        EXPECT_EQ(s.Bounds().lo, lo);
        EXPECT_EQ(s.Bounds().hi, hi);
        Vec3 center = (lo + hi) * 0.5f;
        for (uint32_t t = 0; t < 12; ++t) {
            Vec3 ng = s.Normal(t, TriangleCentroid(m, t));
            Vec3 out = TriangleCentroid(m, t) - center;
            // An axis-aligned unit normal along the face's axis, outward unless flipped.
            EXPECT_NEAR(MaxComponent(Abs(ng)), 1, 1e-6) << ng;
            EXPECT_EQ(Dot(ng, out) > 0, !flip) << "triangle " << t << " " << ng;
        }
    }
}

TEST(Shape, SphereAreaBoundsAndNormals) {
    Shape s(Sphere{Vec3(1, 2, 3), 2, false});
    EXPECT_TRUE(s.IsSphere());
    EXPECT_NEAR(s.Area(), 16 * kPi, 1e-4);
    EXPECT_EQ(s.Bounds().lo, Vec3(-1, 0, 1));
    EXPECT_EQ(s.Bounds().hi, Vec3(3, 4, 5));
    EXPECT_NEAR(Distance(s.Normal(0, Vec3(1, 2, 5)), Vec3(0, 0, 1)), 0, 1e-6);
    Shape inward(Sphere{Vec3(1, 2, 3), 2, true});
    EXPECT_NEAR(Distance(inward.Normal(0, Vec3(3, 2, 3)), Vec3(-1, 0, 0)), 0, 1e-6);
}

TEST(Shape, DropsDegenerateTriangles) {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
    m.indices = {0, 1, 2, 0, 1, 3, 2, 2, 1};  // the last two have zero area
    Shape s(m);
    EXPECT_EQ(s.Mesh().TriangleCount(), 1u);
    EXPECT_NEAR(s.Area(), 0.5, 1e-6);
}

/// A unit square in z = 1 split into four triangles of unequal areas around an
/// off-centre vertex (areas 0.075, 0.1, 0.425, 0.4), with a degenerate one as well.
TriangleMesh UnequalSquare() {
    TriangleMesh m;
    m.positions = {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {0.8f, 0.15f, 1}};
    m.indices = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4, 0, 0, 4};
    return m;
}

TEST(Shape, AreaSamplesLieOnTheSurfaceWithDensityOneOverArea) {
    Rng rng(11);
    std::vector<Shape> shapes;
    shapes.emplace_back(MakeBox(Vec3(-1, -2, -3), Vec3(4, 5, 6), false));
    shapes.emplace_back(UnequalSquare());
    shapes.emplace_back(Sphere{Vec3(10, -3, 2), 0.5f, true});
    for (const Shape& s : shapes) {
        for (int i = 0; i < 2000; ++i) {
            AreaSample a = s.SampleArea(rng.Uniform2(), rng.Uniform());
            EXPECT_FLOAT_EQ(a.pdfArea, 1 / s.Area()) << s;
            EXPECT_NEAR(Length(a.n), 1, 1e-5);
            EXPECT_TRUE(s.Bounds().Contains(a.p) || s.IsSphere()) << s << a.p;
            if (s.IsSphere()) {
                const Sphere& sp = s.GetSphere();
                EXPECT_NEAR(Distance(a.p, sp.center), sp.radius, 1e-5);
                EXPECT_NEAR(Distance(a.n, s.Normal(0, a.p)), 0, 1e-4);
            } else {
                // On the plane of some face whose normal matches the sample's.
                bool onFace = false;
                const TriangleMesh& m = s.Mesh();
                for (uint32_t t = 0; t < m.TriangleCount(); ++t) {
                    Vec3 v0 = m.positions[m.indices[3 * t]];
                    if (std::abs(Dot(a.p - v0, s.Normal(t, a.p))) < 1e-5f &&
                        Distance(a.n, s.Normal(t, a.p)) < 1e-6f)
                        onFace = true;
                }
                EXPECT_TRUE(onFace) << s << " " << a.p;
            }
        }
    }
}

// False-alarm rate: 2e-6 (one chi-square test, support/chi2.h, where the old bound was
// the Wilson-Hilferty quantile at z = 3.7, about 1e-4; 2777 expected per cell).
TEST(Shape, AreaSamplingIsUniformOverUnequalTriangles) {
    Shape s(UnequalSquare());
    ASSERT_EQ(s.Mesh().TriangleCount(), 4u);
    ASSERT_NEAR(s.Area(), 1, 1e-6);
    const int cells = 12, n = 400000;
    std::vector<double> counts(cells * cells, 0);
    Rng rng(test::Seed(5));
    for (int i = 0; i < n; ++i) {
        AreaSample a = s.SampleArea(rng.Uniform2(), rng.Uniform());
        int cx = Clamp(int(a.p.x * cells), 0, cells - 1);
        int cy = Clamp(int(a.p.y * cells), 0, cells - 1);
        ++counts[cy * cells + cx];
    }
    std::vector<double> expected(counts.size(), double(n) / (cells * cells));
    test::Chi2Result r = test::Chi2FromCounts(counts, expected, test::kCaseFalseAlarm);
    EXPECT_TRUE(r.Passed()) << r.details;
}

TEST(Shape, PrintsItself) {
    std::ostringstream os;
    os << Shape(MakeBox(Vec3(0), Vec3(1), false)) << Shape(Sphere{});
    EXPECT_NE(os.str().find("triangles=12"), std::string::npos) << os.str();
    EXPECT_NE(os.str().find("sphere"), std::string::npos) << os.str();
}

}  // namespace
}  // namespace mlt
