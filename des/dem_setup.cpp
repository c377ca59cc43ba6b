#include "des/dem_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "des/contact/collision_time.h"
#include "des/particle_seeding.h"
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
  if (!dem_requested(deck)) return;
  if (!deck.defined("RO_G0") && !deck.defined("MW_AVG"))
    diagnostics.error({input_file, 0}, "RO_G0",
                      "a DEM case needs its gas: RO_G0 (kg/m3; 0.0 = pure granular, no gas) or MW_AVG (ideal gas, "
                      "MFIX's rule when RO_G0 is undefined)");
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

std::vector<std::string> check_initial_overlaps(const ParticleStore& particles, double fraction,
                                                std::size_t max_reports, std::size_t* count) {
  struct Found {
    double ratio;
    double overlap;
    std::int64_t id_a, id_b;
  };
  const double* r = particles.real(Real::Radius);
  const std::int64_t* id = particles.integer(Int::Id);
  std::vector<Found> found;
  for (const Overlap& o : find_overlaps(particles, 0, std::numeric_limits<std::size_t>::max())) {
    const double overlap = r[o.a] + r[o.b] - o.distance;
    const double ratio = overlap / std::min(r[o.a], r[o.b]);
    if (ratio > fraction) found.push_back({ratio, overlap, std::min(id[o.a], id[o.b]), std::max(id[o.a], id[o.b])});
  }
  // Worst first; equal overlaps by ids, so the report does not depend on the search order.
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
    if (a.ratio != b.ratio) return a.ratio > b.ratio;
    return a.id_a != b.id_a ? a.id_a < b.id_a : a.id_b < b.id_b;
  });
  if (count) *count = found.size();
  std::vector<std::string> messages;
  for (std::size_t k = 0; k < found.size() && k < max_reports; ++k) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer, "particles %lld and %lld overlap by %.2f%% of the smaller radius (%.4E m)",
                  static_cast<long long>(found[k].id_a), static_cast<long long>(found[k].id_b),
                  100.0 * found[k].ratio, found[k].overlap);
    messages.emplace_back(buffer);
  }
  return messages;
}

}  // namespace tribofix::des
