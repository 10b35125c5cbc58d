#pragma once
/// When a render stops: the one stop condition of every integrator and of each phase of
/// mlt. It turns true once RenderControl's cancel flag is set or its time limit has
/// passed since the start, and stays true. A phase's condition (Phase) also turns true
/// at a fraction of the time budget, without stopping the render it belongs to.

#include <atomic>
#include <chrono>

#include "mlt/integrators/integrator.h"

namespace mlt {

class Stop {
public:
    using Clock = std::chrono::steady_clock;

    /// Never stops.
    Stop() = default;
    /// Stops on `control.cancel` or `control.timeLimit` seconds after `start`.
    explicit Stop(const RenderControl& control, Clock::time_point start = Clock::now());
    Stop(const Stop& other);
    Stop& operator=(const Stop&) = delete;

    /// The condition of a phase that may use `fraction` of the time budget, counted from
    /// the start: true when this one is, or at start + fraction * limit. Without a time
    /// limit, the same as this one. Refers to this one, which must outlive it.
    Stop Phase(double fraction) const;

    /// A condition with the same start and cancel flag but a time limit of `seconds`
    /// (0 = none) instead, longer or shorter; independent of this one.
    Stop WithLimit(double seconds) const;

    /// Whether to stop now. Thread-safe; without cancel flag or time limit, one atomic
    /// load; the clock is read only under a time limit.
    bool operator()() const;
    /// Whether operator() has returned true.
    bool Stopped() const { return stopped_.load(std::memory_order_relaxed); }
    /// Why it stopped: Cancelled or TimeLimit (a phase's own share counts as the time
    /// limit); Done while it has not.
    StopReason Reason() const;
    /// The fraction of the time limit used so far; 0 without one.
    double TimeFraction() const;
    /// Seconds until the time limit (of this one or a parent), at most 0 once passed;
    /// infinity without one.
    double SecondsLeft() const;

private:
    const Stop* parent_ = nullptr;
    const std::atomic<bool>* cancel_ = nullptr;
    Clock::time_point start_{};
    Clock::duration budget_{};  // the time limit; zero = none
    bool hasDeadline_ = false;
    Clock::time_point deadline_{};
    mutable std::atomic<bool> stopped_{false};
    mutable std::atomic<bool> cancelled_{false};
};

}  // namespace mlt
