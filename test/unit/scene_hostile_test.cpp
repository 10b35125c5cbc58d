// Hostile scene input (issue 11): nesting, NUL bytes, huge objects, special files,
// extreme scales. Each test names the class of input it covers.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>

#include "mlt/core/error.h"
#include "mlt/scene/scene_parser.h"
#include "support/paths.h"

namespace mlt {
namespace {

/// The InputError that parsing `json` throws (a failure if none).
InputError ParseError(const std::string& json) {
    try {
        ParseSceneString(json, "scene.json", "/scenes");
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no error";
    return InputError("", "", "");
}

InputError FileError(const std::string& path) {
    try {
        ParseSceneFile(path);
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no error for " << path;
    return InputError("", "", "");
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
    EXPECT_NE(ParseError(objects).message().find("nested deeper than 256 levels at line 2"),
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
    EXPECT_EQ(ParseError(R"({"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 0]}})").field(),
              "/camera/look_at");
    // 1e7 units from the origin, 1e-3 apart: the same point in float.
    EXPECT_EQ(ParseError(R"({"camera": {"eye": [1e7, 0, 0], "look_at": [10000000.001, 0, 0]}})")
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
        EXPECT_NE(std::string(e.what()).find("scene_hostile_test.cpp:"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace mlt
