// MFIX's automatic time step (mfix.md §4.1, iterate.f ADJUSTDT): a step whose outer iterations
// diverge or exhaust MAX_NIT is redone with DT * DT_FAC, and the run stops when DT would fall below
// DT_MIN; after every 5 converged steps, DT moves by the factor DT_FAC (up to DT_MAX) in the
// direction that lowered the outer iterations per simulated second in the last window, else the
// other way. DT_FAC = 1 keeps DT constant (a failed step then stops the run).
// TriboFIX starts by trying larger steps (MFIX's first move is towards smaller ones).
#pragma once

#include <array>
#include <optional>

namespace tribofix::fluid {

class TimeStepControl {
 public:
  TimeStepControl(double dt_min, double dt_max, double factor) : dt_min_(dt_min), dt_max_(dt_max), factor_(factor) {}

  bool adaptive() const { return factor_ < 1.0; }
  // After a failed step of size dt: the smaller DT to retry with, or nullopt (below DT_MIN or no
  // adaptation).
  std::optional<double> after_failure(double dt);
  // After a converged step of size dt that took `iterations` outer iterations: the next DT.
  double after_success(double dt, int iterations);

  // The state a restart must carry for a bit-identical continuation.
  std::array<double, 5> state() const { return {static_cast<double>(steps_), iterations_, time_, last_rate_, direction_}; }
  void restore(const std::array<double, 5>& s) {
    steps_ = static_cast<int>(s[0]);
    iterations_ = s[1];
    time_ = s[2];
    last_rate_ = s[3];
    direction_ = s[4];
  }

 private:
  double dt_min_, dt_max_, factor_;
  int steps_ = 0;           // converged steps in the current window
  double iterations_ = 0;   // their outer iterations
  double time_ = 0;         // their simulated time
  double last_rate_ = -1;   // iterations per second of the previous window (< 0: none yet)
  double direction_ = 1;    // +1 grow DT, -1 shrink
};

}  // namespace tribofix::fluid
