// Shards and merge (issue 13, docs/farm.md): `mlt-render --shard I/N` renders the
// sample groups g with g mod N = I into a shard file, and `mlt-merge` combines the N
// files into the image one process renders, bit for bit (pixels and variance layer),
// for N = 1, 2, 3 and 7, pt, bdpt and mlt (whose shards run the chains of their chain
// groups after the same bootstrap and direct image), with shards on 1 and 2 threads. It
// refuses shards of another render, a duplicate and a missing one (unless --partial)
// with one line naming the file and writes nothing.
#include <gtest/gtest.h>

#include <filesystem>

#include "mlt/io/exr.h"
#include "support/paths.h"
#include "support/render.h"
#include "support/run_tool.h"

namespace mlt {
namespace {

namespace fs = std::filesystem;
using test::Quote;

/// fog-room at 40 x 30, 16 spp (mlt: 32 mutations a pixel), with `integrator` and `extra`
/// flags, in `dir`.
test::CommandResult Render(const std::string& dir, const std::string& integrator,
                           const std::string& extra) {
    return test::RunCommand("cd " + Quote(dir) + " && " + MLT_RENDER_EXE + " -q " +
                            Quote(test::SourcePath("scenes/fog-room.json")) +
                            " --width 40 --height 30 --spp 16 --max-depth 6 "
                            "--mutations-per-pixel 32 --integrator " +
                            integrator + " " + extra + " 2>&1");
}

test::CommandResult Merge(const std::string& dir, const std::string& args) {
    return test::RunCommand("cd " + Quote(dir) + " && " + MLT_MERGE_EXE + " " + args +
                            " 2>&1");
}

/// Renders shards 0 .. n-1 (even ones on 1 thread, odd on 2) and merges them.
Image MergedRender(const std::string& dir, const std::string& integrator, int n) {
    std::string parts;
    for (int i = 0; i < n; ++i) {
        const std::string part =
            integrator + "-" + std::to_string(i) + "-" + std::to_string(n) + ".mlts";
        const test::CommandResult r =
            Render(dir, integrator,
                   "--shard " + std::to_string(i) + "/" + std::to_string(n) +
                       " --threads " + std::to_string(1 + i % 2) + " -o " + part);
        EXPECT_EQ(r.exitCode, 0) << r.output;
        parts += " " + part;
    }
    const std::string out = integrator + "-merged-" + std::to_string(n) + ".exr";
    const test::CommandResult m = Merge(dir, "-o " + out + parts);
    EXPECT_EQ(m.exitCode, 0) << m.output;
    return ReadExr(dir + "/" + out);
}

TEST(ShardMerge, MergedShardsEqualTheOneProcessRenderBitForBit) {
    for (const char* integrator : {"pt", "bdpt", "mlt"}) {
        const std::string dir = test::TempDir(std::string("shards-") + integrator);
        ASSERT_EQ(Render(dir, integrator, "-o one.exr").exitCode, 0);
        const Image one = ReadExr(dir + "/one.exr");
        ASSERT_TRUE(one.HasVariance());
        for (int n : {1, 2, 3, 7}) {
            const Image merged = MergedRender(dir, integrator, n);
            EXPECT_TRUE(merged.pixels == one.pixels) << integrator << " N = " << n;
            EXPECT_TRUE(merged.variance == one.variance) << integrator << " N = " << n;
            EXPECT_EQ(merged.metadata.at("mlt/shards"), std::to_string(n));
            EXPECT_EQ(merged.metadata.at("mlt/spp_done"),
                      one.metadata.at("mlt/spp_done"));
        }
    }
}

TEST(ShardMerge, RefusesForeignDuplicateAndMissingShards) {
    const std::string dir = test::TempDir("shards-refuse");
    for (int i = 0; i < 3; ++i)
        ASSERT_EQ(Render(dir, "pt",
                         "--shard " + std::to_string(i) + "/3 -o p" + std::to_string(i) +
                             ".mlts")
                      .exitCode,
                  0);
    ASSERT_EQ(Render(dir, "pt", "--seed 5 --shard 1/3 -o seed5.mlts").exitCode, 0);
    ASSERT_EQ(Render(dir, "pt", "--exposure 1 --shard 1/3 -o depth3.mlts").exitCode, 0);
    struct Case {
        std::string args, message;
    } cases[] = {
        {"p0.mlts seed5.mlts p2.mlts",
         "mlt-merge: seed5.mlts: seed: differs from that of p0.mlts"},
        {"p0.mlts depth3.mlts p2.mlts",
         "mlt-merge: depth3.mlts: render_hash: is of another scene or settings than "
         "p0.mlts"},
        {"p0.mlts p1.mlts p1.mlts p2.mlts",
         "mlt-merge: p1.mlts: shard_index: shard 1 twice (also p1.mlts)"},
        {"p0.mlts p2.mlts",
         "mlt-merge: p0.mlts: shard(s) 1 of 3 missing (--partial merges the others)"},
    };
    for (const Case& c : cases) {
        const test::CommandResult r = Merge(dir, "-o out.exr " + c.args);
        EXPECT_EQ(r.exitCode, 1) << c.args;
        EXPECT_EQ(r.output.rfind(c.message, 0), 0u) << r.output;
        EXPECT_FALSE(fs::exists(dir + "/out.exr")) << c.args;
    }
    // --partial: the samples present, the missing shard named.
    const test::CommandResult r = Merge(dir, "--partial -o part.exr p0.mlts p2.mlts");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const Image part = ReadExr(dir + "/part.exr");
    EXPECT_EQ(part.metadata.at("mlt/shards_missing"), "1");
    EXPECT_EQ(part.metadata.at("mlt/interrupted"), "true");
    // A shard of a render made otherwise than by the rules is refused before any work.
    const test::CommandResult bad = Render(dir, "pt", "--shard 3/9 -o x.mlts");
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.output.find("--shard: N = 9 is more than the 8 sample groups"),
              std::string::npos)
        << bad.output;
    EXPECT_NE(Render(dir, "pt", "--shard 3/2 -o x.mlts").output.find("is not I/N"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(dir + "/x.mlts"));
}

}  // namespace
}  // namespace mlt
