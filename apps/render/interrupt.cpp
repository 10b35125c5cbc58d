#include "interrupt.h"

#include <unistd.h>

#include <csignal>
#include <cstring>

#include "mlt/io/atomic_file.h"

namespace mlt::app {
namespace {

std::atomic<bool> gCancel{false};
std::atomic<int> gPhase{int(Phase::Loading)};
std::atomic<int> gSignal{0};

void Say(const char* text) {
    ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
    (void)ignored;
}

/// Async-signal-safe: atomics, unlink, write and _exit only.
extern "C" void OnSignal(int sig) {
    const int code = sig == SIGTERM ? 143 : 130;
    const bool first = gSignal.exchange(sig) == 0;
    if (first && gPhase.load() != int(Phase::Loading)) {
        gCancel = true;
        return;
    }
    RemovePendingTempFiles();
    Say(first ? "mlt-render: interrupted while loading the scene; nothing written\n"
              : "mlt-render: interrupted again; stopped at once, no image written\n");
    ::_exit(code);
}

}  // namespace

void InstallInterruptHandlers() {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

void SetPhase(Phase phase) { gPhase = int(phase); }

std::atomic<bool>& CancelFlag() { return gCancel; }

int InterruptExitCode() {
    int sig = gSignal.load();
    return sig == 0 ? 0 : sig == SIGTERM ? 143 : 130;
}

}  // namespace mlt::app
