// The run context behind the opaque tfx_context of the usr ABI (usr/tribofix_usr.h).
#pragma once

#include <array>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "des/domain.h"
#include "des/pair_lists.h"
#include "des/wall_charge.h"
#include "des/particle_store.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/run/run_log.h"
#include "usr/tribofix_usr.h"

struct tfx_context {
  const tribofix::input::Deck* deck = nullptr;
  tribofix::run::RunLog* log = nullptr;
  // Set only while modules validate their keywords (tfx_input_error / tfx_input_warning).
  tribofix::input::Diagnostics* diagnostics = nullptr;
  std::string input_file;

  double time = 0.0;
  double dt = 0.0;
  double tstop = 0.0;
  long nstep = 0;
  int outer_iteration = 0;
  std::array<double, 3> gravity{0.0, 0.0, 0.0};

  std::string run_name;
  std::string run_dir;
  std::string case_dir;

  bool restarted = false;

  // DEM state (null / 0 without particles).
  tribofix::des::ParticleStore* particles = nullptr;
  const tribofix::des::Domain* domain = nullptr;
  tribofix::des::PairLists* pair_lists = nullptr;
  tribofix::des::WallCharges* wall_charges = nullptr;
  double dtsolid = 0.0;
  double des_time = 0.0;
  bool dem_enabled = false;  // the run has a DEM stage (set before modules are created)

  // Asked for before the particles or the monitor exist (modules being created); the DEM stage
  // applies them when it starts. Pair list ranges get their handles in order of asking.
  std::vector<std::pair<std::string, double>> pending_columns;
  std::vector<double> pending_pair_ranges;
  std::vector<std::string> monitor_columns;           // declared, in order
  std::map<std::string, double, std::less<>> monitor_values;  // last value set
  bool monitor_started = false;

  // Several MPI ranks (docs/parallel.md "Electrostatics on N ranks"), set by the DEM stage when
  // its parallel layer starts; empty on one rank. owned_particles: rows [0, owned) are this
  // rank's; cover_pair_range: the ghosts must cover a pair list of that gap (collective);
  // refresh_column: a column refreshed into the ghosts after every substep (collective after
  // the start). Columns asked for before (modules being created) wait in pending_refresh_columns.
  std::function<std::size_t()> owned_particles;
  std::function<void(double)> cover_pair_range;
  std::function<void(std::size_t)> refresh_column;
  std::vector<std::string> pending_refresh_columns;
  // reverse_column: added to the DEM's per-substep reverse message (pending like the refresh
  // columns); reverse_add: ghost rows added to their owners now (collective).
  std::function<void(std::size_t)> reverse_column;
  std::vector<std::string> pending_reverse_columns;
  std::function<void(std::span<const std::size_t>)> reverse_add;

  // The case plugin's tfx_usr_drag (DRAG_TYPE = 'USER_DRAG'), set when the plugin is loaded;
  // the CFD-DEM link takes it at the gas stage's start.
  tfx_drag_hook_fn user_drag = nullptr;

  bool failed = false;  // a hook called tfx_fail
  std::string failure;
  bool stop_requested = false;
  std::string stop_reason;
};
