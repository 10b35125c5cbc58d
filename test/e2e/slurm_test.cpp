// The farm engine (issue 13, docs/farm.md): a real single-node Slurm started here
// (test/support/slurm-local: slurmctld and slurmd with auth/none, in a temporary
// folder; fails, does not skip, where Slurm cannot start), scripts/slurm/mlt-submit
// turning a render into an array job plus a merge job (--dependency=afterok): a 4-shard
// render of fog-room and a 3-frame sequence over generated .vdb files, 2 shards a frame.
// The merged images equal the one-process renders bit for bit; the daemons are stopped
// by their process ids whatever the outcome.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "mlt/io/exr.h"
#include "support/paths.h"
#include "support/render.h"
#include "support/run_tool.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;
using test::Quote;

#ifdef MLT_VDBGEN_EXE

/// Starts the cluster in `dir` and stops it when it goes out of scope.
class LocalSlurm {
public:
    explicit LocalSlurm(const std::string& dir) : dir_(dir) {
        const test::CommandResult r = test::RunCommand(
            Quote(test::SourcePath("test/support/slurm-local")) + " start " + Quote(dir));
        started_ = r.exitCode == 0;
        log_ = r.output;
        conf_ = dir + "/slurm.conf";
    }
    ~LocalSlurm() {
        test::RunCommand(Quote(test::SourcePath("test/support/slurm-local")) + " stop " +
                         Quote(dir_));
    }
    bool Started() const { return started_; }
    const std::string& Log() const { return log_; }
    /// `command` with this cluster's SLURM_CONF.
    test::CommandResult Run(const std::string& command) const {
        return test::RunCommand("SLURM_CONF=" + Quote(conf_) + " " + command + " 2>&1");
    }

private:
    std::string dir_, conf_, log_;
    bool started_ = false;
};

const std::string kFlags =
    "--width 40 --height 30 --spp 16 --max-depth 6 --integrator pt";

/// mlt-submit with `args`, from the folder of the test binaries' tools.
test::CommandResult Submit(const LocalSlurm& slurm, const std::string& args) {
    const std::string bin = fs::path(MLT_RENDER_EXE).parent_path().string();
    return slurm.Run(Quote(test::SourcePath("scripts/slurm/mlt-submit")) + " --bin " +
                     Quote(bin) + " --cpus 1 " + args);
}

/// Waits (up to 180 s) until the cluster has no job pending or running.
bool WaitForJobs(const LocalSlurm& slurm) {
    for (int i = 0; i < 900; ++i) {
        const test::CommandResult q = slurm.Run("squeue -h -t PD,R,CG -o %i");
        if (q.exitCode == 0 && q.output.find_first_not_of(" \n") == std::string::npos)
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return false;
}

/// The image of mlt-render run here with `args`, written to `exr`.
Image RenderHere(const std::string& dir, const std::string& args,
                 const std::string& exr) {
    const test::CommandResult r =
        test::RunCommand("cd " + Quote(dir) + " && " + MLT_RENDER_EXE + " -q " + args +
                         " -o " + Quote(exr) + " 2>&1");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return ReadExr(dir + "/" + exr);
}

void ExpectSameImage(const std::string& merged, const Image& one) {
    ASSERT_TRUE(fs::exists(merged)) << merged;
    const Image m = ReadExr(merged);
    EXPECT_TRUE(m.pixels == one.pixels) << merged;
    EXPECT_TRUE(m.variance == one.variance) << merged;
}

TEST(Slurm, ArrayJobsOfShardsAndFramesMergeToTheOneProcessImages) {
    const std::string dir = test::TempDir("slurm");
    const LocalSlurm slurm(dir + "/cluster");
    ASSERT_TRUE(slurm.Started()) << "Slurm did not start:\n" << slurm.Log();

    // A 4-shard render of one image.
    const std::string scene = test::SourcePath("scenes/fog-room.json");
    test::CommandResult s = Submit(slurm, "--shards 4 " + Quote(scene) + " -o " +
                                              Quote(dir + "/fog.exr") + " -- " + kFlags);
    ASSERT_EQ(s.exitCode, 0) << s.output;
    EXPECT_NE(s.output.find("(4 tasks), merge job"), std::string::npos) << s.output;

    // A 3-frame sequence, 2 shards a frame: 6 tasks and one merge per frame.
    for (int f = 1; f <= 3; ++f) {
        char file[32];
        std::snprintf(file, sizeof file, "/smoke.%04d.vdb", f);
        ASSERT_EQ(test::RunTool(MLT_VDBGEN_EXE, dir,
                                "smoke --resolution " + std::to_string(14 + 2 * f) +
                                    " -o " + Quote(dir + file))
                      .exitCode,
                  0);
    }
    std::ofstream(dir + "/seq.json") << R"({
  "camera": { "eye": [0, 1, 4], "look_at": [0, 1, 0], "fov": 40 },
  "film": { "width": 16, "height": 12 },
  "render": { "integrator": "bdpt", "spp": 8, "max_depth": 4 },
  "lights": [ { "type": "point", "position": [0, 3, 2], "intensity": [20, 20, 20] } ],
  "media": [ { "type": "vdb", "file": "smoke.{frame:04}.vdb", "density_scale": 4 } ]
})";
    s = Submit(slurm, "--shards 2 --frames 1-3 " + Quote(dir + "/seq.json") + " -o " +
                          Quote(dir + "/seq.{frame:04}.exr"));
    ASSERT_EQ(s.exitCode, 0) << s.output;
    EXPECT_NE(s.output.find("(6 tasks), merge job"), std::string::npos) << s.output;

    ASSERT_TRUE(WaitForJobs(slurm)) << slurm.Run("squeue").output;
    const Image fog = RenderHere(dir, Quote(scene) + " " + kFlags, "fog-one.exr");
    ExpectSameImage(dir + "/fog.exr", fog);
    for (int f = 1; f <= 3; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "seq.%04d", f);
        const Image one = RenderHere(dir, "seq.json --frames " + std::to_string(f),
                                     std::string(name) + "-one.exr");
        ExpectSameImage(dir + "/" + name + ".exr", one);
    }
}

#endif  // MLT_VDBGEN_EXE

}  // namespace
}  // namespace mlt
