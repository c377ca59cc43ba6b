// Building gas solvers from mfix.dat text in tests (the same path as a run: registry, parser,
// validators, factory, initial conditions).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "model/fluid/gas_initial_conditions.h"
#include "model/fluid/gas_setup.h"
#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"

namespace tribofix::testing {

struct GasCase {
  input::KeywordRegistry registry = run::build_registry();
  std::unique_ptr<input::Deck> deck;
  std::unique_ptr<fluid::GasSolver> solver;
  input::Diagnostics diagnostics;
};

// Parses text, runs every validator, makes the solver and applies the initial conditions;
// fails the test (ADD_FAILURE) with the diagnostics when anything is wrong.
inline std::unique_ptr<GasCase> make_gas_case(const std::string& text) {
  auto c = std::make_unique<GasCase>();
  c->deck = std::make_unique<input::Deck>(c->registry);
  input::parse_mfix_text(text, "case.dat", *c->deck, c->diagnostics);
  for (const input::Validator validate : run::input_validators()) validate(*c->deck, "case.dat", c->diagnostics);
  if (!c->diagnostics.has_errors()) c->solver = fluid::make_gas_solver(*c->deck, "case.dat", c->diagnostics);
  if (c->solver) fluid::apply_gas_initial_conditions(*c->solver, *c->deck, "case.dat", c->diagnostics);
  std::string messages;
  for (const input::Diagnostic& d : c->diagnostics.all())
    if (d.severity == input::Severity::Error) messages += d.format() + "\n";
  if (!c->solver || c->diagnostics.has_errors()) ADD_FAILURE() << "the case could not be set up:\n" << messages;
  return c;
}

// Advances the solver by `steps` fixed steps of dt; returns the outer iterations of the last
// step, or -1 when a step did not converge within MAX_NIT.
inline int advance(fluid::GasSolver& solver, double dt, int steps) {
  int iterations = 0;
  for (int s = 0; s < steps; ++s) {
    solver.begin_step(dt);
    fluid::OuterStatus status = fluid::OuterStatus::Continue;
    for (iterations = 0; iterations < solver.settings().max_iterations && status == fluid::OuterStatus::Continue;) {
      status = solver.iterate();
      ++iterations;
      if (std::getenv("TFX_GAS_DEBUG")) {
        const auto& r = solver.last_report();
        std::printf("step %d it %d status %d mass %.3e u %.3e v %.3e w %.3e lin %d %d %d %d fail %d\n", s, iterations,
                    static_cast<int>(status), r.mass_residual, r.momentum_residual[0], r.momentum_residual[1],
                    r.momentum_residual[2], r.linear_iterations[0], r.linear_iterations[1], r.linear_iterations[2],
                    r.linear_iterations[3], r.linear_failure);
      }
    }
    if (status != fluid::OuterStatus::Converged) return -1;
    solver.accept_step();
  }
  return iterations;
}

// Plane Poiseuille flow of a 2-D channel between no-slip walls at y = 0 and y = height, driven by
// dp between a PI and a PO face `length` apart. MFIX holds BC_P_G in the ghost cells, half a cell
// beyond the faces, so the drop acts over length + dx. Returns u_max of the exact profile and the
// largest |u - u_exact| / u_max over the U faces inside the channel.
struct PoiseuilleError {
  double u_max = 0.0;
  double worst = 0.0;
};
inline PoiseuilleError poiseuille_error(const fluid::GasSolver& s, double dp, double length, double height, double mu) {
  const grid::CartesianGrid& g = s.grid();
  const double gradient = dp / (length + g.spacing(0));
  PoiseuilleError e;
  e.u_max = gradient * height * height / (8.0 * mu);
  for (int i = 1; i < g.cells(0); ++i)
    for (int j = 0; j < g.cells(1); ++j) {
      const double y = g.centre(1, j);
      const double exact = gradient / (2.0 * mu) * y * (height - y);
      e.worst = std::max(e.worst, std::fabs(s.face_velocity(0, g.face(0, i, j, 0)) - exact) / e.u_max);
    }
  return e;
}

}  // namespace tribofix::testing
