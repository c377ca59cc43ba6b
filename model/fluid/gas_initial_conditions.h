// The gas initial conditions of a new run (mfix.md §4.6): IC regions IC_X_W .. IC_Z_T with
// IC_EP_G, IC_U_G/V_G/W_G, IC_P_G and, for an ideal gas, IC_T_G (constant temperature: no
// energy equation). A cell belongs to the last region holding its centre, a face to the last
// region holding its centre (MFIX applies the regions in order). IC_P_G undefined in any region
// gives the whole box the hydrostatic pressure (GasSolver::set_hydrostatic_pressure) from the
// gas weight only; MFIX also adds the weight of TFM solids, which a DEM case does not have on the
// grid at t = 0. Cells outside every region keep EP_G = 1 and zero velocity, with a warning
// (MFIX stops instead).
#pragma once

#include <string>

#include "model/fluid/gas_solver.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::fluid {

// Checks the gas IC keywords (validation, before any work).
void check_gas_initial_conditions(const input::Deck& deck, const grid::CartesianGrid& grid, bool ideal_gas,
                                  const std::string& input_file, input::Diagnostics& diagnostics);

// Sets the fields of solver from the deck and finishes its initialisation. Throws
// std::runtime_error when the result is unphysical.
void apply_gas_initial_conditions(GasSolver& solver, const input::Deck& deck, const std::string& input_file,
                                  input::Diagnostics& diagnostics);

}  // namespace tribofix::fluid
