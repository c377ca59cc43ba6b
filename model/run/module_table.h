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

}  // namespace tribofix::run
