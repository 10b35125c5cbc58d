#include "progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace mlt::app {
namespace {

std::string FormatSeconds(double s) {
    char buf[32];
    if (!std::isfinite(s)) return "--:--";
    int t = int(s + 0.5);
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%02d:%02d", t / 60, t % 60);
    return buf;
}

}  // namespace

Progress::Progress(bool quiet)
    : quiet_(quiet),
      tty_(isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_) {}

void Progress::Update(double fraction) {
    if (quiet_) return;
    auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    if (fraction < shown_) return;  // reports from threads may arrive out of order
    double elapsed = std::chrono::duration<double>(now - start_).count();
    if (tty_) {
        if (now - lastDraw_ < std::chrono::milliseconds(100) && fraction < 1) return;
        lastDraw_ = now;
        shown_ = fraction;
        Draw(fraction, elapsed);
    } else {
        int decile = int(fraction * 10 + 1e-9);
        if (decile <= lastDecile_) return;
        lastDecile_ = decile;
        shown_ = fraction;
        double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : NAN;
        std::fprintf(stderr, "progress: %3d%%  elapsed %s  eta %s%s\n", decile * 10,
                     FormatSeconds(elapsed).c_str(), FormatSeconds(eta).c_str(),
                     ErrorText().c_str());
    }
}

void Progress::Draw(double fraction, double elapsed) {
    const int width = 40;
    int filled = int(fraction * width);
    std::string bar(size_t(filled), '#');
    bar.append(size_t(width - filled), '.');
    double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : NAN;
    std::fprintf(stderr, "\r[%s] %5.1f%%  elapsed %s  eta %s%s ", bar.c_str(),
                 fraction * 100, FormatSeconds(elapsed).c_str(),
                 FormatSeconds(eta).c_str(), ErrorText().c_str());
    std::fflush(stderr);
    drawn_ = true;
}

void Progress::SetError(double relRmse, bool reliable) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = relRmse;
    errorReliable_ = reliable;
}

std::string Progress::ErrorText() const {
    if (!(error_ >= 0)) return "";
    char buf[48];
    std::snprintf(buf, sizeof buf, "  err %.3g%s", error_, errorReliable_ ? "" : "?");
    return buf;
}

void Progress::Finish() {
    if (quiet_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (tty_ && drawn_) std::fprintf(stderr, "\n");
}

}  // namespace mlt::app
