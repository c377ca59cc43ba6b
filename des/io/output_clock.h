// When an interval output is due, with MFIX's rule (output_manager.f, VTK_TIME / SPX_TIME):
// a new run writes at its start time; a continued run (RESTART_1) writes at the next multiple of
// the interval after its start; an output is due when time + 0.1 dt reaches the next time, which
// then moves to the next multiple of the interval after time. A run continued from a restart
// therefore writes at the same times as the uninterrupted run.
#pragma once

#include <cmath>

namespace tribofix::des::io {

class OutputClock {
 public:
  OutputClock() = default;  // disabled: never due
  // interval > 0; time = the run's start (TIME of a new run, the restart's time when continued).
  OutputClock(double interval, double time, double dt, bool restart) : interval_(interval) {
    next_ = restart ? following(time, dt) : time;
  }

  bool enabled() const { return interval_ > 0.0; }
  double interval() const { return interval_; }
  double next() const { return next_; }
  bool due(double time, double dt) const { return enabled() && time + 0.1 * dt >= next_; }
  // Call after an output at time.
  void done(double time, double dt) { next_ = following(time, dt); }

 private:
  double following(double time, double dt) const {
    return (std::floor((time + 0.1 * dt) / interval_) + 1.0) * interval_;
  }

  double interval_ = 0.0;
  double next_ = 0.0;
};

}  // namespace tribofix::des::io
