#include "model/fluid/time_step_control.h"

#include <algorithm>

namespace tribofix::fluid {

std::optional<double> TimeStepControl::after_failure(double dt) {
  if (!adaptive()) return std::nullopt;
  const double smaller = dt * factor_;
  steps_ = 0;
  iterations_ = 0;
  time_ = 0;
  direction_ = -1;
  if (smaller < dt_min_) return std::nullopt;
  return smaller;
}

double TimeStepControl::after_success(double dt, int iterations) {
  if (!adaptive()) return dt;
  ++steps_;
  iterations_ += iterations;
  time_ += dt;
  constexpr int kWindow = 5;
  if (steps_ < kWindow) return dt;
  const double rate = iterations_ / time_;
  if (last_rate_ >= 0.0 && rate >= last_rate_) direction_ = -direction_;
  last_rate_ = rate;
  steps_ = 0;
  iterations_ = 0;
  time_ = 0;
  const double next = direction_ > 0 ? dt / factor_ : dt * factor_;
  return std::clamp(next, dt_min_, dt_max_);
}

}  // namespace tribofix::fluid
