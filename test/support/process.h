#pragma once
/// A child process the e2e tests start, watch and signal (render_interrupt_test.cpp,
/// render_resume_test.cpp).

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

namespace mlt::test {

/// Starts `exe` with argv `args` (args[0] is the program's name), stderr to `log`.
pid_t Spawn(const std::string& exe, const std::vector<std::string>& args,
            const std::string& log);
/// Polls `ready` every millisecond for up to 60 s; false if the process ended first.
bool WaitFor(pid_t pid, const std::function<bool()>& ready);
/// Waits for the process: its exit code, or 1000 + the signal that ended it.
int ExitCode(pid_t pid);

}  // namespace mlt::test
