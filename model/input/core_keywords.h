// The core keyword tables: every MFIX keyword TriboFIX knows (mfix.md §4, implemented or not) and
// TriboFIX's own core keywords. Module keywords come with their module (model/run/module_table).
#pragma once

#include <span>

#include "model/input/keyword_registry.h"

namespace tribofix::input {

// One table per category, each defined in model/input/keywords/<category>.cpp.
std::span<const tfx_keyword_spec> run_control_keywords();  // run control, time, usr, restart
std::span<const tfx_keyword_spec> physics_keywords();      // gravity, units, drag, equations
std::span<const tfx_keyword_spec> geometry_keywords();     // grid, box, cyclic
std::span<const tfx_keyword_spec> gas_keywords();          // RO_G0, MU_G0, species
std::span<const tfx_keyword_spec> solids_keywords();       // MMAX, D_P0, RO_S0, ...
std::span<const tfx_keyword_spec> des_keywords();          // DEM (des_init_namelist.f)
std::span<const tfx_keyword_spec> initial_condition_keywords();
std::span<const tfx_keyword_spec> boundary_condition_keywords();
std::span<const tfx_keyword_spec> numerics_keywords();
std::span<const tfx_keyword_spec> output_keywords();       // SPX, VTK, monitors
std::span<const tfx_keyword_spec> parallel_keywords();
std::span<const tfx_keyword_spec> deprecated_keywords();   // MFIX deprecated.f lists

// Adds all core tables above (origin "core").
void add_core_keywords(KeywordRegistry& registry);

}  // namespace tribofix::input
