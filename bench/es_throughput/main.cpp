// es_throughput: cost and error of the electrostatic force models on the DEM benchmark's dense
// bed (performance.md §8: 139,968 spheres of 276 um, Hertz-Mindlin, DTSOLID 4e-7 s), with random
// charges. For each model setting: ns per particle-step of des::DemSolver with the module's
// usr1_des every substep, the ratio to no electrostatics, and the force error that holding the
// forces between refreshes costs (held vs freshly evaluated at the same positions, at the end of
// the timed substeps). Then the far-field error of DIPOLE_LR against
// every pair evaluated (DES_ES_PAIRS = 'ALL', the same pair force) on a sample of particles.
// A benchmark: it reports, asserts nothing. README.md next to this file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../dem_throughput/packing.h"
#include "des/dem_solver.h"
#include "des/pair_lists.h"
#include "des/wall_charge.h"
#include "electrostatics/effective_dipole.h"
#include "electrostatics/force_models.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"
#include "model/run/usr_context.h"

#ifndef TRIBOFIX_BENCH_RESULTS_DIR
#define TRIBOFIX_BENCH_RESULTS_DIR "bench/results"
#endif

namespace tb = tribofix::bench;
namespace des = tribofix::des;
namespace input = tribofix::input;

namespace {

constexpr double kDt = 4e-7;
constexpr double kChargeMean = 1e-13, kChargeSpread = 0.5e-13;  // C: the bed is net charged

struct Setting {
  std::string name;
  std::string keywords;  // mfix.dat lines for the module ("" = no electrostatics)
};

// A DEM run with the electrostatics module wired as the DEM stage wires it (model/run/dem_step).
struct Bench {
  input::KeywordRegistry registry = tribofix::run::build_registry();
  input::Deck deck{registry};
  input::Diagnostics diagnostics;
  std::unique_ptr<des::DemSolver> solver;
  des::WallCharges wall_charges;
  std::unique_ptr<des::PairLists> pair_lists;
  tfx_context ctx;
  std::unique_ptr<tribofix::usr::Module> module;

  Bench(const tb::PackingSpec& spec, const std::string& keywords) {
    const des::SearchBox box = spec.box();
    std::ostringstream text;
    text << "X_MIN = 0.0 X_MAX = " << box.hi[0] << " Y_MIN = 0.0 Y_MAX = " << box.hi[1] << " Z_MIN = 0.0 Z_MAX = "
         << box.hi[2] << "\nIMAX = 10 JMAX = 10 KMAX = " << static_cast<int>(std::lround(box.hi[2] / 1e-3))
         << "\nSOLIDS_MODEL(1) = 'DEM' D_P0(1) = 276.0E-6 RO_S0(1) = 2500.0\n"
         << keywords << "\n";
    input::parse_mfix_text(text.str(), "bench.dat", deck, diagnostics);
    if (diagnostics.has_errors()) throw std::runtime_error("bench deck: " + diagnostics.all().front().format());
    const des::contact::PairContact contact = des::contact::make_hertz(1e8, 0.3, 1e8, 0.3, 0.9, 0.9, 0.5, 0.0);
    des::DemSettings settings;
    settings.integrator = des::Integrator::Euler;
    settings.dtsolid = kDt;
    settings.collision_time = 2e-5;
    settings.skin = 0.1 * 276e-6;
    solver = std::make_unique<des::DemSolver>(tb::make_packing(spec), des::Domain::box(box.lo, box.hi, true),
                                              des::contact::ContactTable(1, {contact}, {contact}), settings);
    ctx.deck = &deck;
    ctx.dem_enabled = true;
    ctx.gravity = {0.0, 0.0, -9.81};
    const tribofix::usr::ModuleEntry& entry = tribofix::electrostatics::force_model_module_entry();
    if (!keywords.empty()) {
      module = entry.create(&ctx);
      if (!module) throw std::runtime_error("module: " + ctx.failure);
    }
    for (const auto& [name, initial] : ctx.pending_columns) solver->particles().add_column(name, initial);
    solver->prepare(false);
    pair_lists = std::make_unique<des::PairLists>(settings.skin);
    for (double range : ctx.pending_pair_ranges) pair_lists->open(range);
    wall_charges.configure(solver->domain(), {10, 10, static_cast<int>(std::lround(box.hi[2] / 1e-3))});
    ctx.particles = &solver->particles();
    ctx.domain = &solver->domain();
    ctx.pair_lists = pair_lists.get();
    ctx.wall_charges = &wall_charges;
    ctx.monitor_started = true;
    if (module) {
      module->usr0(&ctx);  // sets DES_CHARGE_INIT (0) ...
      // ... then the random charges, the same for every setting.
      std::mt19937_64 rng(2024);
      std::normal_distribution<double> charge(kChargeMean, kChargeSpread);
      double* q = tfx_particle_column(&ctx, "charge");
      for (std::size_t i = 0; i < solver->particles().size(); ++i) q[i] = charge(rng);
    }
  }

  struct Hooks final : des::DesHooks {
    Bench* bench;
    explicit Hooks(Bench* b) : bench(b) {}
    bool call(des::DesCallPoint point, double t, double dt) override {
      bench->ctx.des_time = t;
      bench->ctx.dtsolid = dt;
      if (point == des::DesCallPoint::Usr1 && bench->module) bench->module->usr1_des(&bench->ctx);
      return !bench->ctx.failed;
    }
    bool wants_contact_events() const override { return false; }
    bool contact_events(std::span<const tfx_contact_event>) override { return true; }
  };

  double advance(long steps) {  // seconds
    Hooks hooks(this);
    const auto t0 = std::chrono::steady_clock::now();
    if (!solver->advance(0.0, static_cast<double>(steps) * kDt, {0.0, 0.0, -9.81}, hooks))
      throw std::runtime_error("DemSolver stopped: " + solver->failure());
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  std::vector<double> es_force() {  // es_sr + es_lr, 3 per particle
    const std::size_t n = solver->particles().size();
    std::vector<double> f(3 * n, 0.0);
    const char* names[6] = {"es_sr_fx", "es_sr_fy", "es_sr_fz", "es_lr_fx", "es_lr_fy", "es_lr_fz"};
    for (int c = 0; c < 6; ++c) {
      const double* col = tfx_particle_column(&ctx, names[c]);
      if (!col) continue;
      for (std::size_t i = 0; i < n; ++i) f[3 * i + static_cast<std::size_t>(c % 3)] += col[i];
    }
    return f;
  }
};

struct Errors {
  double rms = 0.0, max = 0.0;  // relative to the RMS of the reference force
};

Errors compare(const std::vector<double>& got, const std::vector<double>& reference, const std::vector<std::size_t>& sample) {
  double e2 = 0.0, r2 = 0.0, emax = 0.0;
  for (std::size_t i : sample) {
    double d2 = 0.0;
    for (std::size_t a = 0; a < 3; ++a) {
      const double d = got[3 * i + a] - reference[3 * i + a];
      d2 += d * d;
      r2 += reference[3 * i + a] * reference[3 * i + a];
    }
    e2 += d2;
    emax = std::max(emax, d2);
  }
  const double rms_ref = std::sqrt(r2 / static_cast<double>(sample.size()));
  return {std::sqrt(e2 / static_cast<double>(sample.size())) / rms_ref, std::sqrt(emax) / rms_ref};
}

// A setting's keywords with every force evaluated each substep (later keywords win).
std::string every_substep(const std::string& keywords) {
  return keywords + "\nDES_ES_INTERVAL = 1  DES_ES_LR_INTERVAL = 1\n";
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, write = true;
  std::string output_dir = TRIBOFIX_BENCH_RESULTS_DIR;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--quick") quick = true;
    else if (arg == "--no-write") write = false;
    else if (arg == "--output-dir" && a + 1 < argc) output_dir = argv[++a];
    else {
      std::cerr << "usage: es_throughput [--quick] [--no-write] [--output-dir DIR]\n"
                   "  the dense 140k bed (performance.md 8) with random charges; --quick: the 1e4 bed\n";
      return arg == "--help" || arg == "-h" ? 0 : 2;
    }
  }
  const tb::PackingSpec spec = tb::packing_spec(tb::Bed::Dense, quick ? 10000 : 140000);
  const long warmup = quick ? 20 : 100, steps = quick ? 100 : 300;
  const std::string base = "DES_ES_DIELECTRIC(1) = 2.25  DES_ES_CUTOFF = 3.0";
  const std::string lr = "DES_ES_MODEL = 'DIPOLE_LR'  " + base;
  const std::vector<Setting> settings = {
      {"NONE", ""},
      {"COULOMB cut 3", "DES_ES_MODEL = 'COULOMB'  DES_ES_CUTOFF = 3.0"},
      {"COULOMB cut 3, every substep", "DES_ES_MODEL = 'COULOMB'  DES_ES_CUTOFF = 3.0  DES_ES_INTERVAL = 1"},
      {"DIPOLE cut 3", "DES_ES_MODEL = 'DIPOLE'  " + base},
      {"DIPOLE cut 3, every substep", "DES_ES_MODEL = 'DIPOLE'  " + base + "  DES_ES_INTERVAL = 1"},
      {"DIPOLE cut 3, displacement 0.005", "DES_ES_MODEL = 'DIPOLE'  " + base + "  DES_ES_REFRESH_DISPLACEMENT = 0.005"},
      {"DIPOLE cut 3, displacement 0.05", "DES_ES_MODEL = 'DIPOLE'  " + base + "  DES_ES_REFRESH_DISPLACEMENT = 0.05"},
      {"DIPOLE cut 2", "DES_ES_MODEL = 'DIPOLE'  DES_ES_DIELECTRIC(1) = 2.25  DES_ES_CUTOFF = 2.0"},
      {"DIPOLE_LR as published (own cell)", lr + "  DES_ES_LR_INTERPOLATE = .F."},
      {"DIPOLE_LR as published, far field every substep", lr + "  DES_ES_LR_INTERPOLATE = .F.  DES_ES_LR_INTERVAL = 1"},
      {"DIPOLE_LR (defaults: cloud in cell)", lr},
      {"DIPOLE_LR, everything every substep", lr + "  DES_ES_INTERVAL = 1  DES_ES_LR_INTERVAL = 1"},
      {"DIPOLE_LR, far-field displacement 0.2", lr + "  DES_ES_LR_REFRESH_DISPLACEMENT = 0.2"},
      {"DIPOLE_LR, displacement 0.05", lr + "  DES_ES_REFRESH_DISPLACEMENT = 0.05"},
      {"DIPOLE_LR cut 2", "DES_ES_MODEL = 'DIPOLE_LR'  DES_ES_DIELECTRIC(1) = 2.25  DES_ES_CUTOFF = 2.0"},
  };
  std::vector<std::size_t> sample;
  for (std::size_t i = 0; i < spec.particles(); i += 37) sample.push_back(i);

  std::ostringstream md, js;
  md << "# Electrostatic force models: cost and error (bench/es_throughput)\n\n"
     << "Dense bed of " << spec.particles() << " spheres of 276 um (performance.md 8), Hertz-Mindlin, DTSOLID 4e-7 s, "
     << "random charges N(1e-13, 0.5e-13) C, 1 mm cells; " << warmup << " warm-up + " << steps
     << " timed substeps, one core. Error: the forces the particles felt in the last substep (held since the last "
     << "evaluation) against every force evaluated afresh at the same positions, RMS and max over a sample of "
     << sample.size() << " particles, relative to the RMS electrostatic force.\n\n"
     << "| setting | ns / particle-step | x NONE | RMS error of holding | max error of holding |\n|---|---|---|---|---|\n";
  js << "{\n  \"particles\": " << spec.particles() << ",\n  \"settings\": [\n";
  double none_ns = 0.0;
  for (std::size_t s = 0; s < settings.size(); ++s) {
    const Setting& setting = settings[s];
    Bench bench(spec, setting.keywords);
    bench.advance(warmup);
    const double seconds = bench.advance(steps);
    const double ns = 1e9 * seconds / (static_cast<double>(steps) * static_cast<double>(spec.particles()));
    if (s == 0) none_ns = ns;
    Errors held;
    if (!setting.keywords.empty()) {
      const std::vector<double> got = bench.es_force();
      // The same positions, every force fresh: a module evaluating every substep, called once.
      const tribofix::usr::ModuleEntry& entry = tribofix::electrostatics::force_model_module_entry();
      input::Deck fresh_deck(bench.registry);
      input::Diagnostics d;
      std::ostringstream text;
      const des::SearchBox box = spec.box();
      text << "X_MIN = 0.0 X_MAX = " << box.hi[0] << " Y_MIN = 0.0 Y_MAX = " << box.hi[1] << " Z_MIN = 0.0 Z_MAX = "
           << box.hi[2] << "\nIMAX = 10 JMAX = 10 KMAX = " << static_cast<int>(std::lround(box.hi[2] / 1e-3))
           << "\nSOLIDS_MODEL(1) = 'DEM' D_P0(1) = 276.0E-6 RO_S0(1) = 2500.0\n"
           << every_substep(setting.keywords);
      input::parse_mfix_text(text.str(), "fresh.dat", fresh_deck, d);
      bench.ctx.deck = &fresh_deck;
      bench.ctx.restarted = true;  // keep the charges
      auto fresh = entry.create(&bench.ctx);
      fresh->usr0(&bench.ctx);
      fresh->usr1_des(&bench.ctx);
      held = compare(got, bench.es_force(), sample);
      bench.ctx.deck = &bench.deck;
    }
    char line[400];
    std::snprintf(line, sizeof line, "| %s | %.1f | %.2f | %s | %s |\n", setting.name.c_str(), ns, ns / none_ns,
                  setting.keywords.empty() ? "-" : (std::to_string(held.rms).substr(0, 8)).c_str(),
                  setting.keywords.empty() ? "-" : (std::to_string(held.max).substr(0, 8)).c_str());
    md << line;
    std::cout << line << std::flush;
    js << "    {\"setting\": \"" << setting.name << "\", \"ns_per_particle_step\": " << ns
       << ", \"ratio_to_none\": " << ns / none_ns << ", \"rms_error_of_holding\": " << held.rms
       << ", \"max_error_of_holding\": " << held.max << "}" << (s + 1 < settings.size() ? "," : "") << "\n";
  }
  js << "  ],\n  \"far_field\": [\n";

  // Far field: DIPOLE_LR against every pair (the same EDM pair force, no cells), by placement,
  // short-range exclusion and LR cut-off.
  md << "\n## DIPOLE_LR against all pairs\n\nThe force of DIPOLE_LR (pairs within DES_ES_CUTOFF = 3 + the cell field) "
        "against DIPOLE with DES_ES_PAIRS = 'ALL' (every pair, O(N^2)) at the same positions, for the same sample.\n\n"
     << "| LR cut-off | placement | exclude SR pairs | RMS error | max error |\n|---|---|---|---|---|\n";
  Bench reference(spec, "DES_ES_MODEL = 'DIPOLE'  " + base + "  DES_ES_PAIRS = 'ALL'");
  // All pairs over 140k particles is 1e10 pair forces: evaluate only the sample's rows.
  std::vector<double> exact(3 * spec.particles(), 0.0);
  {
    const des::ParticleStore& p = reference.solver->particles();
    const double* x = p.real(des::Real::X);
    const double* y = p.real(des::Real::Y);
    const double* z = p.real(des::Real::Z);
    const double* r = p.real(des::Real::Radius);
    const double* q = tfx_particle_column(&reference.ctx, "charge");
    for (std::size_t i : sample)
      for (std::size_t j = 0; j < p.size(); ++j) {
        if (j == i) continue;
        const double d[3] = {x[j] - x[i], y[j] - y[i], z[j] - z[i]};
        const double h = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const double f = tribofix::electrostatics::effective_dipole_pair_force(q[i], q[j], r[i], r[j], 2.25, 2.25, h);
        for (std::size_t a = 0; a < 3; ++a) exact[3 * i + a] -= f * d[a] / h;
      }
  }
  const std::vector<std::pair<std::string, std::string>> far = {
      {"all cells", ""}, {"5 mm", "DES_ES_LR_CUTOFF = 5.0E-3"}, {"3 mm", "DES_ES_LR_CUTOFF = 3.0E-3"}};
  bool first = true;
  for (const auto& [cut_name, cut] : far)
    for (const char* placement : {"CENTRE", "CENTROID", "CENTRE, interpolated"})
      for (const char* exclude : {".FALSE.", ".TRUE."}) {
        const bool interpolated = std::string(placement).find("interpolated") != std::string::npos;
        if (interpolated && std::string(exclude) == ".TRUE.") continue;  // refused: own-cell only
        Bench far_bench(spec, "DES_ES_MODEL = 'DIPOLE_LR'  " + base + "  DES_ES_LR_INTERVAL = 1  " + cut +
                           "  DES_ES_LR_PLACEMENT = '" + (interpolated ? "CENTRE" : placement) +
                           "'  DES_ES_LR_EXCLUDE_SR = " + exclude + "  DES_ES_LR_INTERPOLATE = " + (interpolated ? ".T." : ".F."));
        far_bench.module->usr1_des(&far_bench.ctx);
        const Errors e = compare(far_bench.es_force(), exact, sample);
        char line[300];
        std::snprintf(line, sizeof line, "| %s | %s | %s | %.4f | %.4f |\n", cut_name.c_str(), placement, exclude, e.rms, e.max);
        md << line;
        std::cout << line << std::flush;
        js << (first ? "" : ",\n") << "    {\"lr_cutoff\": \"" << cut_name << "\", \"placement\": \"" << placement
           << "\", \"exclude_sr\": " << (std::string(exclude) == ".TRUE." ? "true" : "false") << ", \"rms_error\": " << e.rms
           << ", \"max_error\": " << e.max << "}";
        first = false;
      }
  // And DIPOLE (short range only) against all pairs: what leaving the far field out costs.
  {
    Bench sr(spec, "DES_ES_MODEL = 'DIPOLE'  " + base);
    sr.module->usr1_des(&sr.ctx);
    const Errors e = compare(sr.es_force(), exact, sample);
    char line[200];
    std::snprintf(line, sizeof line, "| none (DIPOLE, short range only) | - | - | %.4f | %.4f |\n", e.rms, e.max);
    md << line;
    std::cout << line;
    js << ",\n    {\"lr_cutoff\": \"none\", \"rms_error\": " << e.rms << ", \"max_error\": " << e.max << "}";
  }
  js << "\n  ]\n}\n";
  if (write) {
    const std::string stem = output_dir + (quick ? "/es_throughput_quick" : "/es_throughput");
    std::ofstream(stem + ".md") << md.str();
    std::ofstream(stem + ".json") << js.str();
    std::cout << "wrote " << stem << ".{md,json}\n";
  }
  return 0;
}
