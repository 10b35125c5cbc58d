#pragma once
/// SIGINT and SIGTERM for the whole run of mlt-render. While the scene loads there is no
/// work to keep: the first signal ends the program at once (exit 130 / 143, nothing
/// written). While rendering, the first signal stops the render, whose image is then
/// written in full; while writing, the first signal lets the write finish. A second
/// signal in either phase ends the program at once, after removing the temporary file
/// of any write in progress, so no half-written or temporary file is left.

#include <atomic>

namespace mlt::app {

enum class Phase { Loading, Rendering, Writing };

/// Installs the handlers (phase Loading). Call once, first thing in main.
void InstallInterruptHandlers();
void SetPhase(Phase phase);
/// Set by the first signal; the integrators poll it.
std::atomic<bool>& CancelFlag();
/// 130 after SIGINT, 143 after SIGTERM, 0 when no signal came.
int InterruptExitCode();

}  // namespace mlt::app
