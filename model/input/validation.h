// Checks that need more than one line of input: required keywords, conflicts, dependencies.
// The generic checks live here; each layer adds its own validator (e.g. run control in
// model/run/run_validation.cpp) and the composition root runs them all before any work.
#pragma once

#include <string>
#include <vector>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::input {

using Validator = void (*)(const Deck& deck, const std::string& input_file, Diagnostics& diagnostics);

// Required keywords (TFX_KW_REQUIRED) that nobody set.
void check_required(const Deck& deck, const std::string& input_file, Diagnostics& diagnostics);

// Where to point a message about keyword `name`: its source line, or the input file itself when
// the keyword was not given.
SourceLocation location_of(const Deck& deck, const std::string& name, const std::string& input_file,
                           const Index& index = {});

}  // namespace tribofix::input
