#pragma once
// A progress bar with ETA on stderr; plain lines (every 10%) when stderr is not a
// terminal; nothing when quiet. Thread-safe Update.

#include <chrono>
#include <mutex>

namespace mlt::app {

class Progress {
public:
    explicit Progress(bool quiet);
    /// `fraction` in [0, 1]; called from any thread.
    void Update(double fraction);
    /// Ends the bar's line.
    void Finish();

private:
    void Draw(double fraction, double elapsed);
    bool quiet_, tty_;
    std::mutex mutex_;
    std::chrono::steady_clock::time_point start_, lastDraw_;
    int lastDecile_ = -1;
    double shown_ = 0;
    bool drawn_ = false;
};

}  // namespace mlt::app
