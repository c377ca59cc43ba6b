// Input rules and settings of the gas-particle coupling keywords (DRAG_TYPE, DRAG_C1, DRAG_D1,
// DES_INTERP_ON, DES_INTERP_MEAN_FIELDS, DES_INTERP_SCHEME, DES_INTERP_WIDTH, DES_ONEWAY_COUPLED,
// DES_EXPLICITLY_COUPLED, DES_EPG_CLIP). The rules follow MFIX
// check_data/check_solids_common_discrete.f (errors 2000-2130) and set_filter_des.f.
#pragma once

#include <string>

#include "des/coupling/gas_forces.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::des::coupling {

// input::Validator: "file:line: KEYWORD: ..." errors for bad values and combinations, warnings for
// keywords without effect (DRAG_C1 without SYAM_OBRIEN; any coupling keyword in a pure granular
// run, RO_G0 = 0.0).
void validate_coupling(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics);

// The settings of a deck that passed validate_coupling (USER_DRAG: the caller fills
// settings.drag.user / user_context with the usr drag hook).
CouplingSettings coupling_settings_from_deck(const input::Deck& deck);

}  // namespace tribofix::des::coupling
