#pragma once
/// Running the command-line tools as a user does, with stdout and stderr apart.

#include <string>

namespace mlt::test {

/// `s` in single quotes for the shell.
std::string Quote(const std::string& s);

struct ToolResult {
    int exitCode = -1;
    std::string out, err;
};

/// Runs `exe` with `args` (already quoted) through the shell; stderr goes through a
/// file in `dir`, which is removed afterwards.
ToolResult RunTool(const std::string& exe, const std::string& dir,
                   const std::string& args);

/// The value of the first "key: value" line of `text`, or "<missing>".
std::string ReportValue(const std::string& text, const std::string& key);

}  // namespace mlt::test
