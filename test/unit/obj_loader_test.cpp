#include "mlt/scene/obj_loader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "mlt/core/error.h"
#include "support/paths.h"

namespace mlt {
namespace {

std::string WriteFile(const std::string& dir, const std::string& name,
                      const std::string& text) {
    std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
}

/// A unit square in z = 0 (one quad face, facing +z) and a triangle in another object.
const char* kTwoObjects =
    "# test\n"
    "o square\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "f 1 2 3 4\n"
    "o triangle\n"
    "v 0 0 1\nv 1 0 1\nv 0 1 1\n"
    "f 5 6 7\n";

Vec3 FaceNormal(const TriangleMesh& m, size_t t) {
    Vec3 v0 = m.positions[m.indices[3 * t]], v1 = m.positions[m.indices[3 * t + 1]],
         v2 = m.positions[m.indices[3 * t + 2]];
    return Normalize(Cross(v1 - v0, v2 - v0));
}

TEST(ObjLoader, MergesShapesTriangulatesAndTransforms) {
    std::string dir = test::TempDir("obj_loader");
    std::string path = WriteFile(dir, "two.obj", kTwoObjects);
    Transform toWorld = Transform::Translate(Vec3(10, 0, 0)) * Transform::Scale(Vec3(2));
    TriangleMesh m = LoadObj(path, toWorld);
    ASSERT_EQ(m.TriangleCount(), 3u);
    ASSERT_EQ(m.positions.size(), 7u);
    EXPECT_EQ(m.positions[2], Vec3(12, 2, 0));
    EXPECT_EQ(m.positions[4], Vec3(10, 0, 2));
    for (size_t t = 0; t < 3; ++t)
        EXPECT_NEAR(Distance(FaceNormal(m, t), Vec3(0, 0, 1)), 0, 1e-6);
    Shape s(m);
    EXPECT_NEAR(s.Area(), 4 + 2, 1e-5);
}

TEST(ObjLoader, MirrorTransformKeepsFrontFaces) {
    std::string dir = test::TempDir("obj_loader_mirror");
    std::string path = WriteFile(dir, "two.obj", kTwoObjects);
    TriangleMesh m = LoadObj(path, Transform::Scale(Vec3(1, 1, -1)));
    // The square faced +z, the way the mirror now maps to -z.
    for (size_t t = 0; t < 3; ++t)
        EXPECT_NEAR(Distance(FaceNormal(m, t), Vec3(0, 0, -1)), 0, 1e-6);
}

TEST(ObjLoader, MissingFileThrowsInputErrorNamingIt) {
    std::string path = test::TempDir("obj_loader_missing") + "/absent.obj";
    try {
        LoadObj(path, Transform());
        FAIL() << "no exception";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
}

TEST(ObjLoader, EmptyMeshThrowsInputError) {
    std::string dir = test::TempDir("obj_loader_empty");
    std::string path = WriteFile(dir, "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    try {
        LoadObj(path, Transform());
        FAIL() << "no exception";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.message(), "mesh has no triangles");
    }
}

TEST(ObjLoader, FaceWithMissingVertexOrParseErrorThrowsInputError) {
    std::string dir = test::TempDir("obj_loader_bad");
    for (const char* face : {"f 1 2 9\n", "f 1 2 abc\n"}) {
        std::string path =
            WriteFile(dir, "bad.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n") + face);
        try {
            LoadObj(path, Transform());
            FAIL() << "no exception for " << face;
        } catch (const InputError& e) {
            EXPECT_EQ(e.file(), path);
            EXPECT_FALSE(e.message().empty());
        }
    }
}

}  // namespace
}  // namespace mlt
