#include "mlt/scene/scene_parser.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/integrators/memory_estimate.h"
#include "support/paths.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;

/// One line of test/data/bad/expected.txt: file, field, message substring, stage.
struct BadCase {
    std::string file, field, message, stage;
};

std::vector<BadCase> ReadManifest() {
    std::ifstream in(test::SourcePath("test/data/bad/expected.txt"));
    std::vector<BadCase> cases;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::vector<std::string> cols;
        std::stringstream ss(line);
        for (std::string col; std::getline(ss, col, '\t');) cols.push_back(col);
        EXPECT_GE(cols.size(), 3u) << "bad manifest line: " << line;
        if (cols.size() < 3) continue;
        cases.push_back({cols[0], cols[1], cols[2], cols.size() > 3 ? cols[3] : ""});
    }
    return cases;
}

/// Parses `json` and expects an InputError at `field` whose message contains `message`.
void ExpectInputError(const std::string& json, const std::string& field,
                      const std::string& message) {
    try {
        ParseSceneString(json, "scene.json", "/scenes");
        ADD_FAILURE() << "no error for " << json;
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "scene.json");
        EXPECT_EQ(e.field(), field) << e.what();
        EXPECT_NE(e.message().find(message), std::string::npos)
            << "message: " << e.message() << "\nexpected to contain: " << message;
    }
}

/// A scene with one material `m` (the given JSON) and one sphere using it.
std::string WithMaterial(const std::string& material) {
    return R"({"materials": {"m": )" + material +
           R"(}, "shapes": [{"type": "sphere", "material": "m"}]})";
}

/// A scene with one lambert material and one shape (the given JSON, material "m").
std::string WithShape(const std::string& shape) {
    return R"({"materials": {"m": {"type": "lambert"}}, "shapes": [)" + shape + "]}";
}

// ------------------------------------------------------------------ broken scene files

TEST(SceneParserCorpus, EveryBadFileFailsWithTheExpectedFieldAndMessage) {
    std::vector<BadCase> cases = ReadManifest();
    ASSERT_GE(cases.size(), 18u);
    for (const BadCase& c : cases) {
        if (c.stage == "build") continue;  // found by the mesh loader, not the parser
        std::string path = test::SourcePath("test/data/bad/" + c.file);
        SCOPED_TRACE(c.file);
        try {
            ParseSceneFile(path);
            ADD_FAILURE() << c.file << " parsed without an error";
        } catch (const InputError& e) {
            EXPECT_EQ(e.file(), path);
            EXPECT_EQ(e.field(), c.field) << e.what();
            EXPECT_NE(e.message().find(c.message), std::string::npos)
                << "message: " << e.message() << "\nexpected to contain: " << c.message;
        }
    }
}

TEST(SceneParserCorpus, EveryBadFileIsInTheManifest) {
    std::set<std::string> listed;
    for (const BadCase& c : ReadManifest()) listed.insert(c.file);
    for (const auto& entry : fs::directory_iterator(test::SourcePath("test/data/bad"))) {
        if (entry.path().extension() != ".json") continue;
        EXPECT_TRUE(listed.count(entry.path().filename().string()))
            << entry.path() << " has no line in expected.txt";
    }
}

TEST(SceneParserCorpus, BuildStageFilesParse) {
    for (const BadCase& c : ReadManifest()) {
        if (c.stage != "build") continue;
        SceneDesc scene = ParseSceneFile(test::SourcePath("test/data/bad/" + c.file));
        EXPECT_FALSE(scene.shapes.empty()) << c.file;
    }
}

TEST(SceneParser, MissingFileNamesTheReason) {
    try {
        ParseSceneFile("/no/such/folder/scene.json");
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "/no/such/folder/scene.json");
        EXPECT_EQ(e.field(), "");
        EXPECT_EQ(e.message(), "cannot open scene file: No such file or directory");
    }
}

TEST(SceneParser, SyntaxErrorsGiveLineAndColumn) {
    ExpectInputError("{\n  \"a\": 1,\n  \"b\" 2\n}", "",
                     "JSON syntax error at line 3, column 7");
    ExpectInputError("{\"film\": [1, 2,]}", "", "JSON syntax error at line 1, column 16");
    ExpectInputError("{\"film\":\n", "", "JSON syntax error at line 2, column 1");
    ExpectInputError("{\n\"film\": {\"width\": 1e999}}", "/film/width",
                     "number 1e999 is out of range (line 2, column 19)");
    // Columns count characters, not bytes.
    ExpectInputError("{\"materials\": {\"é\": {} ]}", "", "line 1, column 24");
}

TEST(SceneParser, DuplicateKeysAreErrors) {
    ExpectInputError(R"({"shapes": [{}, {"type": "box", "type": "quad"}]})",
                     "/shapes/1/type", "key 'type' is given twice");
}

TEST(SceneParser, UnknownKeysAreFoundAtEveryLevelWithASuggestion) {
    struct Case {
        std::string json, field, suggestion;
    };
    const std::string sphere = R"({"type": "sphere", "material": "m"})";
    const std::vector<Case> cases = {
        {R"({"camra": {}})", "/camra", "camera"},
        {R"({"camera": {"fvo": 30}})", "/camera/fvo", "fov"},
        {R"({"film": {"widht": 30}})", "/film/widht", "width"},
        {R"({"render": {"sed": 3}})", "/render/sed", "seed"},
        {R"({"render": {"marcher": {"metod": "delta"}}})", "/render/marcher/metod",
         "method"},
        {WithMaterial(R"({"type": "lambert", "albdo": 0.5})"), "/materials/m/albdo",
         "albedo"},
        {WithMaterial(R"({"type": "ward", "diffuze": 0.5})"), "/materials/m/diffuze",
         "diffuse"},
        {WithMaterial(R"({"type": "mirror", "reflectence": 1})"),
         "/materials/m/reflectence", "reflectance"},
        {WithMaterial(R"({"type": "dielectric", "iro": 1.3})"), "/materials/m/iro",
         "ior"},
        {WithShape(R"({"type": "obj", "file": "a.obj", "material": "m", "emision": 1})"),
         "/shapes/0/emision", "emission"},
        {WithShape(R"({"type": "box", "flip_normal": true, "material": "m"})"),
         "/shapes/0/flip_normal", "flip_normals"},
        {WithShape(R"({"type": "quad", "sise": 1, "material": "m"})"), "/shapes/0/sise",
         "size"},
        {WithShape(R"({"type": "box", "mx": [1, 1, 1], "material": "m"})"),
         "/shapes/0/mx", "max"},
        {WithShape(R"({"type": "sphere", "raduis": 1, "material": "m"})"),
         "/shapes/0/raduis", "radius"},
        {WithShape(R"({"type": "sphere", "material": "m", "transform": {"scal": 2}})"),
         "/shapes/0/transform/scal", "scale"},
        {R"({"lights": [{"type": "point", "positon": [0, 0, 0]}]})", "/lights/0/positon",
         "position"},
        {R"({"lights": [{"type": "spot", "cone_angel": 10}]})", "/lights/0/cone_angel",
         "cone_angle"},
        {R"({"lights": [{"type": "sun", "irradience": 1}]})", "/lights/0/irradience",
         "irradiance"},
        {R"({"lights": [{"type": "environment", "radiace": 1}]})", "/lights/0/radiace",
         "radiance"},
        // A typo of a required key is reported as the typo, not as a missing key.
        {WithShape(R"({"type": "sphere", "materal": "m"})"), "/shapes/0/materal",
         "material"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.json);
        std::string key = c.field.substr(c.field.rfind('/') + 1);
        ExpectInputError(
            c.json, c.field,
            "unknown key '" + key + "'; did you mean '" + c.suggestion + "'?");
    }
}

TEST(SceneParser, UnknownKeyFarFromAnyKnownOneListsTheKnownKeys) {
    ExpectInputError(
        R"({"film": {"zzzzzzzz": 1}})", "/film/zzzzzzzz",
        "unknown key 'zzzzzzzz'; known keys here: 'width', 'height', 'exposure'");
}

TEST(SceneParser, ErrorsNameEscapedPointersAndListKnownNames) {
    ExpectInputError(R"({"materials": {"a/b~c": {"type": "lambert", "albedo": -1}}})",
                     "/materials/a~1b~0c/albedo", "must be in [0, 1], got -1");
    ExpectInputError(WithShape(R"({"type": "sphere", "material": "zzz"})"),
                     "/shapes/0/material", "unknown material 'zzz' (known: m)");
    ExpectInputError(WithMaterial(R"({"type": "lamber"})"), "/materials/m/type",
                     "unknown material type 'lamber'; did you mean 'lambert'? (known: "
                     "lambert, ward, mirror, dielectric)");
    ExpectInputError(R"({"render": {"spp": 2.5}})", "/render/spp",
                     "expected an integer, got the number 2.5");
    ExpectInputError(R"({"render": {"seed": -1}})", "/render/seed", "must be >= 0");
    ExpectInputError(R"({"camera": {"eye": [0, 1]}})", "/camera/eye",
                     "expected an array of 3 numbers, got an array of 2 values");
    ExpectInputError(WithShape(R"({"type": "quad", "material": "m", "two_sided": 1})"),
                     "/shapes/0/two_sided", "expected true or false, got the number 1");
    ExpectInputError(R"([])", "", "expected an object, got an array of 0 values");
    ExpectInputError(
        WithShape(R"({"type": "quad", "material": "m", "flip_normals": true})"),
        "/shapes/0/flip_normals", "unknown key 'flip_normals'");
    ExpectInputError(R"({"lights": [{"type": "area"}]})", "/lights/0/type",
                     "there is no 'area' light type: give a shape an 'emission' instead");
}

// ------------------------------------------------------------------ valid scenes

TEST(SceneParser, SharedExampleParsesWithTheRightValues) {
    std::string path = test::SourcePath("test/data/good/shared_example.json");
    SceneDesc s = ParseSceneFile(path);
    EXPECT_EQ(s.file, path);
    EXPECT_EQ(s.camera.eye, Vec3(0, 1, 4));
    EXPECT_EQ(s.camera.lookAt, Vec3(0, 1, 0));
    EXPECT_EQ(s.camera.up, Vec3(0, 1, 0));
    EXPECT_EQ(s.camera.fovDegrees, 40);
    EXPECT_EQ(s.film.width, 352);
    EXPECT_EQ(s.film.height, 288);
    EXPECT_EQ(s.render.integrator, "mlt");
    EXPECT_EQ(s.render.seed, 1u);
    EXPECT_EQ(s.render.spp, 16);
    EXPECT_EQ(s.render.mutationsPerPixel, 500);
    EXPECT_EQ(s.render.maxDepth, 64);
    EXPECT_EQ(s.render.marcher.method, "random_offset");
    EXPECT_EQ(s.render.marcher.step, 0.5f);

    ASSERT_EQ(s.materials.size(), 4u);
    EXPECT_EQ(s.materials.at("wall").albedo, RGB(0.7f));
    const MaterialDesc& floor = s.materials.at("floor");
    EXPECT_EQ(floor.type, "ward");
    EXPECT_EQ(floor.diffuse, RGB(0.3f));
    EXPECT_EQ(floor.specular, RGB(0.2f));
    EXPECT_EQ(floor.roughness, 0.1f);
    EXPECT_EQ(floor.loc.path, "/materials/floor");
    EXPECT_EQ(s.materials.at("glass").ior, 1.5f);
    EXPECT_EQ(s.materials.at("chrome").reflectance, RGB(0.9f));

    ASSERT_EQ(s.shapes.size(), 4u);
    EXPECT_EQ(s.shapes[0].file, (fs::path(path).parent_path() / "room.obj").string());
    EXPECT_EQ(s.shapes[0].fileLoc.path, "/shapes/0/file");
    EXPECT_EQ(s.shapes[1].type, "quad");
    EXPECT_EQ(s.shapes[1].emission, RGB(20));
    EXPECT_EQ(s.shapes[1].normal, Vec3(0, -1, 0));
    EXPECT_EQ(s.shapes[1].size.x, 0.5f);
    EXPECT_EQ(s.shapes[2].radius, 0.4f);
    EXPECT_EQ(s.shapes[2].material, "glass");
    EXPECT_EQ(s.shapes[2].materialLoc.path, "/shapes/2/material");
    EXPECT_TRUE(s.shapes[3].flipNormals);
    EXPECT_EQ(s.shapes[3].min, Vec3(-1, 0, -1));

    ASSERT_EQ(s.lights.size(), 4u);
    EXPECT_EQ(s.lights[0].intensity, RGB(5));
    EXPECT_EQ(s.lights[1].coneAngle, 30);
    EXPECT_EQ(s.lights[1].falloffAngle, 25);
    EXPECT_NEAR(Length(s.lights[2].direction), 1, 1e-6);
    EXPECT_NEAR(s.lights[2].direction.y / s.lights[2].direction.x, -1 / 0.3, 1e-5);
    EXPECT_EQ(s.lights[2].irradiance, RGB(3));
    EXPECT_EQ(s.lights[3].radiance, RGB(0.1f));
}

TEST(SceneParser, DocumentedCompleteExampleParses) {
    std::ifstream in(test::SourcePath("docs/scene-format.md"));
    std::stringstream doc;
    doc << in.rdbuf();
    std::string text = doc.str();
    size_t heading = text.find("## Complete example");
    ASSERT_NE(heading, std::string::npos);
    size_t begin = text.find("```json\n", heading);
    ASSERT_NE(begin, std::string::npos);
    begin += 8;
    std::string json = text.substr(begin, text.find("```", begin) - begin);
    SceneDesc s = ParseSceneString(json, "docs/scene-format.md", "/scenes");
    EXPECT_EQ(s.materials.size(), 5u);
    EXPECT_EQ(s.shapes.size(), 6u);
    EXPECT_EQ(s.lights.size(), 4u);
    EXPECT_EQ(s.shapes[0].file, "/scenes/room.obj");
    EXPECT_EQ(s.materials.at("red").albedo, RGB(0.63f, 0.065f, 0.05f));
    EXPECT_EQ(s.shapes[2].axisU, Vec3(0, 0, 1));
    EXPECT_EQ(s.lights[2].angularRadius, 0.27f);
}

TEST(SceneParser, DefaultsApply) {
    SceneDesc s = ParseSceneString("{}", "empty.json", "");
    SceneDesc d;
    EXPECT_EQ(s.camera.eye, d.camera.eye);
    EXPECT_EQ(s.camera.fovDegrees, d.camera.fovDegrees);
    EXPECT_EQ(s.film.width, 352);
    EXPECT_EQ(s.film.height, 288);
    EXPECT_EQ(s.render.integrator, "pt");
    EXPECT_EQ(s.render.spp, 16);
    EXPECT_EQ(s.render.chains, d.render.chains);
    EXPECT_EQ(s.render.loc.path, "/render");
    EXPECT_TRUE(s.shapes.empty());

    s = ParseSceneString(WithShape(R"({"type": "sphere", "material": "m"})"), "x.json",
                         "");
    EXPECT_EQ(s.materials.at("m").albedo, RGB(0.8f));
    EXPECT_EQ(s.shapes[0].radius, 1);
    EXPECT_EQ(s.shapes[0].emission, RGB(0));
    EXPECT_FALSE(s.shapes[0].twoSided);
    EXPECT_TRUE(s.shapes[0].transform.IsIdentity());

    s = ParseSceneString(R"({"lights": [{"type": "spot", "cone_angle": 10}]})", "x.json",
                         "");
    EXPECT_EQ(s.lights[0].falloffAngle, 10);  // the default 25 clipped to the cone
}

TEST(SceneParser, SamplerIsSobolUnlessNamed) {
    EXPECT_EQ(ParseSceneString("{}", "x.json", "").render.sampler, "sobol");
    for (const char* name : {"independent", "sobol"})
        EXPECT_EQ(
            ParseSceneString(std::string(R"({"render": {"sampler": ")") + name + "\"}}",
                             "x.json", "")
                .render.sampler,
            name);
    ExpectInputError(R"({"render": {"sampler": "halton"}})", "/render/sampler",
                     "unknown sampler 'halton' (known: independent, sobol)");
    ExpectInputError(R"({"render": {"sampler": 1}})", "/render/sampler",
                     "expected a string");
}

TEST(SceneParser, ColoursAreTriplesOrOneGreyNumber) {
    SceneDesc s = ParseSceneString(
        WithMaterial(R"({"type": "ward", "diffuse": 0.25, "specular": [0.1, 0.2, 0.3]})"),
        "x.json", "");
    EXPECT_EQ(s.materials.at("m").diffuse, RGB(0.25f, 0.25f, 0.25f));
    EXPECT_EQ(s.materials.at("m").specular, RGB(0.1f, 0.2f, 0.3f));
}

TEST(SceneParser, RenderBlockIsReadInFull) {
    SceneDesc s = ParseSceneString(R"({"render": {"integrator": "bdpt",
        "seed": 18446744073709551615, "spp": 64.0, "mutations_per_pixel": 0.5,
        "max_depth": 0, "time_limit": 2.5, "threads": 3, "bootstrap_samples": 5000,
        "chains": 8, "marcher": {"method": "stratified", "step": 0.25}},
        "film": {"width": 10, "height": 20, "exposure": -1.5}})",
                                   "x.json", "");
    EXPECT_EQ(s.render.integrator, "bdpt");
    EXPECT_EQ(s.render.seed, 18446744073709551615ull);
    EXPECT_EQ(s.render.spp, 64);
    EXPECT_EQ(s.render.mutationsPerPixel, 0.5);
    EXPECT_EQ(s.render.maxDepth, 0);
    EXPECT_EQ(s.render.timeLimit, 2.5);
    EXPECT_EQ(s.render.threads, 3);
    EXPECT_EQ(s.render.bootstrapSamples, 5000);
    EXPECT_EQ(s.render.chains, 8);
    EXPECT_EQ(s.render.marcher.method, "stratified");
    EXPECT_EQ(s.render.marcher.step, 0.25f);
    EXPECT_EQ(s.render.marcher.loc.path, "/render/marcher");
    EXPECT_EQ(s.film.exposure, -1.5f);
}

TEST(SceneParser, RelativeObjPathsResolveAgainstTheSceneFolder) {
    std::string path = test::SourcePath("test/data/good/obj_relative.json");
    SceneDesc s = ParseSceneFile(path);
    fs::path expected =
        (fs::path(path).parent_path() / "meshes/triangle.obj").lexically_normal();
    EXPECT_EQ(s.shapes[0].file, expected.string());
    EXPECT_TRUE(fs::exists(s.shapes[0].file));

    auto resolve = [](const std::string& file, const std::string& dir) {
        std::string shape =
            R"({"type": "obj", "material": "m", "file": ")" + file + "\"}";
        return ParseSceneString(WithShape(shape), "x.json", dir).shapes[0].file;
    };
    EXPECT_EQ(resolve("../meshes/a.obj", "/data/scenes"), "/data/meshes/a.obj");
    EXPECT_EQ(resolve("/abs/a.obj", "/data/scenes"), "/abs/a.obj");
    EXPECT_EQ(resolve("a.obj", ""), "a.obj");
}

TEST(SceneParser, TransformScalesThenRotatesXYZThenTranslates) {
    SceneDesc s = ParseSceneString(WithShape(R"({"type": "sphere", "material": "m",
        "transform": {"scale": [2, 3, 4], "rotate": [90, 0, 90],
                      "translate": [10, 20, 30]}})"),
                                   "x.json", "");
    // (1, 1, 0) -> scale (2, 3, 0) -> rotX 90 (2, 0, 3) -> rotZ 90 (0, 2, 3) -> +t.
    Vec3 p = s.shapes[0].transform.ApplyPoint(Vec3(1, 1, 0));
    EXPECT_NEAR(p.x, 10, 1e-5);
    EXPECT_NEAR(p.y, 22, 1e-5);
    EXPECT_NEAR(p.z, 33, 1e-5);

    s = ParseSceneString(WithShape(R"({"type": "sphere", "material": "m", "transform":
        {"matrix": [1, 0, 0, 5,  0, 2, 0, 6,  0, 0, 1, 7,  0, 0, 0, 1]}})"),
                         "x.json", "");
    EXPECT_EQ(s.shapes[0].transform.ApplyPoint(Vec3(1, 1, 1)), Vec3(6, 8, 8));

    s = ParseSceneString(WithShape(R"({"type": "sphere", "material": "m",
        "transform": {"scale": 3}})"),
                         "x.json", "");
    EXPECT_EQ(s.shapes[0].transform.ApplyPoint(Vec3(1, 2, 3)), Vec3(3, 6, 9));
}

TEST(SceneParser, QuadAxesFollowTheNormalOrAnExplicitU) {
    auto axes = [](const std::string& extra) {
        SceneDesc s = ParseSceneString(
            WithShape(R"({"type": "quad", "material": "m", )" + extra + "}"), "x.json",
            "");
        return std::make_pair(s.shapes[0].axisU, s.shapes[0].axisV);
    };
    EXPECT_EQ(axes(R"("normal": [0, -1, 0])"),
              std::make_pair(Vec3(1, 0, 0), Vec3(0, 0, 1)));
    EXPECT_EQ(axes(R"("normal": [0, 0, 2])"),
              std::make_pair(Vec3(1, 0, 0), Vec3(0, 1, 0)));
    EXPECT_EQ(axes(R"("normal": [-3, 0, 0])"),
              std::make_pair(Vec3(0, 1, 0), Vec3(0, 0, 1)));
    auto [u, v] = axes(R"("normal": [0, 1, 0], "u": [1, 1, 0])");  // u made orthogonal
    EXPECT_NEAR(Distance(u, Vec3(1, 0, 0)), 0, 1e-6);
    EXPECT_NEAR(Distance(v, Cross(Vec3(0, 1, 0), u)), 0, 1e-6);
    auto [tu, tv] = axes(R"("normal": [0.2, 1, 0])");  // tilted: projected into the plane
    Vec3 n = Normalize(Vec3(0.2f, 1, 0));
    EXPECT_NEAR(Dot(tu, n), 0, 1e-6);
    EXPECT_NEAR(Dot(tv, n), 0, 1e-6);
    EXPECT_NEAR(tv.z, 1, 1e-6);
}

TEST(SceneParser, MinimalTestSceneIsValid) {
    SceneDesc s = ParseSceneFile(test::SourcePath("test/data/good/minimal.json"));
    EXPECT_EQ(s.film.width, 32);
    EXPECT_EQ(s.film.height, 24);
    ASSERT_EQ(s.shapes.size(), 2u);
    EXPECT_TRUE(s.shapes[0].flipNormals);
    EXPECT_FALSE(s.shapes[1].emission.IsBlack());
}

}  // namespace
}  // namespace mlt

namespace mlt {
namespace {

// The estimate counts 92 bytes a film pixel (film sums, image, writer copies), 180 for
// pt's groups beyond the film they replace (365 for mlt's), and for mlt the direct and
// emission images, 12 bytes a bootstrap sample and the splat window.
TEST(MemoryEstimate, CountsFilmPoolAndBuffers) {
    SceneDesc d;
    d.film.width = 1000;
    d.film.height = 500;
    const uint64_t base = 64ull << 20;
    EXPECT_EQ(EstimateRenderMemory(d).bytes, 500000ull * (92 + 180) + base);
    d.render.integrator = "mlt";
    d.render.loc.path = "/render";
    d.render.bootstrapSamples = 1000000;
    d.render.threads = 2;
    MemoryEstimate e = EstimateRenderMemory(d);
    EXPECT_EQ(e.bytes, 500000ull * (92 + 365 + 68) + 12000000ull + 16 * 65536ull + base);
    d.render.bootstrapSamples = 2000000000;
    EXPECT_EQ(EstimateRenderMemory(d).largestField, "/render/bootstrap_samples");
    d.render.maxMemoryMB = 100;
    EXPECT_THROW(CheckRenderMemory(d), InputError);
}

// The shapes' hash (Scene::Build shares a ray caster between equal ones): the same
// for other media or settings, another for other shapes or a rewritten mesh file.
TEST(SceneParser, SurfaceHashFollowsTheShapesAndTheirFiles) {
    const std::string dir = test::TempDir("surface-hash");
    std::ofstream(dir + "/m.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    const std::string shapes =
        R"("materials": {"m": {"type": "lambert"}},
           "shapes": [{"type": "obj", "file": "m.obj", "material": "m"}])";
    auto parse = [&](const std::string& more) {
        return ParseSceneString("{" + shapes + more + "}", "s.json", dir).surfaceHash;
    };
    const std::string base = parse("");
    EXPECT_EQ(base.size(), 16u);
    EXPECT_EQ(parse(R"(, "render": {"spp": 3}, "media": [{"type": "homogeneous"}])"),
              base);
    EXPECT_NE(ParseSceneString(WithShape(R"({"type": "sphere", "material": "m"})"),
                               "s.json", dir)
                  .surfaceHash,
              base);
    std::ofstream(dir + "/m.obj") << "v 0 0 0\nv 2 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n";
    EXPECT_NE(parse(""), base);
}

// ------------------------------------------------------------------ vdb grids by role

/// A scene with one vdb medium of the given keys (after "file").
std::string WithVdb(const std::string& keys) {
    return R"({"media": [{"type": "vdb", "file": "f.vdb")" + keys + "}]}";
}

TEST(SceneParserVdbGrids, RolesTheirKeysAndDefaults) {
    SceneDesc d = ParseSceneString(WithVdb(""), "scene.json", "/scenes");
    const VdbMediumDesc* v = d.media.at(0).Vdb();
    ASSERT_NE(v, nullptr);
    EXPECT_FALSE(v->density.name);  // found by name when loading
    EXPECT_FALSE(v->temperature.name);
    EXPECT_FALSE(v->flame.name);
    EXPECT_EQ(v->temperatureScale, 1);
    EXPECT_EQ(v->temperatureOffset, 0);
    EXPECT_EQ(v->blackbodyIntensity, 1);
    d = ParseSceneString(
        WithVdb(R"(, "grids": {"density": "rho", "temperature": "T", "flame": ""},
                   "temperature_scale": 1500, "temperature_offset": 300,
                   "blackbody_intensity": 0.5)"),
        "scene.json", "/scenes");
    v = d.media.at(0).Vdb();
    EXPECT_EQ(*v->density.name, "rho");
    EXPECT_EQ(v->density.key, "/grids/density");
    EXPECT_EQ(*v->temperature.name, "T");
    EXPECT_EQ(v->temperature.key, "/grids/temperature");
    EXPECT_EQ(*v->flame.name, "");
    EXPECT_EQ(v->temperatureScale, 1500);
    EXPECT_EQ(v->temperatureOffset, 300);
    EXPECT_EQ(v->blackbodyIntensity, 0.5f);
    d = ParseSceneString(WithVdb(R"(, "grid": "rho", "emission_grid": "fire")"),
                         "scene.json", "/scenes");
    v = d.media.at(0).Vdb();
    EXPECT_EQ(*v->density.name, "rho");
    EXPECT_EQ(v->density.key, "/grid");
    EXPECT_EQ(*v->flame.name, "fire");
    EXPECT_EQ(v->flame.key, "/emission_grid");
}

TEST(SceneParserVdbGrids, ColorRole) {
    SceneDesc d = ParseSceneString(WithVdb(""), "scene.json", "/scenes");
    EXPECT_FALSE(d.media.at(0).Vdb()->color.name);  // found by name when loading
    d = ParseSceneString(WithVdb(R"(, "grids": {"color": "Cd"})"), "scene.json", "/s");
    const VdbMediumDesc* v = d.media.at(0).Vdb();
    EXPECT_EQ(*v->color.name, "Cd");
    EXPECT_EQ(v->color.key, "/grids/color");
    d = ParseSceneString(WithVdb(R"(, "grids": {"color": ""})"), "scene.json", "/s");
    EXPECT_EQ(*d.media.at(0).Vdb()->color.name, "");  // none
    ExpectInputError(WithVdb(R"(, "grids": {"colour": "Cd"})"), "/media/0/grids/colour",
                     "did you mean 'color'?");
    ExpectInputError(WithVdb(R"(, "grids": {"velocity": "vel"})"),
                     "/media/0/grids/velocity", "unknown key 'velocity'");
}

TEST(SceneParserVdbGrids, BadRoleKeys) {
    ExpectInputError(WithVdb(R"(, "grid": "a", "grids": {"density": "b"})"),
                     "/media/0/grids/density", "give either 'grid' or 'grids/density'");
    ExpectInputError(WithVdb(R"(, "emission_grid": "a", "grids": {"flame": "b"})"),
                     "/media/0/grids/flame",
                     "give either 'emission_grid' or 'grids/flame'");
    ExpectInputError(WithVdb(R"(, "grids": {"temprature": "T"})"),
                     "/media/0/grids/temprature", "did you mean 'temperature'?");
    ExpectInputError(WithVdb(R"(, "grids": {"density": ""})"), "/media/0/grids/density",
                     "must name the density grid");
    ExpectInputError(WithVdb(R"(, "grids": {"flame": 3})"), "/media/0/grids/flame",
                     "expected a string");
    ExpectInputError(WithVdb(R"(, "temperature_scale": -1)"),
                     "/media/0/temperature_scale", "must be >= 0");
    ExpectInputError(WithVdb(R"(, "blackbody_intensity": -1)"),
                     "/media/0/blackbody_intensity", "must be");
}

}  // namespace
}  // namespace mlt
