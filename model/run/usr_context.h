// The run context behind the opaque tfx_context of the usr ABI (usr/tribofix_usr.h).
#pragma once

#include <array>
#include <string>

#include "des/particle_store.h"
#include "model/input/deck.h"
#include "model/run/run_log.h"
#include "usr/tribofix_usr.h"

struct tfx_context {
  const tribofix::input::Deck* deck = nullptr;
  tribofix::run::RunLog* log = nullptr;

  double time = 0.0;
  double dt = 0.0;
  double tstop = 0.0;
  long nstep = 0;
  int outer_iteration = 0;
  std::array<double, 3> gravity{0.0, 0.0, 0.0};

  std::string run_name;
  std::string run_dir;
  std::string case_dir;

  // DEM state (null / 0 without particles).
  tribofix::des::ParticleStore* particles = nullptr;
  double dtsolid = 0.0;
  double des_time = 0.0;

  bool failed = false;  // a hook called tfx_fail
  std::string failure;
  bool stop_requested = false;
  std::string stop_reason;
};
