// The time loop (model/run): outputs guard, log, modules and their hooks, stop file, wall-clock
// limit, restart files, progress line.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "model/input/deck.h"
#include "model/run/run_log.h"
#include "model/run/step_stage.h"
#include "usr/tribofix_module.h"

namespace tribofix::run {

struct RunOptions {
  std::filesystem::path input_file;  // the mfix.dat as given
  std::filesystem::path run_dir;     // where outputs go (the current directory, as in MFIX)
  LogLevel console_level = LogLevel::Status;
  int max_outer_iterations = 500;    // MAX_NIT once the gas solver exists
};

// DT of a new run: the keyword, or 0 when it is undefined (a pure granular DEM run, whose DEM
// stage then chooses it).
double initial_dt(const input::Deck& deck);

// Files of a previous run with this RUN_NAME in run_dir (RUN_NAME.* and RUN_NAME_*).
std::vector<std::filesystem::path> previous_outputs(const std::filesystem::path& run_dir,
                                                    const std::string& run_name);

// Runs the simulation described by a validated deck. Returns the process exit code: 0 when the
// run reached TSTOP or stopped cleanly (stop file, wall clock, signal), 1 on failure.
// stages: the solver parts (none until the gas and DEM issues land); extra_modules are called
// after the selected built-in ones (tests use them to watch the call points).
int run_simulation(const input::Deck& deck, const RunOptions& options,
                   std::vector<std::unique_ptr<StepStage>> stages = {},
                   std::vector<std::unique_ptr<usr::Module>> extra_modules = {});

// Name of the stop file MFIX uses; its presence in the run folder ends the run after the step.
inline constexpr const char* kStopFileName = "MFIX.STOP";

}  // namespace tribofix::run
