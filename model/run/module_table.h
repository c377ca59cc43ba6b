// The composition root's table of built-in modules, and the registry and validators built from
// the core plus every module. This is the one place that knows both the solver and the modules.
#pragma once

#include <span>
#include <vector>

#include "model/input/keyword_registry.h"
#include "model/input/validation.h"
#include "usr/tribofix_module.h"

namespace tribofix::run {

// Built-in modules, in the order their hooks are called.
std::span<const usr::ModuleEntry> builtin_modules();

// Core keywords + every built-in module's keywords.
input::KeywordRegistry build_registry();

// Every layer's input checks, run after parsing and before any work.
std::vector<input::Validator> input_validators();

// What every run, `tribofix --check`, `tribofix batch` and the input fuzzer (tests/fuzz) do after
// parsing the file and the overrides into deck: run input_validators() and add what they find to
// diagnostics, except errors about a keyword whose own line was already wrong (one report per
// mistake). Nothing is checked when the file could not be read at all (only noise would follow).
void validate_input(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics);

}  // namespace tribofix::run
