#include "model/run/module_table.h"

#include <array>

#include "des/dem_setup.h"
#include "des/io/output_keywords.h"
#include "des/io/output_validation.h"
#include "des/particle_source.h"
#include "model/input/core_keywords.h"
#include "model/run/run_validation.h"
#include "model/run/usr_plugin_module.h"

namespace tribofix::run {

std::span<const usr::ModuleEntry> builtin_modules() {
  // Later issues add their modules here (tribocharging, electrostatic force models), each
  // selected by its own keyword. Order = call order at every hook; the user's plugin stays last
  // so that its hooks see what the built-in modules did.
  static const std::array<usr::ModuleEntry, 1> table{
      usr_plugin_module_entry(),
  };
  return table;
}

input::KeywordRegistry build_registry() {
  input::KeywordRegistry registry;
  input::add_core_keywords(registry);
  registry.add(des::dem_keywords(), "des");
  registry.add(des::io::des_output_keywords(), "des");
  for (const usr::ModuleEntry& module : builtin_modules()) registry.add(module.keywords, module.name);
  return registry;
}

std::vector<input::Validator> input_validators() {
  return {input::check_required, validate_run_control, des::validate_dem, des::validate_particle_sources,
          des::io::validate_particle_output};
}

}  // namespace tribofix::run
