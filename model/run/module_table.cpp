#include "model/run/module_table.h"

#include <array>
#include <set>
#include <string>

#include "des/coupling/coupling_keywords.h"
#include "des/dem_setup.h"
#include "des/io/output_keywords.h"
#include "des/io/output_validation.h"
#include "des/particle_source.h"
#include "electrostatics/force_models.h"
#include "electrostatics/tribocharging.h"
#include "model/fluid/gas_settings.h"
#include "model/fluid/gas_setup.h"
#include "model/input/core_keywords.h"
#include "model/run/resource_limits.h"
#include "model/run/run_validation.h"
#include "model/run/usr_context.h"
#include "model/run/usr_plugin_module.h"

namespace tribofix::run {

std::span<const usr::ModuleEntry> builtin_modules() {
  // Each selected by its own keyword. Order = call order at every hook: charging sees the contacts
  // first, then the force models use the new charges; the user's plugin stays last so that its
  // hooks see what the built-in modules did.
  static const std::array<usr::ModuleEntry, 3> table{
      electrostatics::tribocharging_module_entry(),
      electrostatics::force_model_module_entry(),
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

namespace {
// The selected modules check their own keywords (ModuleEntry::validate) through a context that
// carries the diagnostics.
void validate_modules(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics) {
  tfx_context ctx;
  ctx.deck = &deck;
  ctx.diagnostics = &diagnostics;
  ctx.input_file = input_file;
  ctx.dem_enabled = des::dem_requested(deck);
  for (const usr::ModuleEntry& module : builtin_modules())
    if (module.validate && module.selected(&ctx)) module.validate(&ctx);
}
}  // namespace

namespace {
// The gas-particle coupling's keywords, for decks with both (a pure granular deck warns that they
// have no effect; validate_coupling says so itself).
void validate_cfd_dem(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics) {
  if (des::dem_requested(deck)) des::coupling::validate_coupling(deck, input_file, diagnostics);
}
}  // namespace

namespace {
// The gas checks build the solver, arrays included: only for a grid that fits in memory (a grid
// that does not is refused by validate_resource_limits, through validate_run_control).
void validate_gas_if_it_fits(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics) {
  if (grid_fits_in_memory(deck)) fluid::validate_gas(deck, input_file, diagnostics);
}
}  // namespace

std::vector<input::Validator> input_validators() {
  return {input::check_required,          validate_run_control, des::validate_dem, validate_gas_if_it_fits,
          validate_cfd_dem,               des::validate_particle_sources, des::io::validate_particle_output,
          validate_modules};
}

void validate_input(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics) {
  const bool unreadable = !diagnostics.all().empty() && diagnostics.all().front().where.line == 0 &&
                          diagnostics.has_errors() && deck.entries().empty();
  if (unreadable) return;
  std::set<std::string> reported;
  for (const input::Diagnostic& d : diagnostics.all())
    if (d.severity == input::Severity::Error) reported.insert(d.keyword);
  input::Diagnostics checks;
  for (const input::Validator validate : input_validators()) validate(deck, input_file, checks);
  for (const input::Diagnostic& d : checks.all()) {
    if (d.severity == input::Severity::Error && reported.count(d.keyword)) continue;
    if (d.severity == input::Severity::Error) diagnostics.error(d.where, d.keyword, d.message);
    else diagnostics.warning(d.where, d.keyword, d.message);
  }
}

}  // namespace tribofix::run
