#pragma once
// A progress bar with ETA on stderr; plain lines (every 10%) when stderr is not a
// terminal; nothing when quiet. Thread-safe Update.

#include <chrono>
#include <mutex>
#include <string>

namespace mlt::app {

class Progress {
public:
    explicit Progress(bool quiet);
    /// `fraction` in [0, 1]; called from any thread.
    void Update(double fraction);
    /// The estimated relative RMSE of the image so far, shown from then on ("?" after
    /// it when unreliable); called from any thread.
    void SetError(double relRmse, bool reliable);
    /// Ends the bar's line.
    void Finish();

private:
    void Draw(double fraction, double elapsed);
    std::string ErrorText() const;  // "  err 0.042", or empty
    bool quiet_, tty_;
    std::mutex mutex_;
    std::chrono::steady_clock::time_point start_, lastDraw_;
    int lastDecile_ = -1;
    double shown_ = 0;
    bool drawn_ = false;
    double error_ = -1;  // none yet
    bool errorReliable_ = false;
};

}  // namespace mlt::app
