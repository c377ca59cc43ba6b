#include "des/dem_setup.h"

#include <algorithm>
#include <cmath>

#include "des/contact/collision_time.h"
#include "model/input/validation.h"

namespace tribofix::des {

bool dem_requested(const input::Deck& deck) {
  const input::Deck::Entry* entry = deck.find("SOLIDS_MODEL", 1);
  return entry && std::get<std::string>(entry->value) == "DEM";
}

bool pure_granular(const input::Deck& deck) {
  return deck.defined("RO_G0") && deck.real("RO_G0") == 0.0;
}

namespace {

Integrator integrator_of(const input::Deck& deck) {
  const std::string method = deck.string("DES_INTG_METHOD");
  if (method == "ADAMS_BASHFORTH") return Integrator::AdamsBashforth;
  if (method == "VELOCITY_VERLET") return Integrator::VelocityVerlet;
  return Integrator::Euler;
}

double largest_diameter(const input::Deck& deck) {
  double d = 0.0;
  const long phases = deck.integer("MMAX");
  for (int m = 1; m <= phases; ++m)
    if (auto dp = deck.real_if_defined("D_P0", m)) d = std::max(d, *dp);
  return d;
}

}  // namespace

void validate_dem(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics) {
  if (deck.defined("RO_G0") && deck.real("RO_G0") != 0.0)
    diagnostics.error(input::location_of(deck, "RO_G0", input_file), "RO_G0",
                      "the gas phase is not implemented yet: RO_G0 = 0.0 runs a pure granular DEM (no gas)");
  if (!dem_requested(deck)) return;
  if (!deck.defined("RO_G0"))
    diagnostics.error({input_file, 0}, "RO_G0",
                      "a DEM case needs RO_G0: 0.0 for a pure granular run (the gas phase is not implemented yet; "
                      "MFIX would use the ideal gas law when RO_G0 is undefined)");
  (void)Domain::from_deck(deck, input_file, diagnostics);
  const contact::ContactTable table = contact::ContactTable::from_deck(deck, diagnostics, input_file);
  if (!diagnostics.has_errors()) (void)contact::dem_time_step_from_deck(deck, table, diagnostics, input_file);
}

std::unique_ptr<DemSolver> make_dem_solver(const input::Deck& deck, const std::string& input_file,
                                           ParticleStore particles) {
  input::Diagnostics ignored;  // the deck passed validate_dem
  Domain domain = Domain::from_deck(deck, input_file, ignored);
  contact::ContactTable table = contact::ContactTable::from_deck(deck, ignored, input_file);
  const contact::DemTimeStep step = contact::dem_time_step_from_deck(deck, table, ignored, input_file);
  DemSettings settings;
  settings.integrator = integrator_of(deck);
  settings.dtsolid = step.dtsolid;
  settings.collision_time = step.collision_time;
  settings.skin = deck.real("DES_NEIGHBOR_SKIN") * largest_diameter(deck);
  settings.overlap_warn = deck.real("DES_OVERLAP_WARN");
  settings.overlap_abort = deck.real("DES_OVERLAP_ABORT");
  // Particles from a file may be larger than D_P0: the skin follows the largest actual one.
  const double* r = particles.real(Real::Radius);
  double r_max = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) r_max = std::max(r_max, r[i]);
  settings.skin = std::max(settings.skin, deck.real("DES_NEIGHBOR_SKIN") * 2.0 * r_max);
  return std::make_unique<DemSolver>(std::move(particles), std::move(domain), std::move(table), settings);
}

}  // namespace tribofix::des
