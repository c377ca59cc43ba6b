// Building the DEM of a run from its keywords, and the input checks that go with it.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "des/dem_solver.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::des {

// The deck asks for a DEM: SOLIDS_MODEL(1) = 'DEM' (TriboFIX has no other solids model).
bool dem_requested(const input::Deck& deck);
// RO_G0 = 0.0: no gas, a pure granular run (mfix.md §4.3).
bool pure_granular(const input::Deck& deck);

// Every DEM keyword problem (domain, contact parameters, time step, sources) into diagnostics.
void validate_dem(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics);

// The solver for the particles given; call only on a deck that passed validate_dem.
std::unique_ptr<DemSolver> make_dem_solver(const input::Deck& deck, const std::string& input_file,
                                           ParticleStore particles);

// TriboFIX's own DEM keywords (des/dem_keywords.cpp).
std::span<const tfx_keyword_spec> dem_keywords();

}  // namespace tribofix::des
