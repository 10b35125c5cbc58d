#include "mlt/integrators/stop.h"

#include <algorithm>
#include <limits>

namespace mlt {

Stop::Stop(const RenderControl& control, Clock::time_point start)
    : cancel_(control.cancel),
      start_(start),
      budget_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(control.timeLimit > 0 ? control.timeLimit : 0))),
      hasDeadline_(control.timeLimit > 0),
      deadline_(start + budget_) {}

Stop::Stop(const Stop& o)
    : parent_(o.parent_),
      cancel_(o.cancel_),
      start_(o.start_),
      budget_(o.budget_),
      hasDeadline_(o.hasDeadline_),
      deadline_(o.deadline_),
      stopped_(o.Stopped()),
      cancelled_(o.cancelled_.load()) {}

Stop Stop::Phase(double fraction) const {
    Stop phase;
    phase.parent_ = this;
    phase.start_ = start_;
    phase.budget_ = budget_;
    phase.hasDeadline_ = hasDeadline_;
    phase.deadline_ =
        start_ + std::chrono::duration_cast<Clock::duration>(fraction * budget_);
    return phase;
}

Stop Stop::WithLimit(double seconds) const {
    RenderControl control;
    control.cancel = cancel_;
    control.timeLimit = seconds;
    return Stop(control, start_);
}

bool Stop::operator()() const {
    if (stopped_.load(std::memory_order_relaxed)) return true;
    const bool parentStopped = parent_ && (*parent_)();
    const bool cancelled = (cancel_ && cancel_->load()) ||
                           (parentStopped && parent_->Reason() == StopReason::Cancelled);
    const bool stop =
        cancelled || parentStopped || (hasDeadline_ && Clock::now() > deadline_);
    if (cancelled) cancelled_.store(true, std::memory_order_relaxed);
    if (stop) stopped_.store(true, std::memory_order_relaxed);
    return stop;
}

StopReason Stop::Reason() const {
    if (!Stopped()) return StopReason::Done;
    return cancelled_.load(std::memory_order_relaxed) ? StopReason::Cancelled
                                                      : StopReason::TimeLimit;
}

double Stop::TimeFraction() const {
    if (!hasDeadline_ || budget_.count() <= 0) return 0;
    return std::chrono::duration<double>(Clock::now() - start_) / budget_;
}

double Stop::SecondsLeft() const {
    double left =
        parent_ ? parent_->SecondsLeft() : std::numeric_limits<double>::infinity();
    if (hasDeadline_)
        left = std::min(left,
                        std::chrono::duration<double>(deadline_ - Clock::now()).count());
    return std::max(0.0, left);
}

}  // namespace mlt
