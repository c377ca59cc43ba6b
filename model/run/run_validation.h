// Input checks of the run-control layer (RUN_NAME, RUN_TYPE, time, units, gravity, usr door).
#pragma once

#include <array>
#include <string>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::run {

void validate_run_control(const input::Deck& deck, const std::string& input_file,
                          input::Diagnostics& diagnostics);

// Gravity vector, each component resolved as MFIX does: GRAVITY_X or 0, GRAVITY_Y or -GRAVITY,
// GRAVITY_Z or 0.
std::array<double, 3> gravity_vector(const input::Deck& deck);

}  // namespace tribofix::run
