#include "model/run/module_table.h"

#include <array>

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
  for (const usr::ModuleEntry& module : builtin_modules()) registry.add(module.keywords, module.name);
  return registry;
}

std::vector<input::Validator> input_validators() {
  return {input::check_required, validate_run_control};
}

}  // namespace tribofix::run
