#include "support/process.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

namespace mlt::test {

pid_t Spawn(const std::string& exe, const std::vector<std::string>& args,
            const std::string& log) {
    pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> argv;
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        if (std::FILE* f = std::freopen(log.c_str(), "w", stderr)) (void)f;
        execv(exe.c_str(), argv.data());
        _exit(127);
    }
    return pid;
}

bool WaitFor(pid_t pid, const std::function<bool()>& ready) {
    for (int i = 0; i < 60000; ++i) {
        if (ready()) return true;
        int status;
        if (waitpid(pid, &status, WNOHANG) == pid) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

int ExitCode(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

}  // namespace mlt::test
