#include "mlt/scene/obj_loader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "mlt/core/error.h"
#include "support/input_error.h"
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

/// The message of the InputError that loading `text` (as bad.obj) throws.
std::string LoadMessage(const std::string& text, const Transform& toWorld = Transform()) {
    std::string path = WriteFile(test::TempDir("obj_loader_hostile"), "bad.obj", text);
    const InputError e = test::InputErrorOf([&] { LoadObj(path, toWorld); });
    EXPECT_EQ(e.file(), path) << text;
    return e.message();
}

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

// Issue 11, class 9: tinyobjloader read these as numbers (nan, inf) or as 0.
TEST(ObjLoaderHostile, GarbageVerticesAreRefusedWithTheirLine) {
    const std::string face = "f 1 2 3\n";
    EXPECT_EQ(LoadMessage(std::string(kTriangle) + "v nan 0 0\n" + face),
              "line 4: vertex coordinate 'nan' is not finite");
    EXPECT_EQ(LoadMessage("v 0 0 0\nv 1 -inf 0\nv 0 1 0\n" + face),
              "line 2: vertex coordinate '-inf' is not finite");
    EXPECT_EQ(LoadMessage("v 0 0 0\nv 1 0 0\nv x y z\n" + face),
              "line 3: 'x' is not a number");
    EXPECT_EQ(LoadMessage("v 0 0 0\nv 1 0\nv 0 1 0\n" + face),
              "line 2: a vertex needs 3 coordinates, got 2 values");
    EXPECT_EQ(LoadMessage("v 0 0 0\nv 1 0 0\nv 0 1 0 1 1\n" + face),
              "line 3: a vertex needs 3 coordinates, got 5 values");
    // Accepted forms: x y z w, vertex colours, CRLF line ends, faces before vertices,
    // comments after a vertex.
    std::string path =
        WriteFile(test::TempDir("obj_loader_hostile"), "ok.obj",
                  "f 1 2 3\r\nv 0 0 0 1\r\nv 1 0 0 1 0 0\r\nv 0 1 0 # c\r\n");
    EXPECT_EQ(LoadObj(path, Transform()).TriangleCount(), 1u);
}

// Class 10: 99999999999999 overflowed tinyobjloader's int and was reported as vertex
// 276447231.
TEST(ObjLoaderHostile, IndicesOutOfRangeAreReportedAsWritten) {
    EXPECT_EQ(
        LoadMessage(std::string(kTriangle) + "\nf 1 2 99999999999999\n"),
        "line 5: vertex index 99999999999999 is out of range; the file has 3 vertices");
    EXPECT_EQ(LoadMessage(std::string(kTriangle) + "f 1 2 999999999999999999999\n"),
              "line 4: vertex index 999999999999999999999 is out of range (indices start "
              "at 1)");
    EXPECT_EQ(LoadMessage(std::string(kTriangle) + "f 0 1 2\n"),
              "line 4: vertex index 0 is out of range (indices start at 1)");
    EXPECT_EQ(
        LoadMessage(std::string(kTriangle) + "f -1 -2 -4\n"),
        "line 4: vertex index -4 is out of range; 3 vertices are defined before this "
        "line");
    EXPECT_EQ(LoadMessage(std::string(kTriangle) + "f 1 2 x/1\n"),
              "line 4: 'x/1' is not a vertex index");
}

// Class 8: 1e30 coordinates made the light distribution's weights infinite (an
// internal check naming a source path) and Embree's rays invalid (an abort).
TEST(ObjLoaderHostile, CoordinatesBeyondTheWorldLimitAreRefused) {
    EXPECT_EQ(LoadMessage("v 0 0 0\nv 1e30 0 0\nv 0 1 0\nf 1 2 3\n"),
              "line 2: vertex 2 lies at x = 1e+30 in world space; coordinates must be "
              "within +-1e+15");
    // The limit applies in world space, after the scene's transform.
    EXPECT_EQ(LoadMessage(std::string(kTriangle) + "f 1 2 3\n",
                          Transform::Scale(Vec3(1, 1e16f, 1))),
              "line 3: vertex 3 lies at y = 1e+16 in world space; coordinates must be "
              "within +-1e+15");
}

// Class 6: /dev/zero was read until memory ran out; a FIFO blocked forever.
TEST(ObjLoaderHostile, SpecialFilesAreRefused) {
    EXPECT_EQ(test::InputErrorOf([] { LoadObj("/dev/zero", Transform()); }).message(),
              "cannot open OBJ file: not a regular file");
}

}  // namespace
}  // namespace mlt
