// Hostile scene input (issue 11): nesting, NUL bytes, huge objects, special files,
// extreme scales. Each test names the class of input it covers.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>

#include "mlt/core/error.h"
#include "mlt/scene/scene_parser.h"
#include "support/input_error.h"
#include "support/paths.h"

namespace mlt {
namespace {

/// The InputError that parsing `json` throws (a failure if none).
InputError ParseError(const std::string& json) {
    return test::InputErrorOf([&] { ParseSceneString(json, "scene.json", "/scenes"); });
}

InputError FileError(const std::string& path) {
    return test::InputErrorOf([&] { ParseSceneFile(path); });
}

// Class 1: 100,000 levels of nesting once overflowed the stack.
TEST(SceneHostile, DeepNestingIsRefusedWithItsPosition) {
    const std::string arrays = std::string(100000, '[') + std::string(100000, ']');
    InputError e = ParseError(arrays);
    EXPECT_EQ(e.file(), "scene.json");
    EXPECT_EQ(e.message(),
              "arrays and objects nested deeper than 256 levels at line 1, column 257");
    std::string objects = "{\"media\":\n";
    for (int i = 0; i < 100000; ++i) objects += "{\"a\":";
    EXPECT_NE(
        ParseError(objects).message().find("nested deeper than 256 levels at line 2"),
        std::string::npos);
    // Brackets inside strings do not count.
    EXPECT_NO_THROW(ParseSceneString(
        "{\"materials\": {\"" + std::string(1000, '[') + "\": {\"type\": \"lambert\"}}}",
        "scene.json", "/scenes"));
}

// Class 9: nlohmann stops at a NUL byte, so whatever followed one was ignored.
TEST(SceneHostile, NulBytesAreRefused) {
    const std::string scene = "{\"film\": {\"width\": 8}}\n";
    InputError e = ParseError(scene + std::string(4, '\0'));
    EXPECT_EQ(e.message(), "NUL byte (the file is not JSON text) at line 2, column 1");
    EXPECT_NE(ParseError(std::string("{\"film\"\0: 1}", 12)).message().find("column 8"),
              std::string::npos);
}

// Class 7: ordered_json's linear key look-up made n materials cost n^2 (20,000 took
// 14 s). test/CMakeLists.txt runs this test again under a TIMEOUT that only a linear
// parser meets; the test itself asserts no time.
TEST(SceneParserScale, HundredThousandMaterialsParse) {
    const int n = 100000;
    std::string json = "{\"materials\": {";
    for (int i = 0; i < n; ++i)
        json += (i ? ", \"m" : "\"m") + std::to_string(i) +
                "\": {\"type\": \"lambert\", \"albedo\": 0.5}";
    json += "}, \"shapes\": [{\"type\": \"sphere\", \"material\": \"m99999\"}]}";
    SceneDesc scene = ParseSceneString(json, "scene.json", "/scenes");
    EXPECT_EQ(scene.materials.size(), size_t(n));
    // The first unknown key in file order is still the one reported.
    std::string typo = json;
    typo.replace(typo.find("\"albedo\": 0.5}, \"m7\""), 8, "\"albedx\"");
    EXPECT_EQ(ParseError(typo).field(), "/materials/m6/albedx");
}

// Class 6: a character device is read until memory runs out, a FIFO blocks forever.
TEST(SceneHostile, SpecialFilesAreRefused) {
    InputError zero = FileError("/dev/zero");
    EXPECT_EQ(zero.message(), "cannot open scene file: not a regular file");
    std::string fifo = test::TempDir("scene_hostile") + "/fifo.json";
    std::remove(fifo.c_str());
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(FileError(fifo).message(), "cannot open scene file: not a regular file");
    EXPECT_EQ(FileError(test::TempDir("scene_hostile")).message(),
              "cannot open scene file: it is a directory");
}

// Class 8: the view check had an absolute floor (1e-6 units), so a valid scene 1e-7
// units across was refused as "look_at equals eye".
TEST(SceneHostile, CameraToleranceIsRelative) {
    SceneDesc tiny = ParseSceneString(
        R"({"camera": {"eye": [0, 5e-8, 2e-7], "look_at": [0, 5e-8, 0]}})", "scene.json",
        "/scenes");
    EXPECT_FLOAT_EQ(tiny.camera.eye.z, 2e-7f);
    EXPECT_EQ(ParseError(R"({"camera": {"eye": [1e-7, 0, 0], "look_at": [1e-7, 0, 0]}})")
                  .field(),
              "/camera/look_at");
    EXPECT_EQ(
        ParseError(R"({"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 0]}})").field(),
        "/camera/look_at");
    // 1e7 units from the origin, 1e-3 apart: the same point in float.
    EXPECT_EQ(
        ParseError(R"({"camera": {"eye": [1e7, 0, 0], "look_at": [10000000.001, 0, 0]}})")
            .field(),
        "/camera/look_at");
}

// Class 8: internal checks reach users as "internal error: ..."; they name a source
// file, never a path of the build machine.
TEST(SceneHostile, InternalChecksNameNoSourcePath) {
    try {
        MLT_CHECK(1 + 1 == 3);
        ADD_FAILURE() << "no exception";
    } catch (const std::logic_error& e) {
        EXPECT_EQ(std::string(e.what()).find('/'), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("scene_hostile_test.cpp:"),
                  std::string::npos)
            << e.what();
    }
}

/// The InputError that applying `--set pointer=value` to a small scene throws.
InputError OverrideError(const std::string& pointer, const std::string& value) {
    const std::string scene =
        R"({"materials": {"m": {"type": "lambert"}}, "shapes": [)"
        R"({"type": "sphere", "material": "m"}, {"type": "sphere", "material": "m"}]})";
    return test::InputErrorOf([&] {
        ParseSceneString(scene, "scene.json", "/scenes", {{pointer, value}});
    });
}

// Class 10: an index past the end filled the gap with nulls, reported at the first
// null's index (/shapes/2) instead of the index given.
TEST(SceneHostile, SetPastTheEndNamesTheIndexGiven) {
    const std::string sphere = R"({"type": "sphere", "material": "m"})";
    InputError e = OverrideError("/shapes/5", sphere);
    EXPECT_EQ(e.field(), "--set");
    EXPECT_EQ(e.message(),
              "'/shapes/5': index 5 is past the end of /shapes, which has 2 elements "
              "(/shapes/2 or /shapes/- appends one)");
    EXPECT_EQ(OverrideError("/shapes/9/radius", "1").message(),
              "'/shapes/9/radius': index 9 is past the end of /shapes, which has 2 "
              "elements");
    EXPECT_EQ(OverrideError("/shapes/01/radius", "1").message(),
              "'/shapes/01/radius': '01' is not an index of the array /shapes");
    EXPECT_EQ(OverrideError("/film/width/3", "1").message(),
              "'/film/width/3': the scene has no 'film'");
    EXPECT_EQ(OverrideError("/shapes/0/radius/x", "1").message(),
              "'/shapes/0/radius/x': /shapes/0 has no 'radius'");
    EXPECT_EQ(OverrideError("/shapes/0/material/x", "1").message(),
              "'/shapes/0/material/x': /shapes/0/material is not an object or an array");
    EXPECT_EQ(
        OverrideError("/shapes/0/radius", "1e999").message(),
        "'/shapes/0/radius': the value is refused: number 1e999 is out of range (line "
        "1, column 1); numbers must be finite");
    EXPECT_NE(OverrideError("/shapes/0/radius", std::string(1000, '['))
                  .message()
                  .find("nested deeper than 256 levels"),
              std::string::npos);
    // Appending, at the size or with '-', and replacing stay possible.
    const std::string scene =
        R"({"materials": {"m": {"type": "lambert"}}, "shapes": [)" + sphere + "]}";
    for (const char* pointer : {"/shapes/1", "/shapes/-", "/shapes/0"}) {
        SceneDesc d =
            ParseSceneString(scene, "scene.json", "/scenes", {{pointer, sphere}});
        EXPECT_EQ(d.shapes.size(), std::string(pointer) == "/shapes/0" ? 1u : 2u)
            << pointer;
    }
}

// Class 8: a point light at 1e30 made Embree abort (SIGABRT, invalid ray) in bdpt and
// mlt; an eye at 1e30 was called "look_at equals eye" (its length overflowed float).
TEST(SceneHostile, VectorsBeyondTheWorldLimitAreRefused) {
    InputError light = ParseError(
        R"({"lights": [{"type": "point", "position": [0, -1e30, 0], "intensity": 1}]})");
    EXPECT_EQ(light.field(), "/lights/0/position/1");
    EXPECT_EQ(light.message(), "must be in [-1e+15, 1e+15], got -1e+30");
    EXPECT_EQ(ParseError(R"({"camera": {"eye": [1e30, 1, 4]}})").field(),
              "/camera/eye/0");
    EXPECT_EQ(
        ParseError(R"({"materials": {"m": {"type": "lambert"}}, "shapes": [)"
                   R"({"type": "box", "material": "m", "transform": {"scale": 1e16}}]})")
            .field(),
        "/shapes/0/transform/scale");
    EXPECT_NO_THROW(ParseSceneString(R"({"camera": {"eye": [1e15, 1, 4]}})", "scene.json",
                                     "/scenes"));
}

}  // namespace
}  // namespace mlt
