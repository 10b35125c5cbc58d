// Loading a vdb medium from a file of 20 grids of which the scene uses 2 (density and
// Cd), against a file of only those 2, and against reading every grid (what
// mlt-vdbinfo does): load time and peak resident memory. Each load runs in a child
// process (this program again, with --load), so that each peak (VmHWM) is its own.
// Prints figures; asserts nothing.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mlt/media/media.h"
#include "mlt/media/vdb_file.h"
#include "mlt/media/vdb_generate.h"

namespace {

constexpr int kN = 128;  // voxels along each side of every grid

/// Peak resident set size of this process, in MiB (/proc/self/status VmHWM).
double PeakMiB() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024;
    return -1;
}

float Smooth(int i, int j, int k, int g) {
    return 0.5f + 0.4f * std::sin(0.05f * (i + 2 * g) + 0.07f * j - 0.03f * k * (g + 1));
}

void WriteFiles(const std::string& dir) {
    mlt::VdbGridSpec density{"density",
                             [](int i, int j, int k) { return Smooth(i, j, k, 0); }};
    mlt::VdbGridSpec cd{"Cd", nullptr};
    cd.vec3Value = [](int i, int j, int k) {
        return std::array<float, 3>{Smooth(i, j, k, 1), Smooth(i, j, k, 2), 0.5f};
    };
    cd.half = true;
    std::vector<mlt::VdbGridSpec> many{density, cd};
    for (int g = 0; g < 18; ++g) {
        mlt::VdbGridSpec s{"pressure" + std::to_string(g),
                           [g](int i, int j, int k) { return Smooth(i, j, k, g + 3); }};
        if (g % 3 == 0) {  // some of them vectors, as a simulation writes
            s.vec3Value = [g](int i, int j, int k) {
                const float v = Smooth(i, j, k, g + 3);
                return std::array<float, 3>{v, -v, 2 * v};
            };
        }
        many.push_back(s);
    }
    const mlt::Transform xform = mlt::Transform::Scale(mlt::Vec3(1.0f / kN));
    mlt::WriteVdbFromFunctions(dir + "/two.vdb", {kN, kN, kN}, xform, {density, cd});
    mlt::WriteVdbFromFunctions(dir + "/twenty.vdb", {kN, kN, kN}, xform, many);
}

/// In the child: loads `file` (a medium, or every grid when `all`), prints
/// "<seconds> <peak MiB> <baseline peak MiB>".
int LoadChild(const std::string& file, bool all) {
    const double baseline = PeakMiB();
    const auto t0 = std::chrono::steady_clock::now();
    size_t check = 0;
    if (all) {
        check = mlt::DescribeVdbFile(file).size();
    } else {
        mlt::VdbMediumParams p;
        p.file = file;
        p.phase = std::make_shared<mlt::IsotropicPhase>();
        p.sceneFile = "bench";
        p.jsonPath = "/media/0";
        const auto m = mlt::VdbMedium::Load(p);
        check = m->ColorGrid().size() + m->MacroCellCount();
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%.4f %.1f %.1f %zu\n", s, PeakMiB(), baseline, check);
    return 0;
}

struct Figures {
    double seconds = 0, peak = 0, baseline = 0;
};

/// Runs this program with --load (best of `runs` for the time; the peak of the last).
Figures Measure(const std::string& file, bool all, int runs) {
    Figures best;
    best.seconds = 1e30;
    for (int r = 0; r < runs; ++r) {
        // In the shell that popen starts, /proc/self/exe would be the shell.
        static const std::string self = std::filesystem::read_symlink("/proc/self/exe");
        const std::string cmd =
            "'" + self + "' --load " + std::string(all ? "all " : "") + "'" + file + "'";
        FILE* pipe = popen(cmd.c_str(), "r");
        Figures f;
        size_t check = 0;
        if (!pipe || std::fscanf(pipe, "%lf %lf %lf %zu", &f.seconds, &f.peak,
                                 &f.baseline, &check) != 4) {
            std::fprintf(stderr, "vdb_load_bench: the child failed\n");
            if (pipe) pclose(pipe);
            return best;
        }
        pclose(pipe);
        if (f.seconds < best.seconds) best.seconds = f.seconds;
        best.peak = f.peak;
        best.baseline = f.baseline;
    }
    return best;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc >= 3 && std::strcmp(argv[1], "--load") == 0) {
        const bool all = argc >= 4 && std::strcmp(argv[2], "all") == 0;
        return LoadChild(argv[all ? 3 : 2], all);
    }
    const std::string dir =
        (std::filesystem::temp_directory_path() / "mlt_vdb_load_bench").string();
    std::filesystem::create_directories(dir);
    WriteFiles(dir);
    std::printf("grids of %d^3 voxels (float, and Cd as half vec3); best of 5 loads\n",
                kN);
    std::printf("%-44s %10s %10s %10s %9s\n", "load", "seconds", "peak MiB", "base MiB",
                "file MiB");
    struct Row {
        const char* what;
        std::string file;
        bool all;
    };
    const Row rows[] = {
        {"medium from 2 grids (density + Cd)", dir + "/two.vdb", false},
        {"medium from 20 grids (uses density + Cd)", dir + "/twenty.vdb", false},
        {"every grid of the 20 (DescribeVdbFile)", dir + "/twenty.vdb", true},
    };
    for (const Row& r : rows) {
        const Figures f = Measure(r.file, r.all, 5);
        std::printf("%-44s %10.4f %10.1f %10.1f %9.1f\n", r.what, f.seconds, f.peak,
                    f.baseline, std::filesystem::file_size(r.file) / 1048576.0);
    }
    std::filesystem::remove_all(dir);
    return 0;
}
