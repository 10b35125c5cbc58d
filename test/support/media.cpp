#include "support/media.h"

#include <gtest/gtest.h>

#include <atomic>

#include "mlt/media/vdb_generate.h"
#include "support/input_error.h"
#include "support/paths.h"

namespace mlt::test {

MarchSettings March(MarchMethod method, float stepVoxels) {
    MarchSettings m;
    m.method = method;
    m.stepVoxels = stepVoxels;
    return m;
}

MediaSet HomogeneousSet(const RGB& sigma_a, const RGB& sigma_s,
                        const MarchSettings& march, std::optional<AABB> box) {
    auto medium = std::make_shared<HomogeneousMedium>(
        sigma_a, sigma_s, RGB(0), std::make_shared<IsotropicPhase>(), box, Transform());
    return MediaSet({medium}, march);
}

MediumPtr VdbCube(int n, const std::function<float(int, int, int)>& value,
                  float densityScale, float albedo) {
    static std::atomic<int> counter{0};
    std::string dir = TempDir("vdb-cube-" + std::to_string(counter++));
    std::string path = dir + "/cube.vdb";
    // Voxel (i, j, k) has its centre at index (i, j, k); world = (index + 0.5) / n.
    Transform indexToWorld =
        Transform::Scale(Vec3(1.0f / n)) * Transform::Translate(Vec3(0.5f));
    WriteVdbFromFunction(path, "density", {n, n, n}, indexToWorld, value);
    VdbMediumParams p;
    p.file = path;
    p.densityScale = densityScale;
    p.sigmaSMul = RGB(albedo);
    p.sigmaAMul = RGB(1 - albedo);
    p.phase = std::make_shared<IsotropicPhase>();
    p.sceneFile = "test";
    p.jsonPath = "/media/0";
    return VdbMedium::Load(p);
}

VdbMediumParams VdbParams(const std::string& file) {
    VdbMediumParams p;
    p.file = file;
    p.phase = std::make_shared<IsotropicPhase>();
    p.sceneFile = "scene.json";
    p.jsonPath = "/media/0";
    return p;
}

InputError VdbLoadError(const VdbMediumParams& p) {
    return InputErrorOf([&] { VdbMedium::Load(p); });
}

void ExpectVdbLoadError(const VdbMediumParams& p, const std::string& field,
                        const std::string& text) {
    const InputError e = VdbLoadError(p);
    EXPECT_EQ(e.file(), "scene.json");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.message().find(text), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
}

MediaSet SetOf(MediumPtr medium, const MarchSettings& march) {
    return MediaSet({std::move(medium)}, march);
}

}  // namespace mlt::test
