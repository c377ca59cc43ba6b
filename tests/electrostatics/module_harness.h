// Runs the electrostatics modules outside the run loop: a deck from mfix.dat text with every
// registered keyword, a particle store, the box walls, wall-charge cells and pair lists wired
// into a tfx_context as the DEM stage wires them; the test calls the hooks itself.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "des/domain.h"
#include "des/pair_lists.h"
#include "des/particle_store.h"
#include "des/wall_charge.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"
#include "model/run/usr_context.h"
#include "usr/tribofix_module.h"

namespace tribofix::testing::es {

// The keywords every harness deck starts with: a DEM case in a 10 mm box.
inline const char* const kBaseDeck = R"(
RUN_NAME = 'ES'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 1.0  DT = 1.0E-3
X_MIN = 0.0  X_MAX = 0.01  Y_MIN = 0.0  Y_MAX = 0.01  Z_MIN = 0.0  Z_MAX = 0.01
IMAX = 10  JMAX = 10  KMAX = 10
SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 276.0E-6  RO_S0(1) = 960.0
)";

struct Harness {
  input::KeywordRegistry registry = run::build_registry();
  input::Deck deck{registry};
  input::Diagnostics diagnostics;
  des::ParticleStore particles;
  des::Domain domain = des::Domain::box({0.0, 0.0, 0.0}, {0.01, 0.01, 0.01});
  des::WallCharges wall_charges;
  des::PairLists pair_lists{5e-5};
  tfx_context ctx;
  std::unique_ptr<usr::Module> module;

  explicit Harness(const std::string& extra) {
    input::parse_mfix_text(std::string(kBaseDeck) + extra, "mfix.dat", deck, diagnostics);
    ctx.deck = &deck;
    ctx.dem_enabled = true;
    ctx.gravity = {0.0, 0.0, -9.81};
    wall_charges.configure(domain, {10, 10, 10});
  }
  // Validates the module keywords as the input check does; returns the formatted errors.
  std::string validate(const usr::ModuleEntry& entry) {
    tfx_context check;
    check.deck = &deck;
    check.diagnostics = &diagnostics;
    check.input_file = "mfix.dat";
    check.dem_enabled = true;
    if (entry.selected(&check) && entry.validate) entry.validate(&check);
    std::string text;
    for (const input::Diagnostic& d : diagnostics.all())
      if (d.severity == input::Severity::Error) text += d.format() + "\n";
    return text;
  }
  // Creates the module (before particles exist, as the run loop does), then attaches the DEM.
  void create(const usr::ModuleEntry& entry) {
    ASSERT_TRUE(entry.selected(&ctx)) << entry.name << " not selected by the deck";
    module = entry.create(&ctx);
    ASSERT_TRUE(module) << ctx.failure;
    for (const auto& [name, initial] : ctx.pending_columns) particles.add_column(name, initial);
    ctx.particles = &particles;
    ctx.domain = &domain;
    ctx.wall_charges = &wall_charges;
    for (double range : ctx.pending_pair_ranges) pair_lists.open(range);
    ctx.pair_lists = &pair_lists;
    ctx.monitor_started = true;
  }
  double* column(const char* name) { return tfx_particle_column(&ctx, name); }
  double monitor(const std::string& name) const {
    const auto it = ctx.monitor_values.find(name);
    return it == ctx.monitor_values.end() ? std::nan("") : it->second;
  }
  // Zeroes the force accumulators and calls usr1_des (one DEM substep's electrostatics).
  void substep() {
    for (const char* c : {"fx", "fy", "fz"}) std::fill_n(column(c), particles.size(), 0.0);
    module->usr1_des(&ctx);
  }
};

}  // namespace tribofix::testing::es
