// Building the DEM of a run from its keywords, and the input checks that go with it.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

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

// Initial particles (from a file) that overlap by more than `fraction` of the smaller radius of
// the pair (overlap = r_a + r_b - distance, beyond round-off; fraction 0 = every overlap), as
// messages "particles 12 and 40 overlap by 6.20% of the smaller radius (3.1000E-05 m)", worst
// first. At most max_reports messages; `count`, when given, gets the number of such pairs.
// A new run refuses more than 5 % (model/run/dem_step.cpp): such a contact starts with a force
// that throws the pair apart, far above the forces of the case.
std::vector<std::string> check_initial_overlaps(const ParticleStore& particles, double fraction,
                                                std::size_t max_reports = std::numeric_limits<std::size_t>::max(),
                                                std::size_t* count = nullptr);

// TriboFIX's own DEM keywords (des/dem_keywords.cpp).
std::span<const tfx_keyword_spec> dem_keywords();

}  // namespace tribofix::des
