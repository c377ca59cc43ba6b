// The DEM as a stage of the run loop: the composition root's adapter between des::DemSolver and
// the run (modules' usrN_des hooks and contact events, ctx fields, restart, outputs).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "model/input/deck.h"
#include "model/run/cfd_dem_link.h"
#include "model/run/step_stage.h"

namespace tribofix::run {

// The DEM stage when the deck asks for particles (SOLIDS_MODEL = 'DEM'), else nullptr.
// link: the CFD-DEM coupling when the deck also has a gas phase (else null).
std::unique_ptr<StepStage> make_dem_step(const input::Deck& deck, const std::filesystem::path& input_file,
                                         const std::filesystem::path& run_dir, std::shared_ptr<CfdDemLink> link = nullptr);

}  // namespace tribofix::run
