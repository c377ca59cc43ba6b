// From a deck to a gas solver: the validator the composition root runs before any work, and the
// factory the gas stage uses.
#pragma once

#include <memory>
#include <string>

#include "model/fluid/gas_solver.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::fluid {

// Every gas keyword problem of a deck that asks for a gas phase (gas_requested), as
// file:line: KEYWORD: message. Does nothing for decks without gas.
void validate_gas(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics);

// A solver with the deck's grid, BCs and settings (no initial conditions yet); nullptr with the
// problems in diagnostics.
std::unique_ptr<GasSolver> make_gas_solver(const input::Deck& deck, const std::string& input_file,
                                           input::Diagnostics& diagnostics);

}  // namespace tribofix::fluid
