// VdbMedium throughput: random and coherent trilinear look-ups (with and without a
// Cd colour grid), the cost of an empty macro cell in the DDA, and look-ups on the
// shipped vdb_assets/smoke.vdb (sparse, half floats). Prints figures; asserts nothing.
// Measured earlier for comparison: bare OpenVDB trilinear ~2.3 M random look-ups/s on a
// 256^3 grid, ~10.5 M on 128^3; a bare march ~8.6 M steps/s.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "mlt/core/rng.h"
#include "mlt/media/media.h"
#include "mlt/media/vdb_generate.h"

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

std::unique_ptr<mlt::VdbMedium> Load(const std::string& file) {
    mlt::VdbMediumParams p;
    p.file = file;
    p.phase = std::make_shared<mlt::IsotropicPhase>();
    p.sceneFile = "bench";
    p.jsonPath = "/media/0";
    return mlt::VdbMedium::Load(p);
}

void Lookups(const mlt::VdbMedium& m, const char* what) {
    mlt::Rng rng(5);
    mlt::AABB b = m.Bounds();
    std::vector<mlt::Vec3> points(1 << 21);
    for (mlt::Vec3& x : points)
        x = b.lo + b.Extent() * mlt::Vec3(rng.Uniform(), rng.Uniform(), rng.Uniform());
    float sum = 0;
    auto t0 = Clock::now();
    for (const mlt::Vec3& x : points) sum += m.At(x).sigma_s.r;
    double random = points.size() / Since(t0);
    // Coherent: half-voxel steps along a line through the middle.
    mlt::Vec3 c = b.Center(), dz(0, 0, b.Extent().z);
    const int steps = 1 << 21, perLine = 512;
    t0 = Clock::now();
    for (int i = 0; i < steps; ++i)
        sum += m.At(c - dz * 0.5f + dz * (float(i % perLine) / perLine)).sigma_s.r;
    double coherent = steps / Since(t0);
    std::printf(
        "%-28s %8.2f M random look-ups/s  %8.2f M coherent look-ups/s  (checksum %g)\n",
        what, random * 1e-6, coherent * 1e-6, sum);
}

void EmptyDda(const std::string& dir) {
    std::string path = dir + "/empty.vdb";
    mlt::WriteVdbFromFunction(
        path, "density", {256, 256, 256}, mlt::Transform(), [](int i, int j, int k) {
            return i + j + k == 0 || i + j + k == 3 * 255 ? 1.0f : 0.0f;
        });
    auto m = Load(path);
    std::vector<mlt::MediumSpan> spans;
    auto nsPerRay = [&](float zEnd) {
        const int rays = 400000;
        auto t0 = Clock::now();
        for (int i = 0; i < rays; ++i) {
            spans.clear();
            m->AppendSpans(
                mlt::Ray(mlt::Vec3(128, 100 + 0.001f * (i % 7), -10), mlt::Vec3(0, 0, 1)),
                0, zEnd + 10, &spans);
        }
        return 1e9 * Since(t0) / rays;
    };
    double a = nsPerRay(40), b = nsPerRay(300);
    std::printf(
        "empty ray through the DDA: %.0f ns for 6 macro cells, %.0f ns for 33: "
        "%.1f ns per empty cell\n",
        a, b, (b - a) / 27);
}

}  // namespace

int main() {
    std::string dir = (std::filesystem::temp_directory_path() / "mlt-vdb-bench").string();
    std::filesystem::create_directories(dir);
    std::string path = dir + "/wave.vdb";
    mlt::WriteVdbFromFunction(
        path, "density", {128, 128, 128}, mlt::Transform::Scale(mlt::Vec3(1.0f / 128)),
        [](int i, int j, int k) {
            return float(1 + std::sin(0.1 * i) * std::cos(0.13 * j) * std::sin(0.07 * k));
        });
    Lookups(*Load(path), "dense 128^3 grid");
    // The same density with a Cd grid of another transform: the cost of the colour.
    std::string colored = dir + "/wave_cd.vdb";
    mlt::VdbGridSpec density{
        "density", [](int i, int j, int k) {
            return float(1 + std::sin(0.1 * i) * std::cos(0.13 * j) * std::sin(0.07 * k));
        }};
    mlt::VdbGridSpec cd{"Cd", nullptr};
    cd.vec3Value = [](int i, int j, int) {
        return std::array<float, 3>{float(i) / 96, float(j) / 96, 0.5f};
    };
    cd.dims = std::array<int, 3>{96, 96, 96};
    cd.indexToWorld = mlt::Transform::Scale(mlt::Vec3(1.0f / 96));
    cd.half = true;
    mlt::WriteVdbFromFunctions(colored, {128, 128, 128},
                               mlt::Transform::Scale(mlt::Vec3(1.0f / 128)),
                               {density, cd});
    Lookups(*Load(colored), "dense 128^3 grid + Cd 96^3");
    Lookups(*Load(std::string(MLT_SOURCE_DIR) + "/vdb_assets/smoke.vdb"),
            "vdb_assets/smoke.vdb (sparse, half floats)");
    EmptyDda(dir);
    return 0;
}
