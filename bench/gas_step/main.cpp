// Wall time per fluid step of the gas solver (MFIX defaults: MAX_NIT 500, TOL_RESID 1e-3, LEQ_IT
// 20/5, LINE preconditioner) for the flagship column (10 x 10 mm, centred 6 x 6 mm inlet at
// 1.50 m/s, 1 mm cells: 10 x 100 x 10) and cubes of 20^3 and 40^3 cells with the same inlet
// pattern. Each case runs a few warm-up steps, then times `steps` steps of DT = 1e-4 s.
// Writes bench/results/gas_step.{md,json}.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "model/fluid/gas_initial_conditions.h"
#include "model/fluid/gas_setup.h"
#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"

namespace {

struct Case {
  const char* name;
  int ni, nj, nk;
  double lx, ly, lz;
};

std::string deck_text(const Case& c) {
  char text[2000];
  std::snprintf(text, sizeof text,
                "RUN_NAME = 'B'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 1.0  DT = 1.0E-4\n"
                "X_MIN = 0.0  X_MAX = %g  Y_MIN = 0.0  Y_MAX = %g  Z_MIN = 0.0  Z_MAX = %g\n"
                "IMAX = %d  JMAX = %d  KMAX = %d  RO_G0 = 1.2  MU_G0 = 1.8E-5\n"
                "IC_X_W(1) = 0.0  IC_X_E(1) = %g  IC_Y_S(1) = 0.0  IC_Y_N(1) = %g  IC_Z_B(1) = 0.0  IC_Z_T(1) = %g\n"
                "IC_EP_G(1) = 1.0\n"
                "BC_TYPE(1) = 'MI'  BC_X_W(1) = %g  BC_X_E(1) = %g  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.0\n"
                "BC_Z_B(1) = %g  BC_Z_T(1) = %g  BC_V_G(1) = 1.5\n"
                "BC_TYPE(2) = 'PO'  BC_X_W(2) = 0.0  BC_X_E(2) = %g  BC_Y_S(2) = %g  BC_Y_N(2) = %g\n"
                "BC_Z_B(2) = 0.0  BC_Z_T(2) = %g  BC_P_G(2) = 0.0\n",
                c.lx, c.ly, c.lz, c.ni, c.nj, c.nk, c.lx, c.ly, c.lz, 0.2 * c.lx, 0.8 * c.lx, 0.2 * c.lz, 0.8 * c.lz,
                c.lx, c.ly, c.ly, c.lz);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 20;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--steps") steps = std::stoi(argv[i + 1]);
  const std::vector<Case> cases = {{"flagship column 10x100x10 (1 mm)", 10, 100, 10, 0.01, 0.1, 0.01},
                                   {"cube 20^3", 20, 20, 20, 0.02, 0.02, 0.02},
                                   {"cube 40^3", 40, 40, 40, 0.04, 0.04, 0.04}};
  const tribofix::input::KeywordRegistry registry = tribofix::run::build_registry();
  std::string md = "# gas_step: wall time per fluid step\n\nBuild: " TRIBOFIX_BENCH_BUILD
                   ", one core. DT = 1e-4 s, MFIX default numerics (MAX_NIT 500, TOL_RESID 1e-3, LEQ_IT 20 (P) / 5 (U,V,W), "
                   "PCG + SPBCGS with LINE preconditioner), jet at 1.5 m/s through the centred 60 % x 60 % of the bottom. " +
                   std::to_string(steps) + " timed steps after 5 warm-up steps.\n\n"
                   "| case | cells | ms / step | outer iterations / step | us / cell / outer iteration |\n|---|---|---|---|---|\n";
  std::string json = "{\n  \"benchmark\": \"gas_step\",\n  \"steps\": " + std::to_string(steps) + ",\n  \"cases\": [\n";
  for (std::size_t n = 0; n < cases.size(); ++n) {
    const Case& c = cases[n];
    tribofix::input::Deck deck(registry);
    tribofix::input::Diagnostics diagnostics;
    tribofix::input::parse_mfix_text(deck_text(c), "bench.dat", deck, diagnostics);
    auto solver = tribofix::fluid::make_gas_solver(deck, "bench.dat", diagnostics);
    if (!solver) {
      for (const auto& d : diagnostics.all()) std::fprintf(stderr, "%s\n", d.format().c_str());
      return 1;
    }
    tribofix::fluid::apply_gas_initial_conditions(*solver, deck, "bench.dat", diagnostics);
    long outer = 0;
    const auto run = [&](int count) {
      for (int s = 0; s < count; ++s) {
        solver->begin_step(1e-4);
        tribofix::fluid::OuterStatus status = tribofix::fluid::OuterStatus::Continue;
        int it = 0;
        while (status == tribofix::fluid::OuterStatus::Continue && it < solver->settings().max_iterations) {
          status = solver->iterate();
          ++it;
        }
        outer += it;
        solver->accept_step();
      }
    };
    run(5);
    outer = 0;
    const auto start = std::chrono::steady_clock::now();
    run(steps);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cells = static_cast<double>(solver->grid().cell_count());
    const double per_step = 1e3 * seconds / steps;
    const double iterations = static_cast<double>(outer) / steps;
    const double per_cell = 1e6 * seconds / (cells * static_cast<double>(outer));
    char row[300];
    std::snprintf(row, sizeof row, "| %s | %.0f | %.2f | %.1f | %.3f |\n", c.name, cells, per_step, iterations, per_cell);
    md += row;
    std::printf("%s", row);
    std::snprintf(row, sizeof row,
                  "    {\"case\": \"%s\", \"cells\": %.0f, \"ms_per_step\": %.4f, \"outer_iterations_per_step\": %.2f, "
                  "\"us_per_cell_iteration\": %.4f}%s\n",
                  c.name, cells, per_step, iterations, per_cell, n + 1 < cases.size() ? "," : "");
    json += row;
  }
  json += "  ]\n}\n";
  std::ofstream(std::string(TRIBOFIX_BENCH_RESULTS_DIR) + "/gas_step.md") << md;
  std::ofstream(std::string(TRIBOFIX_BENCH_RESULTS_DIR) + "/gas_step.json") << json;
  return 0;
}
