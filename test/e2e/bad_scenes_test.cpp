// Every broken scene of test/data/bad/ through mlt-render: exit code 1, one line on
// stderr naming the file and the field, and no output file written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/paths.h"
#include "support/render.h"

namespace mlt {
namespace {

struct Case {
    std::string file, field, message, named;  ///< named: the file the line must name
};

std::vector<Case> LoadManifest() {
    std::vector<Case> cases;
    std::ifstream in(test::SourcePath("test/data/bad/expected.txt"));
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::vector<std::string> cols;
        std::stringstream ss(line);
        std::string col;
        while (std::getline(ss, col, '\t')) cols.push_back(col);
        if (cols.size() >= 3)
            cases.push_back(
                {cols[0], cols[1], cols[2], cols.size() > 4 ? cols[4] : cols[0]});
    }
    return cases;
}

TEST(BadScenes, EachFailsWithOneLineAndNoOutput) {
    std::vector<Case> cases = LoadManifest();
    ASSERT_GE(cases.size(), 15u);
    std::string dir = test::TempDir("bad-scenes");
    for (const Case& c : cases) {
        std::string scene = test::SourcePath("test/data/bad/" + c.file);
        std::string exr = dir + "/out.exr", png = dir + "/out.png";
        test::CommandResult r =
            test::RunCommand(std::string(MLT_RENDER_EXE) + " " + scene + " -q -o " + exr +
                             " --png " + png);
        EXPECT_EQ(r.exitCode, 1) << c.file << ": " << r.output;
        // One line, "mlt-render: <file>: <field>: <message>".
        std::string out = r.output;
        while (!out.empty() && out.back() == '\n') out.pop_back();
        EXPECT_EQ(out.find('\n'), std::string::npos) << c.file << ": " << r.output;
        EXPECT_EQ(out.rfind("mlt-render: ", 0), 0u) << out;
        EXPECT_NE(out.find(c.named), std::string::npos) << c.file << ": " << out;
        if (!c.field.empty()) {
            EXPECT_NE(out.find(": " + c.field + ": "), std::string::npos)
                << c.file << ": " << out;
        }
        EXPECT_NE(out.find(c.message), std::string::npos) << c.file << ": " << out;
        EXPECT_FALSE(std::filesystem::exists(exr)) << c.file;
        EXPECT_FALSE(std::filesystem::exists(png)) << c.file;
        EXPECT_TRUE(std::filesystem::is_empty(dir))
            << c.file << ": a temporary file was left";
    }
}

}  // namespace
}  // namespace mlt
