// The gas solver as the iterating stage of the run loop (issue 4): each call of iterate() is one
// SIMPLE outer iteration (the run loop calls usr2 before it). MAX_NIT exhaustion or divergence
// rejects the step and redoes it with DT * DT_FAC (the stage lowers ctx->dt; the run loop keeps
// the lowered DT), below DT_MIN it stops the run; after a converged step DT may grow (MFIX's
// ADJUSTDT, fluid::TimeStepControl). Outputs: a log line per step (outer iterations, residuals),
// RUN_NAME_gas_monitor.csv, the gas snapshots (fluid::GasSnapshots), the VTK cell regions
// (fluid::GasVtkOutput), the group /gas of the restart file, and RUN_NAME_timing.csv: cumulative
// wall seconds of the fluid, the DEM stage and the coupling parts per fluid step (counted from the
// start of this process: a continued run starts them at 0), read by bench/cfd_dem_split.
#pragma once

#include <filesystem>
#include <memory>

#include "model/input/deck.h"
#include "model/run/cfd_dem_link.h"
#include "model/run/step_stage.h"

namespace tribofix::run {

// The gas stage when the deck has a gas phase (fluid::gas_requested), else nullptr.
// link: the CFD-DEM coupling when the deck also has DEM particles (else null).
std::unique_ptr<StepStage> make_gas_step(const input::Deck& deck, const std::filesystem::path& input_file,
                                         const std::filesystem::path& run_dir, std::shared_ptr<CfdDemLink> link = nullptr);

}  // namespace tribofix::run
